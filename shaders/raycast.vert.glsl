#version 330 core
// Ray-cast shapes (Shape::shaderShape): the shape's local bounding box, whose back faces
// cover every pixel where the shape can be seen; raycast.frag.glsl finds the surface.
layout(location = 0) in vec3 inCorner;  // unit cube, [0, 1]^3

uniform vec3 boundsLower;  // local bounds of the shape
uniform vec3 boundsExtent;
uniform mat4 worldFromLocal;
uniform mat4 clipFromWorld;

out vec3 boxPoint;  // world space: the point of the box's back face this fragment sees

void main() {
    vec4 world = worldFromLocal * vec4(boundsLower + inCorner * boundsExtent, 1.0);
    boxPoint = world.xyz / world.w;
    gl_Position = clipFromWorld * world;
}

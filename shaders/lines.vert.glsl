#version 330 core
// Coloured lines in world space: wireframes, normals, bounding boxes and light markers.
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inColor;
#include "skinning.glsl"  // wireframes of meshes skinned on the GPU
uniform mat4 clipFromWorld;
uniform mat4 worldFromLocal;
out vec3 color;
void main() {
    color = inColor;
    gl_Position = clipFromWorld * worldFromLocal * skinMatrix() * vec4(inPosition, 1.0);
}

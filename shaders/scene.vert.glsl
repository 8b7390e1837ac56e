#version 330 core
// Scene geometry: world-space position, normal, uv and the shape's colour for scene.frag.glsl
// (and mask.frag.glsl).

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
#include "skinning.glsl"
layout(location = 7) in vec3 inColor;  // TriangleMesh::colors; white (a constant) where the mesh has none

uniform mat4 worldFromLocal;
uniform mat3 normalMatrix;  // transpose(inverse(mat3(worldFromLocal)))
uniform mat4 clipFromWorld;

out vec3 worldPosition;
out vec3 worldNormal;
out vec2 uv;
out vec3 shapeColor;

void main() {
    mat4 skin = skinMatrix();
    vec4 world = worldFromLocal * (skin * vec4(inPosition, 1.0));
    worldPosition = world.xyz;
    worldNormal = normalMatrix * skinNormal(skin, inNormal);
    uv = inUv;
    shapeColor = inColor;
    gl_Position = clipFromWorld * world;
}

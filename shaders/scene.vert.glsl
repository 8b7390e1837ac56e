#version 330 core
// Scene geometry: world-space position, normal and uv for scene.frag.glsl (and mask.frag.glsl).

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
#include "skinning.glsl"

uniform mat4 worldFromLocal;
uniform mat3 normalMatrix;  // transpose(inverse(mat3(worldFromLocal)))
uniform mat4 clipFromWorld;

out vec3 worldPosition;
out vec3 worldNormal;
out vec2 uv;

void main() {
    mat4 skin = skinMatrix();
    vec4 world = worldFromLocal * (skin * vec4(inPosition, 1.0));
    worldPosition = world.xyz;
    worldNormal = normalMatrix * skinNormal(skin, inNormal);
    uv = inUv;
    gl_Position = clipFromWorld * world;
}

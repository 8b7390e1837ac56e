#version 330 core
// Depth from a light's point of view, for one shadow-map layer.
layout(location = 0) in vec3 inPosition;
#include "skinning.glsl"
uniform mat4 worldFromLocal;
uniform mat4 clipFromWorld;  // the layer's shadowFromWorld before the [0, 1] remapping
void main() { gl_Position = clipFromWorld * worldFromLocal * skinMatrix() * vec4(inPosition, 1.0); }

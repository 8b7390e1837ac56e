#version 330 core
in vec3 color;
uniform vec3 colorOverride;   // used when useOverride is set (wireframes)
uniform bool useOverride;
out vec4 fragColor;
void main() { fragColor = vec4(useOverride ? colorOverride : color, 1.0); }

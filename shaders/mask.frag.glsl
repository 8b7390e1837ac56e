#version 330 core
// Coverage: 1 wherever geometry is drawn (render --mask's 255/0 mask).
out vec4 fragColor;
void main() { fragColor = vec4(1.0); }

#version 330 core
// One triangle that covers the viewport; ndc and texture coordinates for the fragment shaders.
out vec2 ndc;
out vec2 texCoord;
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    ndc = p;
    texCoord = 0.5 * p + 0.5;
    gl_Position = vec4(p, 0.0, 1.0);
}

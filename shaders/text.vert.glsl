#version 330 core
// Overlay text and panels: rectangles in window pixels (origin top-left).
layout(location = 0) in vec2 inPixel;
layout(location = 1) in vec2 inGlyph;  // texel in the font atlas; negative: a solid panel
uniform vec2 windowSize;
out vec2 glyph;
void main() {
    glyph = inGlyph;
    gl_Position = vec4(2.0 * inPixel.x / windowSize.x - 1.0, 1.0 - 2.0 * inPixel.y / windowSize.y, 0.0, 1.0);
}

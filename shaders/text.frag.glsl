#version 330 core
in vec2 glyph;
uniform sampler2D font;   // 1 channel, 1 where a glyph pixel is set
uniform vec4 textColor;
uniform vec4 panelColor;
out vec4 fragColor;
void main() {
    if (glyph.x < 0.0) {
        fragColor = panelColor;
        return;
    }
    float on = texelFetch(font, ivec2(glyph), 0).r;
    if (on < 0.5) discard;
    fragColor = textColor;
}

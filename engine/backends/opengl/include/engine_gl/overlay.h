#pragma once

// The viewer's on-screen text and panels, drawn over framebuffer 0 with a built-in 5x7 pixel
// font (upper case, digits and common punctuation; lower case is shown in upper case).

#include <engine/math.h>

#include "engine_gl/gl.h"
#include "engine_gl/shader.h"

#include <filesystem>
#include <string>
#include <vector>

namespace engine::gl {

class TextOverlay {
public:
    // Font cells are 6x9 font pixels (a glyph and its spacing); `scale` window pixels each.
    static constexpr int kCellWidth = 6;
    static constexpr int kCellHeight = 9;

    explicit TextOverlay(const std::filesystem::path& shaderFolder, int scale = 2);
    ~TextOverlay();
    TextOverlay(const TextOverlay&) = delete;
    TextOverlay& operator=(const TextOverlay&) = delete;

    int scale() const { return scale_; }
    int textWidth(const std::string& text) const { return int(text.size()) * kCellWidth * scale_; }
    int lineHeight() const { return kCellHeight * scale_; }

    // Queue a panel (x, y, w, h in window pixels from the top-left) or a line of text whose
    // top-left corner is (x, y). Panels are drawn first, text over them, on flush().
    void panel(int x, int y, int width, int height, glm::vec4 color);
    void text(int x, int y, const std::string& line, glm::vec4 color = glm::vec4(1.0f));
    void flush(int framebufferWidth, int framebufferHeight);

private:
    struct Quad {
        glm::vec4 rect;   // x, y, w, h
        glm::vec2 glyph;  // atlas texel of the glyph's top-left corner; x < 0: panel
        glm::vec4 color;
    };
    ShaderProgram program_;
    GLuint font_ = 0, vao_ = 0, buffer_ = 0;
    int scale_;
    std::vector<Quad> panels_, glyphs_;
};

// The set pixels of character `c` in the built-in font: 7 rows of 5 bits, bit 4 the left
// column. Characters without a glyph give the glyph of '?'.
const unsigned char* glyphRows(char c);

}  // namespace engine::gl

#include "engine_gl/overlay.h"

#include <array>
#include <cctype>

namespace engine::gl {

namespace {

// The built-in font, drawn for this project: each glyph is 7 rows of 5 columns, '#' set.
struct GlyphArt {
    char c;
    const char* rows[7];
};

constexpr GlyphArt kGlyphArt[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {';', {".....", ".##..", ".##..", ".....", ".##..", "..#..", ".#..."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'\\', {".....", "#....", ".#...", "..#..", "...#.", "....#", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'[', {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."}},
    {']', {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."}},
    {'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
    {'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'|', {"..#..", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'!', {"..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
    {'\'', {"..#..", "..#..", ".#...", ".....", ".....", ".....", "....."}},
    {'"', {".#.#.", ".#.#.", ".#.#.", ".....", ".....", ".....", "....."}},
    {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
    {'#', {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."}},
    {'@', {".###.", "#...#", "#.###", "#.#.#", "#.###", "#....", ".###."}},
    {'&', {".##..", "#..#.", "#.#..", ".#...", "#.#.#", "#..#.", ".##.#"}},
    {'^', {"..#..", ".#.#.", "#...#", ".....", ".....", ".....", "....."}},
    {'$', {"..#..", ".####", "#.#..", ".###.", "..#.#", "####.", "..#.."}},
    {'`', {".#...", "..#..", "...#.", ".....", ".....", ".....", "....."}},
    {'{', {"...##", "..#..", "..#..", ".#...", "..#..", "..#..", "...##"}},
    {'}', {"##...", "..#..", "..#..", "...#.", "..#..", "..#..", "##..."}},
    {'~', {".....", ".....", ".#...", "#.#.#", "...#.", ".....", "....."}},
};

// Every printable ASCII character's rows, missing ones as '?'.
struct FontTable {
    std::array<std::array<unsigned char, 7>, 128> rows{};
    std::array<bool, 128> present{};

    FontTable() {
        for (const GlyphArt& glyph : kGlyphArt) {
            auto& target = rows[std::size_t(static_cast<unsigned char>(glyph.c))];
            for (int r = 0; r < 7; ++r) {
                unsigned char bits = 0;
                for (int column = 0; column < 5; ++column)
                    if (glyph.rows[r][column] == '#') bits |= static_cast<unsigned char>(1u << (4 - column));
                target[std::size_t(r)] = bits;
            }
            present[std::size_t(static_cast<unsigned char>(glyph.c))] = true;
        }
    }
};

const FontTable& fontTable() {
    static const FontTable table;
    return table;
}

}  // namespace

const unsigned char* glyphRows(char c) {
    const FontTable& table = fontTable();
    unsigned char code = static_cast<unsigned char>(std::toupper(static_cast<unsigned char>(c)));
    if (code >= 128 || !table.present[code]) code = '?';
    return table.rows[code].data();
}

TextOverlay::TextOverlay(const std::filesystem::path& shaderFolder, int scale)
    : program_(shaderFolder, "text.vert.glsl", "text.frag.glsl"), scale_(scale) {
    // The atlas: the 128 ASCII cells side by side, one texel per font pixel.
    const int width = 128 * kCellWidth, height = kCellHeight;
    std::vector<unsigned char> texels(std::size_t(width) * height, 0);
    for (int code = 0; code < 128; ++code) {
        const unsigned char* rows = glyphRows(char(code));
        for (int r = 0; r < 7; ++r)
            for (int column = 0; column < 5; ++column)
                if (rows[r] & (1u << (4 - column))) texels[std::size_t(r + 1) * width + std::size_t(code * kCellWidth + column)] = 255;
    }
    glGenTextures(1, &font_);
    glBindTexture(GL_TEXTURE_2D, font_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, width, height, 0, GL_RED, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &buffer_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<const void*>(2 * sizeof(float)));
    glBindVertexArray(0);
    checkErrors("setting up the text overlay");
}

TextOverlay::~TextOverlay() {
    glDeleteTextures(1, &font_);
    glDeleteBuffers(1, &buffer_);
    glDeleteVertexArrays(1, &vao_);
}

void TextOverlay::panel(int x, int y, int width, int height, glm::vec4 color) {
    panels_.push_back({glm::vec4(x, y, width, height), glm::vec2(-1.0f), color});
}

void TextOverlay::text(int x, int y, const std::string& line, glm::vec4 color) {
    for (std::size_t i = 0; i < line.size(); ++i) {
        unsigned char code = static_cast<unsigned char>(std::toupper(static_cast<unsigned char>(line[i])));
        if (code == ' ') continue;
        if (code >= 128) code = '?';
        glyphs_.push_back({glm::vec4(x + int(i) * kCellWidth * scale_, y, kCellWidth * scale_, kCellHeight * scale_),
                           glm::vec2(float(code * kCellWidth), 0.0f), color});
    }
}

void TextOverlay::flush(int framebufferWidth, int framebufferHeight) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, framebufferWidth, framebufferHeight);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    program_.use();
    program_.set("windowSize", glm::vec2(framebufferWidth, framebufferHeight));
    program_.set("font", 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, font_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    // One colour per batch: panels and glyphs go in runs of equal colour.
    for (std::vector<Quad>* quads : {&panels_, &glyphs_}) {
        std::size_t start = 0;
        while (start < quads->size()) {
            std::size_t end = start;
            std::vector<float> vertices;
            const glm::vec4 color = (*quads)[start].color;
            while (end < quads->size() && (*quads)[end].color == color) {
                const Quad& q = (*quads)[end++];
                const float x0 = q.rect.x, y0 = q.rect.y, x1 = q.rect.x + q.rect.z, y1 = q.rect.y + q.rect.w;
                // Glyph texels: the cell's kCellWidth x kCellHeight texels over the quad.
                const float g0 = q.glyph.x, g1 = q.glyph.x < 0.0f ? -1.0f : q.glyph.x + float(kCellWidth) - 0.001f;
                const float t0 = q.glyph.x < 0.0f ? -1.0f : 0.0f, t1 = q.glyph.x < 0.0f ? -1.0f : float(kCellHeight) - 0.001f;
                const float corners[6][4] = {{x0, y0, g0, t0}, {x1, y0, g1, t0}, {x1, y1, g1, t1},
                                             {x0, y0, g0, t0}, {x1, y1, g1, t1}, {x0, y1, g0, t1}};
                for (const auto& corner : corners) vertices.insert(vertices.end(), corner, corner + 4);
            }
            program_.set("textColor", color);
            program_.set("panelColor", color);
            glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(), GL_STREAM_DRAW);
            glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices.size() / 4));
            start = end;
        }
        quads->clear();
    }
    glDisable(GL_BLEND);
    checkErrors("drawing the text overlay");
}

}  // namespace engine::gl

#pragma once

// Sprite animation: frames of sprite sheets played as flipbooks, placed on a canvas by 2D
// transforms (OpenImageIO's ImageBufAlgo::warp with a chosen filter) and layered with alpha
// over a background (ImageBufAlgo::over), bottom layer first.
//
// Images are linear RGBA with premultiplied alpha, as OpenImageIO reads them. Canvas and cell
// coordinates are pixels: x to the right, y down, (0, 0) the top-left corner.

#include <engine/image.h>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace anim2d {

// A rectangle of a sheet's image holding one frame.
struct SheetCell {
    int x = 0, y = 0, width = 0, height = 0;
};

// One image and its cells in playing order.
class SpriteSheet {
public:
    // Throws engine::Error if a cell is empty or leaves the image, or there are no cells or
    // more than kMaxSheetFrames.
    SpriteSheet(engine::Image image, std::vector<SheetCell> cells);
    // `count` cells of a grid of columns x rows equal cells, row by row from the top left.
    static SpriteSheet grid(engine::Image image, int columns, int rows, int count);

    const engine::Image& image() const { return image_; }  // RGBA
    int cellCount() const { return int(cells_.size()); }
    const SheetCell& cell(int index) const { return cells_[std::size_t(index)]; }

private:
    engine::Image image_;
    std::vector<SheetCell> cells_;
};

// Any image as RGBA: grey is spread over R, G and B; a missing alpha is 1.
engine::Image toRgba(const engine::Image& image);

enum class Playback { Repeat, Once, PingPong };

// Which cell a sheet shows at a time: cells advance at framesPerSecond from time 0; after the
// last, Repeat starts again, Once holds the last and PingPong plays backwards and forwards.
struct Flipbook {
    double framesPerSecond = 12.0;
    Playback playback = Playback::Repeat;
    int cellAt(double seconds, int cellCount) const;
};

// Where a cell goes: canvas point = translate + R(rotate) H(shear) S(scale) (cell point - pivot).
// rotate is in degrees, clockwise on the canvas (y points down); shear (kx, ky) moves x by
// kx y and y by ky x.
struct Placement {
    glm::dvec2 translate{0.0};
    double rotate = 0.0;
    glm::dvec2 scale{1.0};
    glm::dvec2 shear{0.0};

    // The matrix (column vectors, homogeneous) from cell pixels to canvas pixels, the pivot
    // given in cell pixels.
    glm::dmat3 canvasFromCell(glm::dvec2 pivot) const;
};

// Each field linearly from `from` (t = 0) to `to` (t = 1).
Placement interpolate(const Placement& from, const Placement& to, double t);

struct PlacementKey {
    double time = 0.0;  // seconds
    Placement placement;
};

struct SpriteLayer {
    std::shared_ptr<const SpriteSheet> sheet;
    Flipbook flipbook;
    glm::dvec2 pivot{0.5};              // fraction of the cell's width and height
    std::vector<PlacementKey> keys;     // times strictly increasing; none: the identity placement
    std::string filter = "triangle";    // an OpenImageIO Filter2D name: box, triangle, lanczos3, ...

    // Held before the first key and after the last, linear between keys.
    Placement placementAt(double seconds) const;
};

struct SpriteAnimation {
    int width = 0, height = 0;            // canvas pixels
    double framesPerSecond = 12.0;        // of the output
    int frameCount = 1;
    glm::vec3 background{0.0f};           // opaque colour under everything, unless backgroundImage
    std::optional<engine::Image> backgroundImage;  // RGBA, the canvas's size
    std::vector<SpriteLayer> layers;      // bottom first

    double frameTime(int frame) const { return frame / framesPerSecond; }
    // The canvas at output frame `frame`, RGBA. Throws engine::Error if OpenImageIO fails.
    engine::Image render(int frame) const;
};

// Reads an animation file (docs/2d-animation.md, "Sprite animations") with its sheets and
// atlases. Bad input throws engine::SceneError naming file:line:column and the key.
SpriteAnimation readSpriteAnimation(const std::filesystem::path& path);

}  // namespace anim2d

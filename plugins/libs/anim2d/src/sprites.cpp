// Sprite sheets, flipbooks, placements and their compositing through OpenImageIO, and the
// animation files that describe them.

#include <anim2d/limits.h>
#include <anim2d/sprites.h>

#include "json_file.h"

#include <engine/error.h>
#include <engine/properties.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <glm/mat2x2.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace anim2d {

// ---------------------------------------------------------------------------------------------
// Sheets

SpriteSheet::SpriteSheet(engine::Image image, std::vector<SheetCell> cells) : image_(std::move(image)), cells_(std::move(cells)) {
    if (cells_.empty() || cells_.size() > std::size_t(kMaxSheetFrames))
        throw engine::Error("a sprite sheet needs 1 to " + std::to_string(kMaxSheetFrames) + " cells, not " + std::to_string(cells_.size()));
    for (std::size_t i = 0; i < cells_.size(); ++i) {
        const SheetCell& c = cells_[i];
        // Each bound compared on its own, so that no sum of two large numbers can overflow.
        if (c.width < 1 || c.height < 1 || c.x < 0 || c.y < 0 || c.x > image_.width - c.width || c.y > image_.height - c.height)
            throw engine::Error("cell " + std::to_string(i) + " (" + std::to_string(c.width) + "x" + std::to_string(c.height) + " at " +
                                std::to_string(c.x) + ", " + std::to_string(c.y) + ") is not inside the " + std::to_string(image_.width) +
                                "x" + std::to_string(image_.height) + " sheet");
    }
}

SpriteSheet SpriteSheet::grid(engine::Image image, int columns, int rows, int count) {
    if (columns < 1 || rows < 1 || std::int64_t(columns) * rows > kMaxSheetFrames || count < 1 || count > columns * rows)
        throw engine::Error("a grid of " + std::to_string(columns) + " x " + std::to_string(rows) + " cells cannot hold " +
                            std::to_string(count) + " (at most " + std::to_string(kMaxSheetFrames) + " cells)");
    if (image.width % columns != 0 || image.height % rows != 0)
        throw engine::Error("the " + std::to_string(image.width) + "x" + std::to_string(image.height) + " sheet does not divide into " +
                            std::to_string(columns) + " columns and " + std::to_string(rows) + " rows of whole pixels");
    const int width = image.width / columns, height = image.height / rows;
    std::vector<SheetCell> cells;
    for (int i = 0; i < count; ++i) cells.push_back({(i % columns) * width, (i / columns) * height, width, height});
    return SpriteSheet(std::move(image), std::move(cells));
}

engine::Image toRgba(const engine::Image& image) {
    engine::Image rgba(image.width, image.height, 4);
    rgba.channelNames = {"R", "G", "B", "A"};
    const bool grey = image.channels < 3;
    const int alpha = grey ? 1 : 3;  // the channel that holds alpha, if the image has it
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const float* in = image.at(x, y);
            float* out = rgba.at(x, y);
            for (int c = 0; c < 3; ++c) out[c] = in[grey ? 0 : c];
            out[3] = image.channels > alpha ? in[alpha] : 1.0f;
        }
    }
    return rgba;
}

// ---------------------------------------------------------------------------------------------
// Timing and placement

int Flipbook::cellAt(double seconds, int cellCount) const {
    // A hair above the product, so that a frame time that is a whole number of cell times
    // (frame 3 at 30 frames/s of a 10 cells/s flipbook) never rounds down to the cell before.
    const double step = std::floor(seconds * framesPerSecond + 1e-9);
    if (cellCount <= 1 || !(step > 0.0) || !std::isfinite(step)) return 0;
    const double count = double(cellCount);
    switch (playback) {
        case Playback::Once: return int(std::min(step, count - 1.0));
        case Playback::Repeat: return int(std::fmod(step, count));
        case Playback::PingPong: {
            const double period = 2.0 * (count - 1.0);
            const double phase = std::fmod(step, period);
            return int(phase < count ? phase : period - phase);
        }
    }
    return 0;
}

glm::dmat3 Placement::canvasFromCell(glm::dvec2 pivot) const {
    const double angle = glm::radians(rotate), c = std::cos(angle), s = std::sin(angle);
    // glm matrices are column-major: each line below is one column.
    const glm::dmat2 rotation(c, s, -s, c);
    const glm::dmat2 shearing(1.0, shear.y, shear.x, 1.0);
    const glm::dmat2 scaling(scale.x, 0.0, 0.0, scale.y);
    const glm::dmat2 linear = rotation * shearing * scaling;
    const glm::dvec2 offset = translate - linear * pivot;
    return glm::dmat3(glm::dvec3(linear[0], 0.0), glm::dvec3(linear[1], 0.0), glm::dvec3(offset, 1.0));
}

Placement interpolate(const Placement& from, const Placement& to, double t) {
    const auto mix = [t](const auto& a, const auto& b) { return (1.0 - t) * a + t * b; };
    return {mix(from.translate, to.translate), mix(from.rotate, to.rotate), mix(from.scale, to.scale), mix(from.shear, to.shear)};
}

Placement SpriteLayer::placementAt(double seconds) const {
    if (keys.empty()) return {};
    if (seconds <= keys.front().time) return keys.front().placement;
    if (seconds >= keys.back().time) return keys.back().placement;
    const auto after = std::upper_bound(keys.begin(), keys.end(), seconds, [](double s, const PlacementKey& key) { return s < key.time; });
    const PlacementKey& a = *(after - 1);
    const PlacementKey& b = *after;
    return interpolate(a.placement, b.placement, (seconds - a.time) / (b.time - a.time));
}

// ---------------------------------------------------------------------------------------------
// Compositing

namespace {

OIIO::ImageSpec rgbaSpec(int width, int height) {
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
    spec.alpha_channel = 3;
    return spec;
}

// An ImageBuf over an RGBA engine::Image's pixels, which it only reads.
OIIO::ImageBuf view(const engine::Image& image) {
    return OIIO::ImageBuf(rgbaSpec(image.width, image.height), const_cast<float*>(image.pixels.data()));
}

// OpenImageIO's warp matrix multiplies row vectors (p' = p M, Imath's convention), so its
// element [i][j] is glm's column i, row j: a glm::mat3 holds the same nine numbers in the same
// order and passes as it is.
glm::mat3 warpMatrix(const glm::dmat3& canvasFromCell) { return glm::mat3(canvasFromCell); }

void check(bool ok, const char* step, const OIIO::ImageBuf& image) {
    if (!ok) throw engine::Error(std::string("sprite compositing: ") + step + " failed: " + image.geterror());
}

}  // namespace

engine::Image SpriteAnimation::render(int frame) const {
    engine::checkImageSize(width, height);
    const double seconds = frameTime(frame);
    OIIO::ImageBuf canvas(rgbaSpec(width, height));
    if (backgroundImage) {
        check(OIIO::ImageBufAlgo::copy(canvas, view(*backgroundImage)), "background copy", canvas);
    } else {
        const float colour[4] = {background.r, background.g, background.b, 1.0f};
        check(OIIO::ImageBufAlgo::fill(canvas, colour), "background fill", canvas);
    }
    for (const SpriteLayer& layer : layers) {
        if (!layer.sheet) throw engine::Error("sprite compositing: a layer has no sheet");
        const SheetCell& cell = layer.sheet->cell(layer.flipbook.cellAt(seconds, layer.sheet->cellCount()));
        const glm::dvec2 size(cell.width, cell.height);
        const glm::dmat3 canvasFromCell = layer.placementAt(seconds).canvasFromCell(layer.pivot * size);
        // A placement squashed flat (a scale passing through zero between keys) covers
        // nothing, and its matrix cannot be inverted for the warp.
        if (std::abs(glm::determinant(glm::dmat2(canvasFromCell))) < 1e-12) continue;
        const OIIO::ImageBuf cellImage = OIIO::ImageBufAlgo::cut(
            view(layer.sheet->image()), OIIO::ROI(cell.x, cell.x + cell.width, cell.y, cell.y + cell.height));
        check(!cellImage.has_error(), "cell cut", cellImage);
        OIIO::ImageBuf placed(rgbaSpec(width, height));  // transparent where the sprite is not
        check(OIIO::ImageBufAlgo::warp(placed, cellImage, warpMatrix(canvasFromCell), layer.filter, 0.0f, false,
                                       OIIO::ImageBuf::WrapBlack),
              "warp", placed);
        OIIO::ImageBuf layered;
        check(OIIO::ImageBufAlgo::over(layered, placed, canvas), "over", layered);
        canvas.swap(layered);
    }
    engine::Image result(width, height, 4);
    result.channelNames = {"R", "G", "B", "A"};
    check(canvas.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, result.pixels.data()), "read back", canvas);
    return result;
}

// ---------------------------------------------------------------------------------------------
// Animation files

namespace {

engine::Image readRgba(const engine::Properties& p, std::string_view key) {
    const std::filesystem::path path = p.getPath(key);
    try {
        return toRgba(engine::readImage(path));
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw p.error(key, e.what());
    }
}

// A sheet from an atlas file: {"image": "sheet.png", "frames": [{"x", "y", "w", "h"}, ...]}.
SpriteSheet readAtlas(const std::filesystem::path& path) {
    const engine::Properties atlas = detail::readObjectFile(path);
    engine::Image image = readRgba(atlas, "image");
    if (!atlas.has("frames")) throw atlas.error("frames", "required key is missing (an array of {\"x\", \"y\", \"w\", \"h\"} in pixels)");
    detail::checkArraySize(atlas, "frames", kMaxSheetFrames);
    std::vector<SheetCell> cells;
    for (const engine::Properties& frame : atlas.getObjectArray("frames")) {
        const SheetCell cell{frame.getRequired<int>("x", engine::Range{0, double(image.width - 1)}),
                             frame.getRequired<int>("y", engine::Range{0, double(image.height - 1)}),
                             frame.getRequired<int>("w", engine::Range{1, double(image.width)}),
                             frame.getRequired<int>("h", engine::Range{1, double(image.height)})};
        if (cell.x > image.width - cell.width) throw frame.error("w", "the frame leaves the " + std::to_string(image.width) + "-pixel wide image");
        if (cell.y > image.height - cell.height) throw frame.error("h", "the frame leaves the " + std::to_string(image.height) + "-pixel high image");
        cells.push_back(cell);
    }
    atlas.checkAllUsed();
    return SpriteSheet(std::move(image), std::move(cells));
}

std::shared_ptr<const SpriteSheet> readSheet(const engine::Properties& layer) {
    if (layer.has("atlas")) {
        if (layer.has("sheet")) throw layer.error("sheet", "a layer takes either \"sheet\" (a grid) or \"atlas\", not both");
        const std::filesystem::path atlas = layer.getPath("atlas");
        try {
            return std::make_shared<SpriteSheet>(readAtlas(atlas));
        } catch (const engine::SceneError&) {
            throw;
        } catch (const engine::Error& e) {
            throw layer.error("atlas", atlas.string() + ": " + e.what());
        }
    }
    if (!layer.has("sheet")) throw layer.error("sheet", "required key is missing (a sprite sheet image, or \"atlas\")");
    engine::Image image = readRgba(layer, "sheet");
    const int columns = layer.get<int>("columns", 1, engine::Range{1, double(kMaxSheetFrames)});
    const int rows = layer.get<int>("rows", 1, engine::Range{1, double(kMaxSheetFrames)});
    const std::int64_t cells = std::int64_t(columns) * rows;
    const int count = layer.get<int>("count", int(std::min<std::int64_t>(cells, kMaxSheetFrames)), engine::Range{1, double(cells)});
    try {
        return std::make_shared<SpriteSheet>(SpriteSheet::grid(std::move(image), columns, rows, count));
    } catch (const engine::Error& e) {
        throw layer.error("sheet", e.what());
    }
}

Placement readPlacement(const engine::Properties& p) {
    Placement placement;
    placement.translate = glm::dvec2(p.get<glm::vec2>("translate", glm::vec2(0.0f)));
    placement.rotate = p.get<double>("rotate", 0.0);
    placement.scale = glm::dvec2(p.get<glm::vec2>("scale", glm::vec2(1.0f)));
    placement.shear = glm::dvec2(p.get<glm::vec2>("shear", glm::vec2(0.0f)));
    if (std::abs(glm::determinant(glm::dmat2(placement.canvasFromCell(glm::dvec2(0.0))))) < 1e-12)
        throw p.error(p.has("shear") ? "shear" : "scale", "the placement squashes the sprite flat (its matrix has determinant 0)");
    return placement;
}

std::vector<PlacementKey> readKeys(const engine::Properties& layer) {
    if (!layer.has("keys")) return {{0.0, readPlacement(layer)}};  // a still layer
    detail::checkArraySize(layer, "keys", kMaxKeys);
    std::vector<PlacementKey> keys;
    for (const engine::Properties& key : layer.getObjectArray("keys")) {
        const double time = key.getRequired<double>("time");
        if (!keys.empty() && time <= keys.back().time)
            throw key.error("time", "key times must be strictly increasing: " + std::to_string(time) + " does not come after " +
                                        std::to_string(keys.back().time));
        keys.push_back({time, readPlacement(key)});
    }
    if (keys.empty()) throw layer.error("keys", "a layer needs at least one key");
    return keys;
}

SpriteLayer readLayer(const engine::Properties& p, double animationFps) {
    SpriteLayer layer;
    layer.sheet = readSheet(p);
    layer.flipbook.framesPerSecond = p.get<double>("fps", animationFps, engine::Range::positive());
    const std::string playback = p.getEnum("playback", "repeat", {"repeat", "once", "pingpong"});
    layer.flipbook.playback = playback == "once" ? Playback::Once : playback == "pingpong" ? Playback::PingPong : Playback::Repeat;
    layer.pivot = glm::dvec2(p.get<glm::vec2>("pivot", glm::vec2(0.5f)));
    layer.filter = p.getEnum("filter", "triangle",
                             {"box", "triangle", "gaussian", "catmull-rom", "blackman-harris", "lanczos3", "mitchell", "bspline", "cubic"});
    layer.keys = readKeys(p);
    return layer;
}

}  // namespace

SpriteAnimation readSpriteAnimation(const std::filesystem::path& path) {
    const engine::Properties root = detail::readObjectFile(path);
    SpriteAnimation animation;
    animation.width = root.getRequired<int>("width", engine::Range{1, double(engine::kMaxImageSide)});
    animation.height = root.getRequired<int>("height", engine::Range{1, double(engine::kMaxImageSide)});
    try {
        engine::checkImageSize(animation.width, animation.height);
    } catch (const engine::Error& e) {
        throw root.error("height", e.what());
    }
    animation.framesPerSecond = root.get<double>("fps", animation.framesPerSecond, engine::Range::positive());
    animation.frameCount = root.get<int>("frames", animation.frameCount, engine::Range{1, double(kMaxFrames)});
    animation.background = root.getColor("background", animation.background);
    if (root.has("background_image")) {
        engine::Image image = readRgba(root, "background_image");
        if (image.width != animation.width || image.height != animation.height)
            throw root.error("background_image", "the image is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                                     ", the canvas " + std::to_string(animation.width) + "x" + std::to_string(animation.height));
        animation.backgroundImage = std::move(image);
    }
    detail::checkArraySize(root, "layers", kMaxLayers);
    for (const engine::Properties& layer : root.getObjectArray("layers")) animation.layers.push_back(readLayer(layer, animation.framesPerSecond));
    root.checkAllUsed();
    return animation;
}

}  // namespace anim2d

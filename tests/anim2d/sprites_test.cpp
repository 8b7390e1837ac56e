// Sprites: flipbook timing, placement (translate, rotate, scale, shear) through OIIO's warp,
// alpha over the background, and the animation and atlas files with their errors.

#include "anim2d_test_support.h"

#include <anim2d/sprites.h>

#include <gtest/gtest.h>

#include <memory>

namespace {

using anim2d::Playback;
using anim2d::SpriteAnimation;
using anim2d::SpriteLayer;
using anim2dtest::makeImage;

// A sheet of `cells` 4x4 cells side by side, every pixel opaque and distinct: R is the cell,
// G and B the pixel's column and row within the cell, scaled into [0, 1].
engine::Image numberedSheet(int cells) {
    return makeImage(4 * cells, 4, 4, [](int x, int y, int c) {
        const float values[4] = {float(x / 4) / 8.0f, float(x % 4) / 4.0f, float(y) / 4.0f, 1.0f};
        return values[c];
    });
}

SpriteLayer layerOf(engine::Image sheet, int cells, anim2d::Placement placement, std::string filter = "triangle") {
    SpriteLayer layer;
    layer.sheet = std::make_shared<anim2d::SpriteSheet>(anim2d::SpriteSheet::grid(std::move(sheet), cells, 1, cells));
    layer.keys = {{0.0, placement}};
    layer.pivot = {0.0, 0.0};
    layer.filter = std::move(filter);
    return layer;
}

SpriteAnimation canvas(int width, int height, glm::vec3 background) {
    SpriteAnimation animation;
    animation.width = width;
    animation.height = height;
    animation.background = background;
    return animation;
}

TEST(Flipbook, RepeatsHoldsOrPingPongs) {
    anim2d::Flipbook book{4.0, Playback::Repeat};
    const double times[] = {0.0, 0.24, 0.25, 0.75, 1.0, 1.3, 2.0};
    const int repeat[] = {0, 0, 1, 3, 0, 1, 0};
    const int once[] = {0, 0, 1, 3, 3, 3, 3};
    const int pingPong[] = {0, 0, 1, 3, 2, 1, 2};  // 0 1 2 3 2 1 0 1 2 ...
    for (int i = 0; i < 7; ++i) {
        book.playback = Playback::Repeat;
        EXPECT_EQ(book.cellAt(times[i], 4), repeat[i]) << times[i];
        book.playback = Playback::Once;
        EXPECT_EQ(book.cellAt(times[i], 4), once[i]) << times[i];
        book.playback = Playback::PingPong;
        EXPECT_EQ(book.cellAt(times[i], 4), pingPong[i]) << times[i];
    }
    // Frame 3 of 30 frames/s is cell 1 of a 10 cells/s book, though 3/30 * 10 rounds below 1.
    book = {10.0, Playback::Repeat};
    EXPECT_EQ(book.cellAt(3.0 / 30.0, 4), 1);
    EXPECT_EQ(book.cellAt(-1.0, 4), 0);
    EXPECT_EQ(book.cellAt(1e300, 4), book.cellAt(1e300, 4));  // huge times stay defined
}

TEST(SpritePlacement, AWholePixelTranslationCopiesTheCell) {
    SpriteAnimation animation = canvas(16, 12, {0.0f, 0.0f, 1.0f});
    anim2d::Placement placement;
    placement.translate = {9.0, 5.0};
    animation.layers.push_back(layerOf(numberedSheet(1), 1, placement));
    const engine::Image frame = animation.render(0);
    const engine::Image& cell = animation.layers[0].sheet->image();
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 16; ++x) {
            const bool inside = x >= 9 && x < 13 && y >= 5 && y < 9;
            for (int c = 0; c < 4; ++c) {
                const float expected = inside ? cell.at(x - 9, y - 5)[c] : (c >= 2 ? 1.0f : 0.0f);
                ASSERT_NEAR(frame.at(x, y)[c], expected, 1e-6f) << x << ", " << y << " channel " << c;
            }
        }
    }
}

TEST(SpritePlacement, AQuarterTurnTurnsTheCellClockwiseAboutItsPivot) {
    SpriteAnimation animation = canvas(12, 12, glm::vec3(0.0f));
    anim2d::Placement placement;
    placement.translate = {6.0, 6.0};
    placement.rotate = 90.0;
    SpriteLayer layer = layerOf(numberedSheet(1), 1, placement);
    layer.pivot = {0.5, 0.5};  // the cell's centre, (2, 2)
    animation.layers.push_back(layer);
    const engine::Image frame = animation.render(0);
    const engine::Image& cell = animation.layers[0].sheet->image();
    int covered = 0;
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 12; ++x) {
            // Clockwise (y down) takes the cell's x axis to the canvas's y axis, so canvas
            // offset (dx, dy) from the centre shows the cell at (dy, -dx) from its pivot.
            const glm::dvec2 offset = glm::dvec2(x + 0.5, y + 0.5) - placement.translate;
            const glm::dvec2 source = glm::dvec2(offset.y, -offset.x) + 2.0;
            const bool inside = source.x > 0 && source.x < 4 && source.y > 0 && source.y < 4;
            for (int c = 0; c < 4; ++c) {
                const float expected = inside ? cell.at(int(source.x), int(source.y))[c] : (c == 3 ? 1.0f : 0.0f);
                ASSERT_NEAR(frame.at(x, y)[c], expected, 1e-5f) << x << ", " << y << " channel " << c;
            }
            covered += inside;
        }
    }
    EXPECT_EQ(covered, 16);
}

// The coverage (sum of alpha) of a placed opaque 4x4 cell over a transparent canvas is the
// cell's area times the placement's determinant, whatever the filter spreads.
double coverage(const anim2d::Placement& placement) {
    const engine::Image white = makeImage(4, 4, 4, [](int, int, int) { return 1.0f; });
    SpriteAnimation animation = canvas(48, 48, glm::vec3(0.0f));
    SpriteLayer layer = layerOf(white, 1, placement);
    layer.pivot = {0.5, 0.5};
    animation.layers.push_back(layer);
    // over a black canvas the result's alpha is 1 everywhere; the sprite's own coverage is its
    // red channel (premultiplied white).
    const engine::Image frame = animation.render(0);
    double sum = 0.0;
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) sum += frame.at(x, y)[0];
    return sum;
}

TEST(SpritePlacement, ScaleAndShearCoverTheAreaTheirDeterminantGives) {
    anim2d::Placement placement;
    placement.translate = {24.0, 24.0};
    EXPECT_NEAR(coverage(placement), 16.0, 0.5);
    placement.scale = {2.0, 1.5};
    EXPECT_NEAR(coverage(placement), 16.0 * 3.0, 1.0);
    placement.scale = {1.0, 1.0};
    placement.shear = {0.75, 0.0};  // determinant 1: the same area, leaning
    EXPECT_NEAR(coverage(placement), 16.0, 0.5);
    placement.shear = {0.5, 0.5};  // determinant 1 - 0.25
    EXPECT_NEAR(coverage(placement), 16.0 * 0.75, 0.5);
    placement.scale = {-2.0, 2.0};  // a mirrored sprite covers as much as an upright one
    placement.shear = {0.0, 0.0};
    EXPECT_NEAR(coverage(placement), 64.0, 1.0);
}

TEST(SpriteCompositing, HalfTransparentLayersBlendOverTheBackgroundInOrder) {
    // Premultiplied: half-transparent white is (0.5, 0.5, 0.5, 0.5).
    const engine::Image halfWhite = makeImage(4, 4, 4, [](int, int, int) { return 0.5f; });
    const engine::Image opaqueRed = makeImage(4, 4, 4, [](int, int, int c) { return c == 0 || c == 3 ? 1.0f : 0.0f; });
    SpriteAnimation animation = canvas(8, 4, {0.0f, 0.0f, 1.0f});
    anim2d::Placement left, right;
    right.translate = {2.0, 0.0};
    animation.layers.push_back(layerOf(opaqueRed, 1, right));   // x 2..5, below
    animation.layers.push_back(layerOf(halfWhite, 1, left));    // x 0..3, above
    const engine::Image frame = animation.render(0);
    const auto pixel = [&](int x) { return glm::vec4(frame.at(x, 1)[0], frame.at(x, 1)[1], frame.at(x, 1)[2], frame.at(x, 1)[3]); };
    const auto near = [](glm::vec4 a, glm::vec4 b) { return glm::all(glm::lessThan(glm::abs(a - b), glm::vec4(1e-6f))); };
    EXPECT_TRUE(near(pixel(0), {0.5f, 0.5f, 1.0f, 1.0f}));   // white half over blue
    EXPECT_TRUE(near(pixel(2), {1.0f, 0.5f, 0.5f, 1.0f}));   // white half over red over blue
    EXPECT_TRUE(near(pixel(4), {1.0f, 0.0f, 0.0f, 1.0f}));   // red alone
    EXPECT_TRUE(near(pixel(7), {0.0f, 0.0f, 1.0f, 1.0f}));   // background
}

TEST(SpriteAnimation, FlipbookCellsAndKeysChangeWithTheFrame) {
    SpriteAnimation animation = canvas(20, 4, glm::vec3(0.0f));
    animation.framesPerSecond = 2.0;
    SpriteLayer layer = layerOf(numberedSheet(2), 2, {});
    layer.flipbook = {1.0, Playback::Repeat};
    anim2d::Placement moved;
    moved.translate = {16.0, 0.0};
    layer.keys = {{0.0, {}}, {2.0, moved}};  // 8 pixels a second
    animation.layers.push_back(layer);
    const glm::ivec2 expected[] = {{0, 0}, {4, 0}, {8, 1}, {12, 1}, {16, 0}, {16, 0}};  // {left edge, cell} per frame
    for (int frame = 0; frame < 6; ++frame) {
        const engine::Image image = animation.render(frame);
        const int left = expected[frame].x;
        EXPECT_NEAR(image.at(left, 1)[0], float(expected[frame].y) / 8.0f, 1e-6f) << "frame " << frame;
        EXPECT_NEAR(image.at(left + 1, 2)[1], 0.25f, 1e-6f) << "frame " << frame;
        if (left > 0) {
            EXPECT_NEAR(image.at(left - 1, 1)[1], 0.0f, 1e-6f) << "frame " << frame;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Files

class SpriteFiles : public ::testing::Test {
protected:
    void SetUp() override {
        folder = anim2dtest::testFolder();
        engine::WriteOptions exact{engine::PixelFormat::Float, true};
        engine::writeImage(folder / "sheet.exr", numberedSheet(3), exact);
    }
    std::filesystem::path write(const std::string& name, const std::string& text) { return anim2dtest::writeText(folder / name, text); }
    std::string errorReading(const std::filesystem::path& file) {
        return anim2dtest::errorOf([&] { anim2d::readSpriteAnimation(file); });
    }
    std::filesystem::path folder;
};

TEST_F(SpriteFiles, GridAndAtlasSheetsGiveTheSameFrames) {
    write("atlas.json", R"({"image": "sheet.exr", "frames": [{"x": 8, "y": 0, "w": 4, "h": 4}, {"x": 0, "y": 0, "w": 4, "h": 4}]})");
    const auto file = write("walk.json", R"({"width": 12, "height": 6, "fps": 4, "frames": 3, "background": [0.1, 0.2, 0.3],
      "layers": [{"sheet": "sheet.exr", "columns": 3, "count": 3, "fps": 4, "pivot": [0, 0], "translate": [1, 1]},
                 {"atlas": "atlas.json", "fps": 4, "playback": "once", "pivot": [0, 0], "filter": "box",
                  "keys": [{"time": 0, "translate": [7, 1]}, {"time": 10, "translate": [7, 1]}]}]})");
    const SpriteAnimation animation = anim2d::readSpriteAnimation(file);
    EXPECT_EQ(animation.frameCount, 3);
    ASSERT_EQ(animation.layers.size(), 2u);
    EXPECT_EQ(animation.layers[0].sheet->cellCount(), 3);
    EXPECT_EQ(animation.layers[1].sheet->cellCount(), 2);
    const int gridCells[] = {0, 1, 2}, atlasCells[] = {2, 0, 0};
    for (int frame = 0; frame < 3; ++frame) {
        const engine::Image image = animation.render(frame);
        EXPECT_NEAR(image.at(1, 1)[0], gridCells[frame] / 8.0f, 1e-6f) << frame;
        EXPECT_NEAR(image.at(7, 1)[0], atlasCells[frame] / 8.0f, 1e-6f) << frame;
        EXPECT_NEAR(image.at(0, 0)[2], 0.3f, 1e-6f) << frame;
    }
}

TEST_F(SpriteFiles, AnimationErrorsNameTheFileLineColumnAndKey) {
    const std::string playback = errorReading(write("playback.json", "{\"width\": 4, \"height\": 4,\n \"layers\": [{\"sheet\": \"sheet.exr\", \"playback\": \"bounce\"}]}"));
    EXPECT_NE(playback.find("playback.json:2:48: layers[0].playback:"), std::string::npos) << playback;
    const std::string typo = errorReading(write("typo.json", "{\"width\": 4, \"height\": 4, \"fsp\": 3}"));
    EXPECT_NE(typo.find("typo.json:1:27: fsp:"), std::string::npos) << typo;
    EXPECT_NE(typo.find("fps"), std::string::npos) << typo;  // did you mean
    const std::string grid = errorReading(write("grid.json", "{\"width\": 4, \"height\": 4, \"layers\": [{\"sheet\": \"sheet.exr\", \"columns\": 5}]}"));
    EXPECT_NE(grid.find("grid.json:1:48: layers[0].sheet:"), std::string::npos) << grid;
    EXPECT_NE(grid.find("does not divide"), std::string::npos) << grid;
    const std::string missing = errorReading(write("missing.json", "{\"width\": 4, \"height\": 4, \"layers\": [{\"sheet\": \"none.png\"}]}"));
    EXPECT_NE(missing.find("missing.json:1:48: layers[0].sheet:"), std::string::npos) << missing;
    const std::string flat = errorReading(write("flat.json", "{\"width\": 4, \"height\": 4, \"layers\": [{\"sheet\": \"sheet.exr\", \"scale\": [0, 1]}]}"));
    EXPECT_NE(flat.find("flat.json:1:70: layers[0].scale:"), std::string::npos) << flat;
    const std::string order = errorReading(write("order.json", "{\"width\": 4, \"height\": 4, \"layers\": [{\"sheet\": \"sheet.exr\",\n \"keys\": [{\"time\": 1}, {\"time\": 1}]}]}"));
    EXPECT_NE(order.find("order.json:2:33: layers[0].keys[1].time:"), std::string::npos) << order;
    const std::string huge = errorReading(write("huge.json", "{\"width\": 16384, \"height\": 16384}"));
    EXPECT_NE(huge.find("huge.json:1:28: height:"), std::string::npos) << huge;
}

TEST_F(SpriteFiles, AtlasErrorsNameTheAtlasFileLineColumnAndKey) {
    write("outside.json", "{\"image\": \"sheet.exr\",\n \"frames\": [{\"x\": 0, \"y\": 0, \"w\": 4, \"h\": 4},\n  {\"x\": 10, \"y\": 0, \"w\": 4, \"h\": 4}]}");
    const std::string outside = errorReading(write("uses_outside.json", R"({"width": 4, "height": 4, "layers": [{"atlas": "outside.json"}]})"));
    EXPECT_NE(outside.find("outside.json:3:26: frames[1].w:"), std::string::npos) << outside;
    write("unknown.json", "{\"image\": \"sheet.exr\", \"frames\": [{\"x\": 0, \"y\": 0, \"w\": 4, \"h\": 4, \"rotated\": false}]}");
    const std::string unknown = errorReading(write("uses_unknown.json", R"({"width": 4, "height": 4, "layers": [{"atlas": "unknown.json"}]})"));
    EXPECT_NE(unknown.find("unknown.json:1:68: frames[0].rotated:"), std::string::npos) << unknown;
    write("noframes.json", "{\"image\": \"sheet.exr\"}");
    const std::string noFrames = errorReading(write("uses_noframes.json", R"({"width": 4, "height": 4, "layers": [{"atlas": "noframes.json"}]})"));
    EXPECT_NE(noFrames.find("noframes.json:1:1: frames:"), std::string::npos) << noFrames;
    write("broken.json", "{\"image\": \"sheet.exr\", \"frames\": [}");
    const std::string broken = errorReading(write("uses_broken.json", R"({"width": 4, "height": 4, "layers": [{"atlas": "broken.json"}]})"));
    EXPECT_NE(broken.find("broken.json:1:"), std::string::npos) << broken;
}

}  // namespace

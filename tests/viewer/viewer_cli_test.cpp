// Runs build/bin/viewer as a user would: headless images and masks, frame sequences and the
// refusals (no display, a broken shader, wrong command lines). window_test.cpp opens a window.

#include "spawn_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = ENGINE_SOURCE_DIR;

using viewer_test::Outcome;
using viewer_test::outputFolder;
using viewer_test::run;
using viewer_test::viewer;

const std::string kCornell = (kSource / "tests/golden/cornell-whitted.json").string();

TEST(ViewerCli, HelpListsTheHeadlessAndWindowFlags) {
    const Outcome outcome = viewer({"--help"}, outputFolder("help"));
    EXPECT_EQ(outcome.status, 0);
    for (const char* flag : {"--headless", "--mask", "--frames", "--exit-after", "--screenshot", "--shader-dir"})
        EXPECT_NE(outcome.output.find(flag), std::string::npos) << flag;
}

TEST(ViewerCli, WrongCommandLinesExitWithStatusTwo) {
    const fs::path folder = outputFolder("usage");
    EXPECT_EQ(viewer({kCornell, "--headless"}, folder).status, 2);                       // no -o
    EXPECT_EQ(viewer({kCornell, "-o", "x.png"}, folder).status, 2);                      // -o without --headless
    EXPECT_EQ(viewer({kCornell, "--headless", "-o", "x.png", "--exit-after", "2"}, folder).status, 2);
    EXPECT_EQ(viewer({kCornell, "--samples", "0"}, folder).status, 2);
    const Outcome unknown = viewer({kCornell, "--frobnicate"}, folder);
    EXPECT_EQ(unknown.status, 2);
    EXPECT_NE(unknown.output.find("unknown option --frobnicate"), std::string::npos) << unknown.output;
}

TEST(ViewerCli, HeadlessWritesTheImageAndTheMask) {
    const fs::path folder = outputFolder("headless");
    const Outcome outcome = viewer({kCornell, "--headless", "-o", (folder / "out.png").string(), "--mask",
                                    (folder / "mask.png").string(), "--width", "64", "--height", "48"},
                                   folder);
    ASSERT_EQ(outcome.status, 0) << outcome.output;
    const engine::Image color = engine::readImage(folder / "out.png");
    EXPECT_EQ(color.width, 64);
    EXPECT_EQ(color.height, 48);
    const engine::Image mask = engine::readImage(folder / "mask.png");
    ASSERT_EQ(mask.channels, 1);
    std::size_t on = 0;
    for (float v : mask.pixels) {
        EXPECT_TRUE(v == 0.0f || v == 1.0f) << "the mask holds only 0 and 255";
        on += v > 0.5f ? 1 : 0;
    }
    // The closed box fills the view except above the ceiling's front edge.
    EXPECT_GT(on, mask.pixels.size() / 2);
    EXPECT_LT(on, mask.pixels.size());
}

TEST(ViewerCli, HeadlessFrameSequencesAreNumbered) {
    const fs::path folder = outputFolder("frames");
    const Outcome outcome = viewer({(kSource / "scenes/animated.json").string(), "--headless", "-o",
                                    (folder / "anim.png").string(), "--frames", "0-2", "--width", "32", "--height", "24", "-q"},
                                   folder);
    ASSERT_EQ(outcome.status, 0) << outcome.output;
    for (const char* name : {"anim.0000.png", "anim.0001.png", "anim.0002.png"}) EXPECT_TRUE(fs::exists(folder / name)) << name;
    EXPECT_FALSE(fs::exists(folder / "anim.0003.png"));
}

// A morph texture plays in a headless sequence: one viewer draws frames 0 and 1 (t = 0 and 0.5
// at 2 frames per second), and its frame 1 is the image of a viewer drawing frame 1 alone, the
// dissolve half-way, not frame 0 again (the texture is baked again for the new time).
TEST(ViewerCli, HeadlessSequencesFollowAnimatedTextures) {
    const fs::path folder = outputFolder("morph");
    const auto grey = [](float value) {
        engine::Image image(4, 4, 3);
        std::fill(image.pixels.begin(), image.pixels.end(), value);
        return image;
    };
    const engine::WriteOptions exact{engine::PixelFormat::Float, true};
    engine::writeImage(folder / "dark.exr", grey(0.1f), exact);
    engine::writeImage(folder / "light.exr", grey(0.9f), exact);
    std::ofstream(folder / "lines.json") << R"({"lines": [{"source": [0, 0, 4, 0], "target": [0, 0, 4, 4]}]})";
    std::ofstream(folder / "scene.json") << R"({"version": 1,
      "render": {"width": 32, "height": 24, "fps": 2},
      "textures": {"fade": {"type": "morph", "first": "dark.exr", "second": "light.exr", "lines": "lines.json", "duration": 1}},
      "materials": {"screen": {"type": "emissive", "radiance": "fade"}},
      "geometries": {"panel": {"type": "quad", "size": [4, 4]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 3], "to": [0, 0, 0], "fov": 40}],
      "nodes": [{"name": "panel", "geometry": "panel", "material": "screen"}]})";
    const std::string scene = (folder / "scene.json").string();
    const Outcome sequence = viewer({scene, "--headless", "-o", (folder / "seq.png").string(), "--frames", "0-1", "-q"}, folder);
    ASSERT_EQ(sequence.status, 0) << sequence.output;
    const Outcome alone = viewer({scene, "--headless", "-o", (folder / "alone.png").string(), "--frames", "1-1", "-q"}, folder);
    ASSERT_EQ(alone.status, 0) << alone.output;
    const engine::Image first = engine::readImage(folder / "seq.0000.png"), second = engine::readImage(folder / "seq.0001.png");
    const engine::Image reference = engine::readImage(folder / "alone.0001.png");
    EXPECT_NEAR(first.at(16, 12)[0], 0.1f, 0.01f);
    EXPECT_NEAR(second.at(16, 12)[0], 0.5f, 0.01f);
    EXPECT_EQ(engine::compareImages(second, reference, 1e-4f).failingPixels, 0u);
}

TEST(ViewerCli, NoDisplayWithoutHeadlessIsAClearError) {
    const fs::path folder = outputFolder("no-display");
    const Outcome outcome = viewer({kCornell}, folder, {"DISPLAY", "WAYLAND_DISPLAY"});
    EXPECT_EQ(outcome.status, 1) << outcome.output;
    EXPECT_NE(outcome.output.find("no display"), std::string::npos) << outcome.output;
    EXPECT_NE(outcome.output.find("--headless"), std::string::npos) << outcome.output;
}

// An image past the engine's limits (16384 x 16384: each side allowed, the pixel count not) is
// refused before anything is allocated, whether the size comes from the scene (the loader names
// render.width) or the command line: a clear error within seconds, not an 8 GB multisampled
// framebuffer.
TEST(ViewerCli, RefusesOversizedImagesBeforeAllocating) {
    const fs::path folder = outputFolder("oversized");
    const fs::path scene = folder / "huge.json";
    std::ofstream(scene) << R"({"version": 1, "render": {"width": 16384, "height": 16384},
      "geometries": {"ball": {"type": "sphere"}}, "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5]}],
      "nodes": [{"name": "ball", "geometry": "ball"}]})";
    for (const std::vector<std::string>& size : {std::vector<std::string>{}, {"--width", "12000", "--height", "12000"}}) {
        std::vector<std::string> arguments = {size.empty() ? scene.string() : kCornell, "--headless", "-o",
                                              (folder / "out.png").string()};
        arguments.insert(arguments.end(), size.begin(), size.end());
        const auto begun = std::chrono::steady_clock::now();
        const Outcome outcome = viewer(arguments, folder);
        EXPECT_LT(std::chrono::steady_clock::now() - begun, std::chrono::seconds(20));
        EXPECT_EQ(outcome.status, 1) << outcome.output;
        EXPECT_NE(outcome.output.find("the limit of"), std::string::npos) << outcome.output;
        EXPECT_FALSE(fs::exists(folder / "out.png"));
    }
}

TEST(ViewerCli, ABrokenShaderFailsNamingFileAndLine) {
    const fs::path folder = outputFolder("broken-shader");
    const fs::path shaders = folder / "shaders";
    fs::copy(kSource / "shaders", shaders);
    // Line 3 of the fragment shader becomes a statement that cannot compile.
    std::ifstream in(shaders / "scene.frag.glsl");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    in.close();
    ASSERT_GT(lines.size(), 3u);
    lines[2] = "this is not GLSL;";
    std::ofstream out(shaders / "scene.frag.glsl");
    for (const std::string& line : lines) out << line << "\n";
    out.close();

    const Outcome outcome =
        viewer({kCornell, "--headless", "-o", (folder / "x.png").string(), "--shader-dir", shaders.string()}, folder);
    EXPECT_EQ(outcome.status, 1) << outcome.output;
    EXPECT_NE(outcome.output.find((shaders / "scene.frag.glsl").string() + ":3:"), std::string::npos) << outcome.output;
    EXPECT_FALSE(fs::exists(folder / "x.png"));
}

TEST(ViewerCli, MissingShaderFolderIsAClearError) {
    const fs::path folder = outputFolder("missing-shaders");
    const Outcome outcome =
        viewer({kCornell, "--headless", "-o", (folder / "x.png").string(), "--shader-dir", (folder / "nowhere").string()}, folder);
    EXPECT_EQ(outcome.status, 1);
    EXPECT_NE(outcome.output.find("cannot read shader"), std::string::npos) << outcome.output;
}

}  // namespace

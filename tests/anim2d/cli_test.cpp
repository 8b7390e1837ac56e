// The anim2d command end to end: morph and sprites write numbered frames or an animated GIF,
// bad input fails with a located message and exit code 1, bad usage with exit code 2.

#include "anim2d_test_support.h"

#include "process_support.h"

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace {

using RunResult = engine_test::Outcome;

std::vector<RunResult> runAll(const std::vector<std::string>& argumentLists) { return engine_test::runTogether(ANIM2D_BINARY, argumentLists); }

TEST(Anim2dCommand, WritesMorphAndSpriteFramesAndRefusesBadInput) {
    const auto folder = anim2dtest::testFolder();
    const std::string images = ANIM2D_TEST_IMAGES;
    const std::string f = folder.string() + "/";
    anim2dtest::writeText(folder / "identity.json", R"({"lines": [{"source": [10, 20, 200, 30], "target": [10, 20, 200, 30]}]})");
    anim2dtest::writeText(folder / "bad_lines.json", "{\"lines\": [],\n \"weigths\": 1}");
    engine::writeImage(folder / "dot.png", anim2dtest::makeImage(2, 2, 4, [](int, int, int) { return 1.0f; }));
    anim2dtest::writeText(folder / "dots.json", R"({"width": 8, "height": 8, "frames": 3, "fps": 2,
      "layers": [{"sheet": "dot.png", "pivot": [0, 0], "keys": [{"time": 0, "translate": [0, 0]}, {"time": 1, "translate": [6, 6]}]}]})");

    const std::vector<RunResult> runs = runAll({
        "morph " + images + "/camera_256.png " + images + "/astronaut_256.png --lines " + f + "identity.json -o " + f + "morph_##.png --frames 3 --quiet",
        "sprites " + f + "dots.json -o " + f + "dots_###.png",
        "morph " + images + "/camera_256.png " + images + "/coffee_256.png --lines " + f + "bad_lines.json -o " + f + "bad.png --t 0.5",
        "morph " + images + "/camera_256.png --lines " + f + "identity.json -o " + f + "one.png",
        "morph " + images + "/camera_256.png " + images + "/coffee_256.png --lines " + f + "identity.json -o " + f + "many.png --frames 4",
    });
    ASSERT_EQ(runs.size(), 5u);
    EXPECT_EQ(runs[0].status, 0) << runs[0].output;
    EXPECT_EQ(runs[0].output, "");
    // Along unmoved lines the ends are the two inputs: the command morphs the values the
    // files store, so 8-bit files come back bit for bit.
    const auto stored = [&](const std::string& name) { return engine::readDataImage(std::filesystem::path(images) / name); };
    const engine::Image camera = stored("camera_256.png"), astronaut = stored("astronaut_256.png");
    EXPECT_EQ(engine::readDataImage(folder / "morph_00.png").pixels, camera.pixels);
    EXPECT_EQ(engine::readDataImage(folder / "morph_02.png").pixels, astronaut.pixels);
    EXPECT_TRUE(std::filesystem::exists(folder / "morph_01.png"));

    EXPECT_EQ(runs[1].status, 0) << runs[1].output;
    EXPECT_NE(runs[1].output.find("wrote 3 frames of 8x8"), std::string::npos) << runs[1].output;
    const engine::Image last = engine::readImage(folder / "dots_002.png");
    EXPECT_NEAR(last.at(6, 6)[0], 1.0f, 1e-6f);  // the dot has moved to the far corner
    EXPECT_NEAR(last.at(0, 0)[0], 0.0f, 1e-6f);

    EXPECT_EQ(runs[2].status, 1) << runs[2].output;
    EXPECT_NE(runs[2].output.find("bad_lines.json:2:2: weigths: unknown key"), std::string::npos) << runs[2].output;
    EXPECT_EQ(runs[2].output.find("error: error:"), std::string::npos) << runs[2].output;
    EXPECT_FALSE(std::filesystem::exists(folder / "bad.png"));
    EXPECT_EQ(runs[3].status, 2) << runs[3].output;
    EXPECT_NE(runs[3].output.find("expected 2 input files, got 1"), std::string::npos) << runs[3].output;
    EXPECT_EQ(runs[4].status, 1) << runs[4].output;
    EXPECT_NE(runs[4].output.find("need a run of '#'"), std::string::npos) << runs[4].output;
}

// An animated GIF as OpenImageIO reads it back: its frames (8-bit RGBA) and frame rate.
struct ReadGif {
    int width = 0, height = 0;
    std::vector<std::vector<std::uint8_t>> frames;
    float framesPerSecond = 0.0f;  // 100 / the delay in hundredths of a second
};

ReadGif readGif(const std::filesystem::path& path) {
    ReadGif gif;
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        ADD_FAILURE() << OIIO::geterror();
        return gif;
    }
    gif.width = in->spec().width;
    gif.height = in->spec().height;
    int rate[2] = {0, 1};
    if (in->spec().getattribute("FramesPerSecond", OIIO::TypeRational, rate)) gif.framesPerSecond = float(rate[0]) / float(rate[1]);
    for (int subimage = 0; in->seek_subimage(subimage, 0); ++subimage) {
        const OIIO::ImageSpec& spec = in->spec();
        EXPECT_EQ(spec.nchannels, 4);
        std::vector<std::uint8_t> pixels(std::size_t(spec.image_pixels()) * 4);
        EXPECT_TRUE(in->read_image(subimage, 0, 0, 4, OIIO::TypeDesc::UINT8, pixels.data())) << in->geterror();
        gif.frames.push_back(std::move(pixels));
    }
    return gif;
}

// Mean |GIF red - expected| in 8-bit levels, expected a grey image's stored values in [0, 1].
double meanLevelsOff(const std::vector<std::uint8_t>& rgba, const engine::Image& grey) {
    double sum = 0.0;
    for (std::size_t i = 0; i < grey.pixels.size(); ++i) sum += std::abs(double(rgba[4 * i]) - 255.0 * grey.pixels[i]);
    return sum / double(grey.pixels.size());
}

TEST(Anim2dCommand, WritesAnimatedGifs) {
    const auto folder = anim2dtest::testFolder();
    const std::string images = ANIM2D_TEST_IMAGES;
    const std::string f = folder.string() + "/";
    anim2dtest::writeText(folder / "identity.json", R"({"lines": [{"source": [10, 20, 200, 30], "target": [10, 20, 200, 30]}]})");
    // A white square crossing a dark blue canvas in 4 frames at 5 frames per second.
    engine::writeImage(folder / "square.png", anim2dtest::makeImage(4, 4, 4, [](int, int, int) { return 1.0f; }));
    anim2dtest::writeText(folder / "square.json", R"({"width": 16, "height": 8, "frames": 4, "fps": 5, "background": [0, 0, 0.2],
      "layers": [{"sheet": "square.png", "pivot": [0, 0], "keys": [{"time": 0, "translate": [0, 2]}, {"time": 0.6, "translate": [12, 2]}]}]})");
    const std::string morph = "morph " + images + "/camera_256.png " + images + "/astronaut_256.png --lines " + f + "identity.json ";
    const std::vector<RunResult> runs = runAll({
        morph + "-o " + f + "morph.gif --frames 5 --fps 10 --quiet",
        "sprites " + f + "square.json -o " + f + "square.GIF",
        morph + "-o " + f + "morph_##.png --frames 3 --fps 10",
        morph + "-o " + f + "fast.gif --fps 250",
        "sprites " + f + "missing.json -o " + f + "missing.gif",
    });
    ASSERT_EQ(runs.size(), 5u);

    EXPECT_EQ(runs[0].status, 0) << runs[0].output;
    const ReadGif morphGif = readGif(folder / "morph.gif");
    EXPECT_EQ(morphGif.frames.size(), 5u);
    EXPECT_EQ(morphGif.width, 256);
    EXPECT_FLOAT_EQ(morphGif.framesPerSecond, 10.0f);  // 10 hundredths of a second a frame
    // The ends are the two inputs (grey, spread over R, G and B) up to the palette's dithering.
    const auto stored = [&](const std::string& name) { return engine::readDataImage(std::filesystem::path(images) / name); };
    const engine::Image camera = stored("camera_256.png");
    ASSERT_EQ(camera.channels, 1);
    if (morphGif.frames.size() == 5u) {
        EXPECT_LT(meanLevelsOff(morphGif.frames.front(), camera), 1.5);
        EXPECT_GT(meanLevelsOff(morphGif.frames.back(), camera), 20.0);  // the astronaut, not the camera
    }

    EXPECT_EQ(runs[1].status, 0) << runs[1].output;
    const ReadGif squareGif = readGif(folder / "square.GIF");
    ASSERT_EQ(squareGif.frames.size(), 4u);
    EXPECT_FLOAT_EQ(squareGif.framesPerSecond, 5.0f);
    // Frame k has the square's left edge at 4k pixels (12 pixels in 0.6 s, a frame every 0.2 s).
    for (int frame = 0; frame < 4; ++frame) {
        const auto pixel = [&](int x, int y) { return &squareGif.frames[std::size_t(frame)][(std::size_t(y) * 16 + std::size_t(x)) * 4]; };
        const std::uint8_t* inside = pixel(4 * frame + 1, 4);
        const std::uint8_t* outside = pixel((4 * frame + 8) % 16, 4);
        EXPECT_GE(inside[0], 250) << "frame " << frame;
        EXPECT_LE(outside[0], 5) << "frame " << frame;
        EXPECT_NEAR(outside[2], 124, 6) << "frame " << frame;  // linear 0.2 is sRGB level 124
    }

    EXPECT_EQ(runs[2].status, 2) << runs[2].output;
    EXPECT_NE(runs[2].output.find("--fps: only an animated output"), std::string::npos) << runs[2].output;
    EXPECT_EQ(runs[3].status, 2) << runs[3].output;
    EXPECT_FALSE(std::filesystem::exists(folder / "fast.gif"));
    EXPECT_EQ(runs[4].status, 1) << runs[4].output;
    // Nothing half-written is left behind: only the inputs and the two animations.
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) files.push_back(entry.path().filename().string());
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files, (std::vector<std::string>{"identity.json", "morph.gif", "square.GIF", "square.json", "square.png"}));
}

// An animation whose frame fails part-way leaves no file, not even a temporary, and an older
// file at the path as it was.
TEST(AnimatedGif, AFailedFrameLeavesTheOutputAsItWas) {
    const auto folder = anim2dtest::testFolder();
    const auto frame = [](int) { return anim2dtest::makeImage(4, 4, 3, [](int, int, int) { return 0.5f; }); };
    engine::writeAnimation(folder / "old.gif", 2, 10.0, frame);
    const auto before = std::filesystem::file_size(folder / "old.gif");
    const std::string error = anim2dtest::errorOf([&] {
        engine::writeAnimation(folder / "old.gif", 3, 10.0, [&](int k) {
            if (k == 2) throw engine::Error("frame 2 failed");
            return frame(k);
        });
    });
    EXPECT_EQ(error, "frame 2 failed");
    EXPECT_EQ(std::filesystem::file_size(folder / "old.gif"), before);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()), 1);
    EXPECT_NE(anim2dtest::errorOf([&] { engine::writeAnimation(folder / "frames.png", 2, 10.0, frame); }).find("GIF"),
              std::string::npos);
}

}  // namespace

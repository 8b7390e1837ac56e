// The anim2d command end to end: morph and sprites write numbered frames, bad input fails
// with a located message and exit code 1, bad usage with exit code 2.

#include "anim2d_test_support.h"

#include "process_support.h"

#include <gtest/gtest.h>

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

}  // namespace

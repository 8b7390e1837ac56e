// terrain-gen end to end: the file it writes holds the generator's heights, and bad options
// fail with exit code 2 and a message naming the option.

#include <terrain/heightfield.h>

#include <engine/image.h>

#include "process_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace {

using RunResult = engine_test::Outcome;

std::vector<RunResult> runAll(const std::vector<std::string>& argumentLists) { return engine_test::runTogether(TERRAIN_GEN_BINARY, argumentLists); }

RunResult run(const std::string& arguments) { return engine_test::runOnce(TERRAIN_GEN_BINARY, arguments); }

std::filesystem::path outputFolder() {
    const std::filesystem::path folder = std::filesystem::path(TERRAIN_TEST_OUTPUT);
    std::filesystem::create_directories(folder);
    return folder;
}

TEST(TerrainGen, WritesTheGeneratorsHeightsAsFloatExr) {
    const std::filesystem::path file = outputFolder() / "heights.exr";
    const RunResult r = run("--size 129 --H 0.9 --d 12 --seed 5 --boundary wrap -o " + file.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const engine::Image image = engine::readImage(file);
    ASSERT_EQ(image.width, 129);
    ASSERT_EQ(image.height, 129);
    ASSERT_EQ(image.channels, 1);
    terrain::FractalParams p;
    p.exponent = 7;
    p.H = 0.9;
    p.d = 12.0;
    p.seed = 5;
    p.boundary = terrain::Boundary::Wrap;
    const terrain::HeightGrid grid = terrain::generate(p);
    for (std::size_t i = 0; i < grid.heights.size(); ++i) ASSERT_EQ(image.pixels[i], grid.heights[i]) << "height " << i;
}

TEST(TerrainGen, Writes16BitPngSpanningTheHeights) {
    const std::filesystem::path file = outputFolder() / "heights.png";
    const RunResult r = run("--size 65 --seed 2 -o " + file.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("heights"), std::string::npos);
    const engine::Image image = engine::readImage(file);
    ASSERT_EQ(image.width, 65);
    float lowest = 1.0f, highest = 0.0f;
    for (const float v : image.pixels) lowest = std::min(lowest, v), highest = std::max(highest, v);
    EXPECT_EQ(lowest, 0.0f);
    EXPECT_EQ(highest, 1.0f);
}

TEST(TerrainGen, BadOptionsNameTheOption) {
    const std::string out = " -o " + (outputFolder() / "never.exr").string();
    struct Case {
        std::string arguments;
        std::string message;
    };
    const Case cases[] = {
        {"--size 100" + out, "--size: must be 2^n + 1"},
        {"--exponent 14" + out, "--exponent: a grid of exponent 14 would exceed the memory limit"},
        {"--H nan" + out, "--H: expected a number"},
        {"--d -3" + out, "--d: must be >= 0"},
        {"--frobnicate 3" + out, "unknown option \"--frobnicate\""},
        {"--size 65 -o", "-o: missing value"},
    };
    std::vector<std::string> argumentLists;
    for (const Case& c : cases) argumentLists.push_back(c.arguments);
    // An output the writer cannot produce fails before generating, with exit code 1.
    argumentLists.push_back("--size 65 -o " + (outputFolder() / "missing-folder" / "x.exr").string());
    const std::vector<RunResult> results = runAll(argumentLists);
    for (std::size_t i = 0; i < std::size(cases); ++i) {
        EXPECT_EQ(results[i].status, 2) << cases[i].arguments << "\n" << results[i].output;
        EXPECT_NE(results[i].output.find(cases[i].message), std::string::npos) << cases[i].arguments << "\n" << results[i].output;
    }
    EXPECT_EQ(results.back().status, 1) << results.back().output;
    EXPECT_FALSE(std::filesystem::exists(outputFolder() / "never.exr"));
}

}  // namespace

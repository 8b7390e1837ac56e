#pragma once

// The golden-image comparison both backends' golden tests use, in display space: the 8-bit
// sRGB levels a person looking at the PNG sees. The actual image is quantised exactly as the
// renderer's writer stores it (written as an 8-bit PNG and read back as stored data), the
// reference is read as stored data (no sRGB decoding), and the two are compared in levels
// (0..255) against per-scene GoldenLimits. An image fails when
//   - more than `failingFraction` of its pixels differ by more than `pixelLevels` levels in
//     some channel (a shifted edge, a missing or moved object, a wrong texture), or
//   - the mean signed difference of some channel over the whole image exceeds `biasLevels`
//     (a brightness or colour change everywhere, too small for any single pixel to show
//     under the Monte Carlo noise: +2% exposure, a 10% darker light).
// docs/testing.md says how the limits are chosen (from the seed-to-seed noise of each scene).
// A failure writes the actual and a difference image into the build tree and names them;
// references are only ever written by tools/update-goldens.

#include "render_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace engine_test {

// How far an image may be from its reference, in 8-bit levels (see the top of this file).
struct GoldenLimits {
    int pixelLevels = 0;
    double failingFraction = 0.0;
    double meanLevels = 0.0;
    double biasLevels = 0.0;
    double blockLevels = 0.0;
    const char* reason = "";  // one line: where the limits come from
};

// The display-space difference of two images of 8-bit levels (as readDataImage gives them:
// level / 255).
struct DisplayDifference {
    std::size_t pixels = 0;
    std::size_t failingPixels = 0;  // some channel differs by more than the pixelLevels compared at
    int pixelLevels = 0;            // the threshold failingPixels was counted at
    double meanAbsolute = 0.0;      // mean absolute difference per channel, levels
    double bias = 0.0;              // mean signed difference of the channel where it is largest, levels
    int worst = 0;                  // largest difference of any channel, levels
    double worstBlock = 0.0;        // largest |mean signed difference| of a channel over a kGoldenBlock² block, levels
    double failingFraction() const { return pixels ? double(failingPixels) / double(pixels) : 0.0; }
    bool within(const GoldenLimits& limits) const {
        return failingFraction() <= limits.failingFraction && meanAbsolute <= limits.meanLevels &&
               std::abs(bias) <= limits.biasLevels && worstBlock <= limits.blockLevels;
    }
};

// The side of the blocks whose mean differences are compared: averaging 16 pixels divides the
// noise by 4 but keeps a change over a region (a shadow, a missing object) whole.
inline constexpr int kGoldenBlock = 4;

inline int level(float stored) { return int(std::lround(stored * 255.0f)); }

// Compares the colour channels (at most three) of two stored 8-bit images.
inline DisplayDifference compareDisplay(const engine::Image& actual, const engine::Image& reference, int pixelLevels) {
    DisplayDifference difference;
    difference.pixelLevels = pixelLevels;
    const int channels = std::min(actual.channels, 3);
    std::array<double, 3> signedSum{};
    double absoluteSum = 0.0;
    const int blocksX = (actual.width + kGoldenBlock - 1) / kGoldenBlock;
    const int blocksY = (actual.height + kGoldenBlock - 1) / kGoldenBlock;
    std::vector<std::array<double, 3>> blockSum(std::size_t(blocksX) * std::size_t(blocksY));
    std::vector<int> blockPixels(blockSum.size(), 0);
    for (int y = 0; y < actual.height; ++y)
        for (int x = 0; x < actual.width; ++x) {
            int pixelWorst = 0;
            const std::size_t block = std::size_t(y / kGoldenBlock) * std::size_t(blocksX) + std::size_t(x / kGoldenBlock);
            ++blockPixels[block];
            for (int c = 0; c < channels; ++c) {
                const int d = level(actual.at(x, y)[c]) - level(reference.at(x, y)[c]);
                signedSum[std::size_t(c)] += d;
                blockSum[block][std::size_t(c)] += d;
                absoluteSum += std::abs(d);
                pixelWorst = std::max(pixelWorst, std::abs(d));
            }
            difference.failingPixels += pixelWorst > pixelLevels ? 1 : 0;
            difference.worst = std::max(difference.worst, pixelWorst);
            ++difference.pixels;
        }
    difference.meanAbsolute = difference.pixels ? absoluteSum / double(difference.pixels * std::size_t(channels)) : 0.0;
    for (std::size_t block = 0; block < blockSum.size(); ++block)
        for (int c = 0; c < channels; ++c)
            difference.worstBlock =
                std::max(difference.worstBlock, std::abs(blockSum[block][std::size_t(c)]) / double(std::max(blockPixels[block], 1)));
    for (int c = 0; c < channels; ++c) {
        const double mean = difference.pixels ? signedSum[std::size_t(c)] / double(difference.pixels) : 0.0;
        if (std::abs(mean) > std::abs(difference.bias)) difference.bias = mean;
    }
    return difference;
}

inline std::string describe(const DisplayDifference& d) {
    std::ostringstream text;
    text << d.failingPixels << " of " << d.pixels << " pixels (" << 100.0 * d.failingFraction() << "%) differ by more than "
         << d.pixelLevels << " levels, mean difference " << d.meanAbsolute << " levels, mean signed difference " << d.bias << " levels, worst " << d.worst << " levels, worst "
         << kGoldenBlock << "x" << kGoldenBlock << " block " << d.worstBlock << " levels";
    return text.str();
}

// What the renderer's writer stores for `linear` in an 8-bit sRGB PNG, as stored levels / 255:
// written to `png` and read back without decoding, so the quantisation is the writer's own.
inline engine::Image displayImage(const engine::Image& linear, const std::filesystem::path& png) {
    engine::writeImage(png, linear, {engine::PixelFormat::UInt8, true});
    return engine::readDataImage(png);
}

inline const std::filesystem::path kGoldenSceneFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden";

// The names (file stems) of the scenes in tests/golden/, sorted.
inline std::vector<std::string> goldenScenes() {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(kGoldenSceneFolder))
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A golden scene's image as the golden tests render it: its own settings at its first frame
// (an animated golden scene picks its pose with "frames"), with the random streams of `seed`
// (the references are seed 0).
inline engine::Image renderGoldenFrame(const engine::Scene& scene, std::uint64_t seed = 0) {
    engine::Renderer renderer(scene, fullRegistry());
    engine::RenderRequest request;
    request.settings = scene.settings;
    request.time = scene.frameTime(scene.settings.frameStart);
    request.seed = seed;
    return renderer.render(request).color;
}

// A GoogleTest parameter name for a scene name ("cornell-path" -> "cornell_path").
inline std::string goldenTestName(const testing::TestParamInfo<std::string>& info) {
    std::string id = info.param;
    std::replace_if(id.begin(), id.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    return id;
}

// The limits of scene `name` from a backend's table; a scene without an entry fails, so a new
// golden cannot go in without limits measured for it.
inline GoldenLimits limitsFor(const std::map<std::string, GoldenLimits>& table, const std::string& name) {
    const auto found = table.find(name);
    if (found != table.end()) return found->second;
    ADD_FAILURE() << name << " has no golden limits; measure them as docs/testing.md says and add a row";
    return {};
}

// Compares `color` (linear) with `reference` as written by the renderer (8-bit sRGB PNG).
// outputName names the build-tree folder for failure images; update is the command that
// regenerates this reference on purpose.
inline void expectMatchesReference(const engine::Image& color, const std::filesystem::path& reference,
                                   const std::string& name, const std::string& outputName, const std::string& update,
                                   const GoldenLimits& limits) {
    ASSERT_TRUE(std::filesystem::exists(reference)) << reference << " is missing; create it deliberately with " << update;
    const std::filesystem::path output = testOutputFolder(outputName);
    const std::filesystem::path actualPath = output / (name + ".actual.png");
    const engine::Image actual = displayImage(color, actualPath);
    const engine::Image expected = engine::readDataImage(reference);
    ASSERT_EQ(actual.width, expected.width) << "reference size differs; regenerate with " << update;
    ASSERT_EQ(actual.height, expected.height) << "reference size differs; regenerate with " << update;
    ASSERT_EQ(actual.channels, expected.channels);

    const DisplayDifference difference = compareDisplay(actual, expected, limits.pixelLevels);
    if (difference.within(limits)) {
        std::filesystem::remove(actualPath);
        return;
    }
    const std::filesystem::path diffPath = output / (name + ".diff.png");
    engine::writeImage(diffPath, engine::differenceImage(actual, expected, 4.0f), {engine::PixelFormat::UInt8, false});
    ADD_FAILURE() << name << ": " << describe(difference) << "\n"
                  << "  allowed: " << 100.0 * limits.failingFraction << "% of the pixels over " << limits.pixelLevels
                  << " levels, a mean difference of " << limits.meanLevels << " levels, a mean signed difference of " << limits.biasLevels << " levels, a block mean of " << limits.blockLevels
                  << " levels (" << limits.reason << ")\n"
                  << "  actual:     " << actualPath.string() << "\n"
                  << "  difference: " << diffPath.string() << " (8-bit levels x4)\n"
                  << "  reference:  " << reference.string() << "\n"
                  << "If the change is intended, run " << update;
}

}  // namespace engine_test

#pragma once

// The golden-image comparison both backends' golden tests use: a pixel fails when a channel
// of the 8-bit sRGB image differs from the reference's by more than kGoldenPixelThreshold, the
// test when more than kGoldenFailingFraction of the pixels fail (as `idiff -fail T
// -failpercent P` does). The renders are deterministic, so on one machine they match
// exactly; the margins absorb the few edge pixels that other CPUs' vector widths resolve
// differently. A failure writes the actual and a difference image into the build tree and
// names them; references are only ever written by tools/update-goldens.

#include "render_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

namespace engine_test {

inline constexpr float kGoldenPixelThreshold = 0.03f;
inline constexpr double kGoldenFailingFraction = 0.002;

inline const std::filesystem::path kGoldenSceneFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden";

// The names (file stems) of the scenes in tests/golden/, sorted.
inline std::vector<std::string> goldenScenes() {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(kGoldenSceneFolder))
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A GoogleTest parameter name for a scene name ("cornell-path" -> "cornell_path").
inline std::string goldenTestName(const testing::TestParamInfo<std::string>& info) {
    std::string id = info.param;
    std::replace_if(id.begin(), id.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    return id;
}

// Compares `color` (linear) with `reference` as written by the renderer (8-bit sRGB PNG).
// outputName names the build-tree folder for failure images; update is the command that
// regenerates this reference on purpose.
inline void expectMatchesReference(const engine::Image& color, const std::filesystem::path& reference,
                                   const std::string& name, const std::string& outputName, const std::string& update) {
    ASSERT_TRUE(std::filesystem::exists(reference)) << reference << " is missing; create it deliberately with " << update;
    const std::filesystem::path output = testOutputFolder(outputName);
    const std::filesystem::path actualPath = output / (name + ".actual.png");
    engine::writeImage(actualPath, color);
    const engine::Image actual = engine::readImage(actualPath);
    const engine::Image expected = engine::readImage(reference);
    ASSERT_EQ(actual.width, expected.width) << "reference size differs; regenerate with " << update;
    ASSERT_EQ(actual.height, expected.height) << "reference size differs; regenerate with " << update;
    ASSERT_EQ(actual.channels, expected.channels);

    const engine::ImageComparison comparison = engine::compareImages(actual, expected, kGoldenPixelThreshold);
    if (comparison.failingFraction() <= kGoldenFailingFraction) {
        std::filesystem::remove(actualPath);
        return;
    }
    const std::filesystem::path diffPath = output / (name + ".diff.png");
    engine::writeImage(diffPath, engine::differenceImage(actual, expected, 4.0f), {engine::PixelFormat::UInt8, false});
    ADD_FAILURE() << name << ": " << comparison.failingPixels << " of " << comparison.pixels
                  << " pixels differ by more than " << kGoldenPixelThreshold << " (allowed fraction "
                  << kGoldenFailingFraction << "; max error " << comparison.maxError << ")\n"
                  << "  actual:     " << actualPath.string() << "\n"
                  << "  difference: " << diffPath.string() << " (x4)\n"
                  << "  reference:  " << reference.string() << "\n"
                  << "If the change is intended, run " << update;
}

}  // namespace engine_test

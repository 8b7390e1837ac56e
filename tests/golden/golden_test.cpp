// Golden-image tests: every scene in tests/golden/ renders with its own settings and is
// compared with tests/golden/references/<name>.png, as `idiff -fail T -failpercent P` would.
// A failure writes the actual image and a difference image into the build tree and names
// them. tools/update-goldens regenerates the references; nothing here ever writes them.

#include "render_support.h"

#include <engine/image.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>

namespace {

// A pixel fails when a channel differs by more than this (8-bit sRGB values scaled to [0, 1]);
// the test fails when more than kAllowedFailingFraction of the pixels fail. The renders are
// deterministic, so on one machine they match exactly; the thresholds absorb the few pixels
// that other CPUs' SIMD paths in Embree resolve differently at silhouette edges.
constexpr float kPixelThreshold = 0.03f;
constexpr double kAllowedFailingFraction = 0.002;

const std::filesystem::path kGoldenFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden";

std::vector<std::string> goldenScenes() {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(kGoldenFolder))
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

class GoldenImage : public testing::TestWithParam<std::string> {};

TEST_P(GoldenImage, MatchesReference) {
    const std::string name = GetParam();
    const std::filesystem::path reference = kGoldenFolder / "references" / (name + ".png");
    ASSERT_TRUE(std::filesystem::exists(reference))
        << reference << " is missing; create it deliberately with tools/update-goldens " << name;

    const auto scene = engine::loadScene(kGoldenFolder / (name + ".json"), engine_test::fullRegistry());
    // A scene shows its first frame, so an animated golden scene picks its pose with "frames".
    const engine::RenderResult result = engine_test::renderScene(*scene, scene->settings, {}, false, 0,
                                                                 scene->frameTime(scene->settings.frameStart));

    // Compare what the references hold: the 8-bit sRGB file the renderer writes.
    const std::filesystem::path output = engine_test::testOutputFolder("golden");
    const std::filesystem::path actualPath = output / (name + ".actual.png");
    engine::writeImage(actualPath, result.color);
    const engine::Image actual = engine::readImage(actualPath);
    const engine::Image expected = engine::readImage(reference);
    ASSERT_EQ(actual.width, expected.width) << "reference size differs; regenerate with tools/update-goldens " << name;
    ASSERT_EQ(actual.height, expected.height);
    ASSERT_EQ(actual.channels, expected.channels);

    const engine::ImageComparison comparison = engine::compareImages(actual, expected, kPixelThreshold);
    if (comparison.failingFraction() > kAllowedFailingFraction) {
        const std::filesystem::path diffPath = output / (name + ".diff.png");
        engine::writeImage(diffPath, engine::differenceImage(actual, expected, 4.0f), {engine::PixelFormat::UInt8, false});
        ADD_FAILURE() << name << ": " << comparison.failingPixels << " of " << comparison.pixels
                      << " pixels differ by more than " << kPixelThreshold << " (allowed fraction "
                      << kAllowedFailingFraction << "; max error " << comparison.maxError << ")\n"
                      << "  actual:     " << actualPath.string() << "\n"
                      << "  difference: " << diffPath.string() << " (x4)\n"
                      << "  reference:  " << reference.string() << "\n"
                      << "If the change is intended, run tools/update-goldens " << name;
    } else {
        std::filesystem::remove(actualPath);
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenImage, testing::ValuesIn(goldenScenes()),
                         [](const testing::TestParamInfo<std::string>& info) {
                             std::string id = info.param;
                             std::replace_if(id.begin(), id.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
                             return id;
                         });

}  // namespace

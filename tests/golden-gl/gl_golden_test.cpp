// Golden images of the OpenGL backend: every scene in tests/golden/ drawn headless (OSMesa,
// llvmpipe) at its own settings and compared with tests/golden-gl/references/<name>.png, as
// the renderer's golden test compares (idiff -fail T -failpercent P). A failure writes the
// actual image and a difference image into the build tree and names them.
// `tools/update-goldens --gl` regenerates the references; nothing here ever writes them.

#include "gl_support.h"
#include "render_support.h"

#include <engine/image.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>

namespace {

// As in tests/golden: a pixel fails when a channel differs by more than kPixelThreshold, the
// test when more than kAllowedFailingFraction of the pixels fail. llvmpipe is deterministic on
// one machine; the margin absorbs other CPUs' vector widths at triangle edges.
constexpr float kPixelThreshold = 0.03f;
constexpr double kAllowedFailingFraction = 0.002;

const std::filesystem::path kSceneFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden";
const std::filesystem::path kReferenceFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden-gl" / "references";

std::vector<std::string> goldenScenes() {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(kSceneFolder))
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

class GlGoldenImage : public testing::TestWithParam<std::string> {};

TEST_P(GlGoldenImage, MatchesReference) {
    const std::string name = GetParam();
    const std::filesystem::path reference = kReferenceFolder / (name + ".png");
    ASSERT_TRUE(std::filesystem::exists(reference))
        << reference << " is missing; create it deliberately with tools/update-goldens --gl " << name;

    const auto scene = engine::loadScene(kSceneFolder / (name + ".json"), engine_test::fullRegistry());
    const gl_test::GlFrame frame = gl_test::drawScene(*scene, scene->frameTime(scene->settings.frameStart));

    const std::filesystem::path output = engine_test::testOutputFolder("golden-gl");
    const std::filesystem::path actualPath = output / (name + ".actual.png");
    engine::writeImage(actualPath, frame.color);
    const engine::Image actual = engine::readImage(actualPath);
    const engine::Image expected = engine::readImage(reference);
    ASSERT_EQ(actual.width, expected.width) << "reference size differs; regenerate with tools/update-goldens --gl " << name;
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
                      << "If the change is intended, run tools/update-goldens --gl " << name;
    } else {
        std::filesystem::remove(actualPath);
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlGoldenImage, testing::ValuesIn(goldenScenes()),
                         [](const testing::TestParamInfo<std::string>& info) {
                             std::string id = info.param;
                             std::replace_if(id.begin(), id.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
                             return id;
                         });

}  // namespace

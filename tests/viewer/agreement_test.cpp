// The OpenGL backend against the Embree renderer: the same scene files, the same cameras and
// resolutions must cover the same pixels, and a diffuse scene lit directly (no shadows, no
// environment) must have the same colours.

#include "gl_support.h"
#include "render_support.h"

#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

namespace fs = std::filesystem;

const fs::path kGoldenFolder = fs::path(ENGINE_SOURCE_DIR) / "tests" / "golden";

// At most this fraction of pixels may differ between the two masks (the 0.5%).
constexpr double kMaskTolerance = 0.005;

// Colour agreement, in sRGB-encoded [0, 1] units (8-bit levels / 255) over interior pixels
// (see gl_support.h): the mean difference at most 0.004 (about one level), and at most 2% of
// the pixels differing by more than 0.02 (five levels) in some channel. The backends differ
// only in how they sample a pixel: the renderer averages 16 samples of a box filter, OpenGL
// shades the centre of each of its 4 MSAA samples' triangles and interpolates the tessellated
// sphere's normals. The pixels over five levels are on the cube's creases, where the two
// average the two faces with different sample positions.
constexpr double kColourMeanTolerance = 0.004;
constexpr float kColourPixelThreshold = 0.02f;
constexpr double kColourFailingFraction = 0.02;

std::vector<std::string> goldenScenes() {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(kGoldenFolder))
        if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

class MaskAgreement : public testing::TestWithParam<std::string> {};

TEST_P(MaskAgreement, BothBackendsCoverTheSamePixels) {
    const std::string name = GetParam();
    const auto scene = engine::loadScene(kGoldenFolder / (name + ".json"), engine_test::fullRegistry());
    const double time = scene->frameTime(scene->settings.frameStart);
    engine::RenderSettings settings = scene->settings;
    settings.samplesPerPixel = 1;  // the mask comes from the pixel-centre ray alone
    const engine::RenderResult embree = engine_test::renderScene(*scene, settings, {}, true, 0, time);
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, time);

    ASSERT_EQ(gl.mask.width, embree.mask.width);
    ASSERT_EQ(gl.mask.height, embree.mask.height);
    std::size_t differing = 0, covered = 0;
    for (std::size_t i = 0; i < gl.mask.pixels.size(); ++i) {
        differing += (gl.mask.pixels[i] > 0.5f) != (embree.mask.pixels[i] > 0.5f) ? 1 : 0;
        covered += embree.mask.pixels[i] > 0.5f ? 1 : 0;
    }
    const double fraction = double(differing) / double(gl.mask.pixels.size());
    EXPECT_GT(covered, 0u) << name << ": the renderer's mask is empty, so the comparison proves nothing";
    EXPECT_LE(fraction, kMaskTolerance) << name << ": " << differing << " of " << gl.mask.pixels.size()
                                        << " mask pixels differ between OpenGL and Embree";
}

INSTANTIATE_TEST_SUITE_P(GoldenScenes, MaskAgreement, testing::ValuesIn(goldenScenes()),
                         [](const testing::TestParamInfo<std::string>& info) {
                             std::string id = info.param;
                             std::replace_if(id.begin(), id.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
                             return id;
                         });

TEST(ColourAgreement, DiffuseDirectlyLitSceneMatchesTheRenderer) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/viewer/data/diffuse-direct.json",
                                         engine_test::fullRegistry());
    const engine::RenderResult embree = engine_test::renderScene(*scene, scene->settings, {}, true);
    engine::gl::DrawOptions options;
    options.shadows = false;
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, 0.0, options);

    const engine::Image where = gl_test::interior(gl.mask, embree.mask);
    const engine::Image a = gl_test::encodeSrgb(gl.color), b = gl_test::encodeSrgb(embree.color);
    double sum = 0.0;
    std::size_t pixels = 0, failing = 0;
    float worst = 0.0f;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (where.at(x, y)[0] < 0.5f) continue;
            float pixelWorst = 0.0f;
            for (int c = 0; c < 3; ++c) {
                const float d = std::abs(a.at(x, y)[c] - b.at(x, y)[c]);
                sum += d;
                pixelWorst = std::max(pixelWorst, d);
            }
            worst = std::max(worst, pixelWorst);
            failing += pixelWorst > kColourPixelThreshold ? 1 : 0;
            ++pixels;
        }
    ASSERT_GT(pixels, 2000u) << "too few interior pixels to compare";
    const double mean = sum / double(3 * pixels);
    const double failingFraction = double(failing) / double(pixels);
    RecordProperty("mean_difference", std::to_string(mean));
    EXPECT_LE(mean, kColourMeanTolerance) << "over " << pixels << " interior pixels (worst " << worst << ")";
    EXPECT_LE(failingFraction, kColourFailingFraction)
        << failing << " of " << pixels << " interior pixels differ by more than " << kColourPixelThreshold << " (worst " << worst << ")";
    std::cout << "colour agreement: mean " << mean << ", " << failing << " of " << pixels << " pixels over "
              << kColourPixelThreshold << ", worst " << worst << "\n";
}

}  // namespace

// The OpenGL backend against the Embree renderer: the same scene files, the same cameras and
// resolutions must cover the same pixels, and a diffuse scene lit directly (no shadows, no
// environment) must have the same colours, and so must the altitude-coloured terrain (a material with
// its own preview shader).

#include "gl_support.h"
#include "render_support.h"

#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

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
// The altitude-coloured terrain (tests/viewer/data/terrain-direct.json, the notes' terrain at
// 320x240): inside the faces the backends agree as for diffuse-direct (median pixel within
// 0.004, about one level); the mean is at most 0.012 and at most 14% of the pixels differ by
// more than five levels (measured: median 0.0013, mean 0.0089, 10.5%). Those are all on the
// steep terrain's many occluding ridges and at colour-band borders, sub-pixel features the
// renderer's 16 box-filter samples and the 4 MSAA samples cover differently. Drawn with the
// backend's old plain diffuse colour the terrain fails all three.
constexpr float kTerrainColourMedianTolerance = 0.004f;
constexpr double kTerrainColourMeanTolerance = 0.012;
constexpr double kTerrainColourFailingFraction = 0.14;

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

struct ColourDifference {
    std::size_t pixels = 0, failing = 0;  // interior pixels, and those over kColourPixelThreshold
    double mean = 0.0;                    // mean difference per channel
    float worst = 0.0f;
    float median = 0.0f;  // of each pixel's largest channel difference
};

// The scene drawn by both backends, compared over the pixels both masks cover with all their
// neighbours, in sRGB-encoded values.
ColourDifference compareColours(const fs::path& file, const engine::gl::DrawOptions& options) {
    const auto scene = engine::loadScene(file, engine_test::fullRegistry());
    const engine::RenderResult embree = engine_test::renderScene(*scene, scene->settings, {}, true);
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, 0.0, options);

    const engine::Image where = gl_test::interior(gl.mask, embree.mask);
    const engine::Image a = gl_test::encodeSrgb(gl.color), b = gl_test::encodeSrgb(embree.color);
    ColourDifference result;
    double sum = 0.0;
    std::vector<float> pixelDifferences;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (where.at(x, y)[0] < 0.5f) continue;
            float pixelWorst = 0.0f;
            for (int c = 0; c < 3; ++c) {
                const float d = std::abs(a.at(x, y)[c] - b.at(x, y)[c]);
                sum += d;
                pixelWorst = std::max(pixelWorst, d);
            }
            result.worst = std::max(result.worst, pixelWorst);
            pixelDifferences.push_back(pixelWorst);
            result.failing += pixelWorst > kColourPixelThreshold ? 1 : 0;
            ++result.pixels;
        }
    result.mean = result.pixels ? sum / double(3 * result.pixels) : 0.0;
    if (!pixelDifferences.empty()) {
        std::nth_element(pixelDifferences.begin(), pixelDifferences.begin() + std::ptrdiff_t(pixelDifferences.size() / 2),
                         pixelDifferences.end());
        result.median = pixelDifferences[pixelDifferences.size() / 2];
    }
    std::cout << file.filename().string() << ": colour agreement: mean " << result.mean << ", " << result.failing << " of "
              << result.pixels << " pixels over " << kColourPixelThreshold << ", median " << result.median << ", worst " << result.worst << "\n";
    return result;
}

TEST(ColourAgreement, DiffuseDirectlyLitSceneMatchesTheRenderer) {
    engine::gl::DrawOptions options;
    options.shadows = false;
    const ColourDifference d = compareColours(fs::path(ENGINE_SOURCE_DIR) / "tests/viewer/data/diffuse-direct.json", options);
    ASSERT_GT(d.pixels, 2000u) << "too few interior pixels to compare";
    RecordProperty("mean_difference", std::to_string(d.mean));
    EXPECT_LE(d.mean, kColourMeanTolerance) << "over " << d.pixels << " interior pixels (worst " << d.worst << ")";
    EXPECT_LE(double(d.failing) / double(d.pixels), kColourFailingFraction)
        << d.failing << " of " << d.pixels << " interior pixels differ by more than " << kColourPixelThreshold << " (worst "
        << d.worst << ")";
}

// The terrain.altitude material (RasterMaterial::previewShader in the viewer, altitudeColor() in
// the renderer) on the notes' terrain, lit from high above by a directional light, shadows
// on in both (the renderer's shadow rays, the viewer's shadow map).
TEST(ColourAgreement, AltitudeColouredTerrainMatchesTheRenderer) {
    const ColourDifference d = compareColours(fs::path(ENGINE_SOURCE_DIR) / "tests/viewer/data/terrain-direct.json", {});
    ASSERT_GT(d.pixels, 5000u) << "too few interior pixels to compare";
    RecordProperty("mean_difference", std::to_string(d.mean));
    EXPECT_LE(d.median, kTerrainColourMedianTolerance) << "over " << d.pixels << " interior pixels";
    EXPECT_LE(d.mean, kTerrainColourMeanTolerance) << "over " << d.pixels << " interior pixels (worst " << d.worst << ")";
    EXPECT_LE(double(d.failing) / double(d.pixels), kTerrainColourFailingFraction)
        << d.failing << " of " << d.pixels << " interior pixels differ by more than " << kColourPixelThreshold << " (worst "
        << d.worst << ")";
}

}  // namespace

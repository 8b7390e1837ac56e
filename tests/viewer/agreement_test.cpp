// The OpenGL backend against the Embree renderer: the same scene files, the same cameras and
// resolutions must cover the same pixels, and scenes of tests/viewer/data must have the same
// colours within limits set from the backends' documented differences: diffuse light, the
// altitude-coloured terrain (a material with its own preview shader), shadows, an image
// environment and glossy materials.

#include "gl_support.h"
#include "render_support.h"

#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

namespace {

namespace fs = std::filesystem;

const fs::path kGoldenFolder = fs::path(ENGINE_SOURCE_DIR) / "tests" / "golden";

// At most this fraction of pixels may differ between the two masks (the issue's 0.5%), and
// for CSG scenes ray-cast with the renderer's own interval booleans (--exact-csg), 0.1%
// (measured: no pixel differs in csg-notes, csg-glass-lens or csg-machined-part).
constexpr double kMaskTolerance = 0.005;
constexpr double kRaycastCsgMaskTolerance = 0.001;

// Colour agreement, in sRGB-encoded [0, 1] units (8-bit levels / 255) over interior pixels
// (see gl_support.h): a pixel differs when some channel differs by more than
// kColourPixelThreshold (0.02, five levels); each scene has limits on the median and the mean
// difference and on the fraction of differing pixels, set from measured values with a margin
// and a reason in the backends' documented differences (docs/viewer.md).
constexpr float kColourPixelThreshold = 0.02f;

struct ColourLimits {
    float median;            // of each pixel's largest channel difference
    double mean;             // difference per channel
    double failingFraction;  // of the pixels over kColourPixelThreshold
};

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
    // CSG solids exactly, with the renderer's interval booleans (DrawOptions::raycastCostly).
    const bool raycastCsg = name.starts_with("csg-");
    engine::gl::DrawOptions options;
    options.raycastCostly = raycastCsg;
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, time, options);

    ASSERT_EQ(gl.mask.width, embree.mask.width);
    ASSERT_EQ(gl.mask.height, embree.mask.height);
    std::size_t differing = 0, covered = 0;
    for (std::size_t i = 0; i < gl.mask.pixels.size(); ++i) {
        differing += (gl.mask.pixels[i] > 0.5f) != (embree.mask.pixels[i] > 0.5f) ? 1 : 0;
        covered += embree.mask.pixels[i] > 0.5f ? 1 : 0;
    }
    const double fraction = double(differing) / double(gl.mask.pixels.size());
    EXPECT_GT(covered, 0u) << name << ": the renderer's mask is empty, so the comparison proves nothing";
    if (raycastCsg) {
        EXPECT_GT(gl.raycastShapes, 0u) << name << ": the viewer did not ray-cast the CSG solid";
    }
    EXPECT_LE(fraction, raycastCsg ? kRaycastCsgMaskTolerance : kMaskTolerance)
        << name << ": " << differing << " of " << gl.mask.pixels.size() << " mask pixels differ between OpenGL and Embree";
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

// Two images of one view, compared over the pixels both masks cover with all their neighbours,
// in sRGB-encoded values.
ColourDifference compareImages(const engine::Image& glColor, const engine::Image& glMask, const engine::Image& embreeColor,
                               const engine::Image& embreeMask, const std::string& label) {
    const engine::Image where = gl_test::interior(glMask, embreeMask);
    const engine::Image a = gl_test::encodeSrgb(glColor), b = gl_test::encodeSrgb(embreeColor);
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
    std::cout << label << ": colour agreement: mean " << result.mean << ", " << result.failing << " of " << result.pixels
              << " pixels over " << kColourPixelThreshold << ", median " << result.median << ", worst " << result.worst << "\n";
    return result;
}

// The scene drawn by both backends at time 0, compared as compareImages does.
ColourDifference compareColours(const fs::path& file, const engine::gl::DrawOptions& options) {
    const auto scene = engine::loadScene(file, engine_test::fullRegistry());
    const engine::RenderResult embree = engine_test::renderScene(*scene, scene->settings, {}, true);
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, 0.0, options);
    return compareImages(gl.color, gl.mask, embree.color, embree.mask, file.filename().string());
}

void expectWithin(const ColourDifference& d, const std::string& scene, const ColourLimits& limits, std::size_t minimumPixels) {
    ASSERT_GT(d.pixels, minimumPixels) << scene << ": too few interior pixels to compare";
    testing::Test::RecordProperty("mean_difference", std::to_string(d.mean));
    EXPECT_LE(d.median, limits.median) << scene << ": over " << d.pixels << " interior pixels";
    EXPECT_LE(d.mean, limits.mean) << scene << ": over " << d.pixels << " interior pixels (worst " << d.worst << ")";
    EXPECT_LE(double(d.failing) / double(d.pixels), limits.failingFraction)
        << scene << ": " << d.failing << " of " << d.pixels << " interior pixels differ by more than " << kColourPixelThreshold
        << " (worst " << d.worst << ")";
}

// Compares `scene` (a file in tests/viewer/data) drawn by both backends against `limits`.
void expectColoursAgree(const std::string& scene, const engine::gl::DrawOptions& options, const ColourLimits& limits,
                        std::size_t minimumPixels) {
    expectWithin(compareColours(fs::path(ENGINE_SOURCE_DIR) / "tests/viewer/data" / scene, options), scene, limits,
                 minimumPixels);
}

// Diffuse materials, a directional and a point light, no shadows, no environment: the mean
// at most 0.004 (about one level), at most 2% of the pixels over five levels. The backends
// differ only in how they sample a pixel: the renderer averages 16 samples of a box filter,
// OpenGL shades the centre of each of its 4 MSAA samples' triangles and interpolates the
// tessellated sphere's normals. The pixels over five levels are on the cube's creases, where
// the two average the two faces with different sample positions (measured: median 0.00016,
// mean 0.0008, 0.8%; the median within one level).
TEST(ColourAgreement, DiffuseDirectlyLitSceneMatchesTheRenderer) {
    engine::gl::DrawOptions options;
    options.shadows = false;
    expectColoursAgree("diffuse-direct.json", options, {0.004f, 0.004, 0.02}, 2000);
}

// The terrain.altitude material (RasterMaterial::previewShader in the viewer, altitudeColor() in
// the renderer) on the notes' terrain at 320x240, lit from high above by a directional light,
// shadows on in both (the renderer's shadow rays, the viewer's shadow map). Inside the faces
// the backends agree as for diffuse-direct (median within 0.004, about one level); the mean is
// at most 0.012 and at most 14% of the pixels differ by more than five levels (measured: median
// 0.0013, mean 0.0089, 10.5%). Those are all on the steep terrain's many occluding ridges and
// at colour-band borders, sub-pixel features the renderer's 16 box-filter samples and the 4
// MSAA samples cover differently. Drawn with the backend's old plain diffuse colour the
// terrain fails all three.
TEST(ColourAgreement, AltitudeColouredTerrainMatchesTheRenderer) {
    expectColoursAgree("terrain-direct.json", {}, {0.004f, 0.012, 0.14}, 5000);
}

// Shadows: diffuse objects on a floor under a directional and a point light, shadows in both
// (ray-traced in the renderer, a 1024² shadow map with one 2x2 PCF tap and slope-scaled bias in
// the viewer). Measured: median 0.0002, mean 0.0015, 1.6% of the pixels over five levels, along
// the shadows' edges, which the map's texels and filtering move by a fraction of a pixel;
// limits about twice that (median within one level). Without shadows in the viewer every
// shadowed pixel differs.
TEST(ColourAgreement, ShadowedSceneMatchesTheRenderer) {
    expectColoursAgree("shadows-direct.json", {}, {0.004f, 0.003, 0.032}, 5000);
}

// An environment: diffuse objects apart from each other, lit only by an image environment
// (the renderer samples it with shadow rays, 64 samples; the viewer uses its order-2 spherical
// harmonics without occlusion, docs/viewer.md). Order 2 keeps only the environment's smooth
// part, so the two differ everywhere by a few levels: measured median 0.030 (7.5 levels), mean
// 0.033, 64% of the pixels over five levels. Limits 1.5 times the median and mean, 80% of the
// pixels: an environment ignored, doubled or turned around fails them.
TEST(ColourAgreement, EnvironmentLitSceneMatchesTheRenderer) {
    expectColoursAgree("environment-diffuse.json", {}, {0.045f, 0.05, 0.8}, 2000);
}

// Glossy materials (GGX + Schlick over a Lambertian base, both backends the same formulas):
// a plastic, a satin and a metal under a directional and a point light, no environment.
// Measured: median 0.0004, mean 0.0016, 1.6% of the pixels over five levels, in the highlights
// (the tessellated cube's creases and the sampled pixel footprint against MSAA); limits about
// twice that, the median within one level.
TEST(ColourAgreement, GlossySceneMatchesTheRenderer) {
    expectColoursAgree("glossy-direct.json", {}, {0.004f, 0.003, 0.032}, 2000);
}

// A morph texture over time: one SceneRenderer draws the scene at t = 0 and then at t = 0.5, and
// the second frame must agree with the renderer at t = 0.5, so the viewer baked the morph again
// for the new time, while the static checker beside it was baked once. Smooth gradient images
// (64x64, linear EXR) warped by a line moving 24 pixels across, shown emissive on a quad; the
// checker's two colours are close, so that its squares' edges (where the backends filter
// differently) stay under five levels. Limits as for diffuse-direct, the backends sampling the
// smooth texture differently (measured: median 0.0003, mean 0.0002, no pixel over five levels,
// the worst 0.010).
TEST(ColourAgreement, MorphTextureFollowsTheViewersTime) {
    const fs::path folder = engine_test::testOutputFolder("scenes/viewer_morph");
    const auto gradient = [](auto value) {
        engine::Image image(64, 64, 3);
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const glm::vec3 v = value(float(x) / 63.0f, float(y) / 63.0f);
                image.at(x, y)[0] = v.r, image.at(x, y)[1] = v.g, image.at(x, y)[2] = v.b;
            }
        return image;
    };
    const engine::WriteOptions exact{engine::PixelFormat::Float, true};
    engine::writeImage(folder / "first.exr", gradient([](float x, float y) { return glm::vec3(0.1f + 0.8f * x, 0.3f, 0.2f + 0.5f * y); }), exact);
    engine::writeImage(folder / "second.exr", gradient([](float x, float y) { return glm::vec3(0.6f, 0.1f + 0.7f * y, 0.8f - 0.6f * x); }), exact);
    std::ofstream(folder / "lines.json") << R"({"lines": [{"source": [16, 8, 16, 56], "target": [40, 8, 40, 56]}]})";
    const auto scene = engine_test::loadSceneText(R"({"version": 1,
      "render": {"width": 160, "height": 120, "spp": 16, "integrator": "whitted", "filter": "box", "filter_radius": 0.5},
      "textures": {"fade": {"type": "morph", "first": "first.exr", "second": "second.exr", "lines": "lines.json", "duration": 1}},
      "materials": {"screen": {"type": "emissive", "radiance": "fade"},
                    "board": {"type": "emissive", "radiance": {"type": "checker", "scale": 2, "color0": 0.48, "color1": 0.52}}},
      "geometries": {"panel": {"type": "quad", "size": [2, 2]}, "small": {"type": "quad", "size": [0.8, 0.8]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 4], "to": [0, 0, 0], "fov": 40}],
      "nodes": [{"name": "panel", "geometry": "panel", "material": "screen", "translate": [-0.7, 0, 0]},
                {"name": "board", "geometry": "small", "material": "board", "translate": [1.3, 0, 0]}]})",
                                                  "viewer_morph/scene");
    gl_test::ensureContext();
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const auto draw = [&](double time) {
        const engine::EvaluatedScene evaluated = scene->evaluate(time);
        const engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, scene->settings.width, scene->settings.height};
        renderer.draw(evaluated, view);
        gl_test::GlFrame frame{renderer.readColor(), renderer.drawMask(evaluated, view)};
        return frame;
    };
    const gl_test::GlFrame atStart = draw(0.0);
    EXPECT_EQ(renderer.stats().textureBakes, 2u);  // the morph and the checker
    const gl_test::GlFrame atHalf = draw(0.5);
    EXPECT_EQ(renderer.stats().textureBakes, 3u);  // the morph again, not the checker
    draw(0.5);
    EXPECT_EQ(renderer.stats().textureBakes, 3u);  // the same time: nothing baked

    const engine::RenderResult embree = engine_test::renderScene(*scene, scene->settings, {}, true, 0, 0.5);
    expectWithin(compareImages(atHalf.color, atHalf.mask, embree.color, embree.mask, "morph at t = 0.5"), "morph at t = 0.5",
                 {0.004f, 0.004, 0.02}, 5000);
    // The frame at t = 0 is another picture: what a viewer baking once would show.
    const ColourDifference stale = compareImages(atStart.color, atStart.mask, embree.color, embree.mask, "morph at t = 0");
    EXPECT_GT(stale.mean, 0.05);
}

}  // namespace

namespace {

// Particles coloured over their lives (a shape's colour, TriangleMesh::colors in the viewer,
// ShapeHit::color in the renderer) tint their emissive material alike in both backends: at
// 0.5 s five glowing spheres from orange to blue, compared inside both masks (the viewer's
// octahedra cover less than the spheres, the interior is what both cover). Drawn without the
// vertex colours every sphere would be the material's grey and fail.
TEST(ColourAgreement, ParticleColoursTintTheMaterialAsInTheRenderer) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/viewer/data/particle-colours.json",
                                         engine_test::fullRegistry());
    const engine::RenderResult embree = engine_test::renderScene(*scene, scene->settings, {}, true, 0, 0.5);
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, 0.5);
    // Measured: mean 0.00014, no pixel over five levels, among about 900 interior pixels.
    expectWithin(compareImages(gl.color, gl.mask, embree.color, embree.mask, "particle colours"), "particle colours",
                 {0.004f, 0.004, 0.02}, 500);
}

}  // namespace

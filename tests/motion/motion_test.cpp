// Deforming meshes and motion blur: the Embree accelerator refits a deforming mesh (one
// Shape::topologyId()) from frame to frame, and its hits then equal a fresh build's; an open
// shutter (render.shutter) smears a moving sphere and a deforming grid exactly as much as the
// analytic fraction of the shutter during which each pixel is covered.

#include <engine/accelerator.h>
#include <engine/error.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/render.h>
#include <engine/scene_loader.h>

#include "render_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace {

// The built-in types, the shapes plugin (sphere) and the deforming test grid.
const engine::Registry& motionRegistry() {
    static engine::Registry registry;
    static engine::PluginHost host(registry);
    static const bool loaded = [] {
        engine::registerBuiltinTypes(registry);
        for (const char* library : {SHAPES_PLUGIN, DEFORMING_PLUGIN})
            if (const engine::LoadResult result = host.load(library); !result.ok()) throw engine::Error(result.message);
        return true;
    }();
    (void)loaded;
    return registry;
}

std::unique_ptr<engine::Scene> loadMotionScene(const std::string& text, const std::string& name) {
    const auto file = engine_test::testOutputFolder("motion") / (name + ".json");
    std::ofstream(file) << text;
    return engine::loadScene(file, motionRegistry());
}

std::shared_ptr<engine::Accelerator> newEmbree() {
    engine::BasicHostServices services(motionRegistry());
    return std::static_pointer_cast<engine::Accelerator>(motionRegistry().create(
        engine::Category::Accelerator, "embree", engine::Properties(engine::Value::makeObject(), "accelerator", {}), services));
}

// A wavy grid seen from above; its surface moves up and down with time.
constexpr const char* kWaveScene = R"({"version": 1,
  "render": {"width": 32, "height": 32, "spp": 1, "integrator": "normals", "fps": 10},
  "geometries": {"wave": {"type": "test_deforming_grid", "size": 2, "divisions": 64, "wave": 0.2}},
  "cameras": [{"name": "top", "type": "orthographic", "from": [0, 0, 5], "to": [0, 0, 0], "height": 2}],
  "nodes": [{"name": "wave", "geometry": "wave", "rotate": [0, 0, 30]}]})";

// Rays straight down over the grid, nearest hit distance per ray (infinity: missed).
std::vector<float> hitDistances(const engine::Accelerator& accelerator) {
    std::vector<float> distances;
    for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 40; ++i) {
            engine::Ray ray;
            ray.origin = {-1.1f + 0.055f * (float(i) + 0.37f), -1.1f + 0.055f * (float(j) + 0.61f), 5.0f};
            ray.direction = {0.0f, 0.0f, -1.0f};
            engine::Hit hit;
            distances.push_back(accelerator.intersect(ray, hit) ? hit.t : engine::kInfinity);
        }
    return distances;
}

}  // namespace

TEST(DeformingMesh, IsRefittedFromFrameToFrameNotRebuilt) {
    const auto scene = loadMotionScene(kWaveScene, "wave_frames");
    engine::Renderer renderer(*scene, motionRegistry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    for (int frame = 0; frame < 3; ++frame) {
        request.time = scene->frameTime(frame);
        const engine::RenderResult result = renderer.render(request);
        ASSERT_TRUE(result.acceleratorBuilt);
        EXPECT_EQ(result.accelerator.deformingBuilt, frame == 0 ? 1u : 0u) << "frame " << frame;
        EXPECT_EQ(result.accelerator.deformingRefitted, frame == 0 ? 0u : 1u) << "frame " << frame;
    }
}

TEST(DeformingMesh, HitsAfterARefitEqualThoseOfAFreshBuild) {
    const auto scene = loadMotionScene(kWaveScene, "wave_hits");
    const engine::EvaluatedScene first = scene->evaluate(0.0);
    const engine::EvaluatedScene later = scene->evaluate(0.3);
    ASSERT_EQ(first.instances[0].shape->topologyId(), later.instances[0].shape->topologyId());

    const auto refitted = newEmbree();
    refitted->build(first);
    const std::vector<float> before = hitDistances(*refitted);
    refitted->build(later);
    ASSERT_EQ(refitted->stats().deformingRefitted, 1u);
    const auto fresh = newEmbree();
    fresh->build(later);
    ASSERT_EQ(fresh->stats().deformingBuilt, 1u);

    const std::vector<float> afterRefit = hitDistances(*refitted), afterBuild = hitDistances(*fresh);
    std::size_t moved = 0, hits = 0;
    for (std::size_t i = 0; i < afterBuild.size(); ++i) {
        EXPECT_EQ(afterRefit[i], afterBuild[i]) << "ray " << i;
        hits += std::isfinite(afterBuild[i]) ? 1 : 0;
        moved += std::abs(afterBuild[i] - before[i]) > 1e-3f ? 1 : 0;
    }
    // The check means something only if the surface did move and the rays did hit it.
    EXPECT_GT(hits, afterBuild.size() / 2);
    EXPECT_GT(moved, afterBuild.size() / 4);
}

namespace {

// Both motion-blur scenes: a 10 x 1 world-unit view, 200 x 20 pixels, of a shape of half-width
// 1 whose centre moves along x from -3 at t = 0 at 6 units per second (one frame per second).
constexpr int kWidth = 200, kHeight = 20;
constexpr double kPixel = 10.0 / kWidth;
constexpr double kStart = -3.0, kSpeed = 6.0;

std::string smearScene(const std::string& shutter, const std::string& geometry, const std::string& node) {
    return R"({"version": 1,
      "render": {"width": 200, "height": 20, "spp": 256, "integrator": "normals", "filter": "box", "fps": 1,
                 "shutter": )" + shutter + R"(},
      "geometries": {"shape": )" + geometry + R"(},
      "cameras": [{"name": "c", "type": "orthographic", "from": [0, 0, 10], "to": [0, 0, 0], "height": 1}],
      "nodes": [)" + node + R"(]})";
}

std::string movingSphereScene(const std::string& shutter) {
    return smearScene(shutter, R"({"type": "sphere", "radius": 1})", R"({"name": "ball", "geometry": "shape",
        "animation": {"translation": {"interpolation": "linear", "keys": [
          {"time": 0, "value": [-3, 0, 0]}, {"time": 2, "value": [9, 0, 0]}]}}})");
}

// The same motion, made by the grid's vertices (its velocity) instead of its node.
std::string deformingGridScene(const std::string& shutter) {
    return smearScene(shutter, R"({"type": "test_deforming_grid", "size": 2, "divisions": 4, "velocity": [6, 0, 0]})",
                      R"({"name": "grid", "geometry": "shape", "translate": [-3, 0, 0]})");
}

// The fraction of a shutter of `length` frames, from t = 0, during which the point (x, y) lies
// inside the moving shape, whose half-width at height y is halfWidth(y): its centre sweeps
// [kStart, kStart + kSpeed length] uniformly.
template <class HalfWidth>
double coveredFraction(double x, double y, double length, HalfWidth halfWidth) {
    const double a = kStart, b = kStart + kSpeed * length, h = halfWidth(y);
    if (h <= 0.0) return 0.0;
    return std::max(0.0, std::min(b, x + h) - std::max(a, x - h)) / (b - a);
}

// The expected coverage AOV of each column of pixels, averaged over the column:
// coveredFraction averaged over each pixel (the box filter spreads the samples uniformly over
// it). Whole columns, not one row, so that the 256 samples of each of 20 pixels average out
// the noise: the measured profile is then off by about 0.007 (one standard deviation).
template <class HalfWidth>
std::vector<double> expectedProfile(double length, HalfWidth halfWidth) {
    constexpr int kSub = 8;
    std::vector<double> expected(kWidth);
    for (int px = 0; px < kWidth; ++px) {
        double sum = 0.0;
        for (int sy = 0; sy < kHeight * kSub; ++sy)
            for (int sx = 0; sx < kSub; ++sx) {
                const double x = -5.0 + kPixel * (px + (sx + 0.5) / kSub);
                const double y = 0.5 - kPixel * (sy + 0.5) / kSub;
                sum += coveredFraction(x, y, length, halfWidth);
            }
        expected[std::size_t(px)] = sum / (kHeight * kSub * kSub);
    }
    return expected;
}

double meanAbsoluteError(const engine::Image& coverage, const std::vector<double>& expected) {
    double sum = 0.0;
    for (int px = 0; px < kWidth; ++px) {
        double column = 0.0;
        for (int py = 0; py < kHeight; ++py) column += coverage.at(px, py)[0];
        sum += std::abs(column / kHeight - expected[std::size_t(px)]);
    }
    return sum / kWidth;
}

const engine::Image& coverageOf(const engine::RenderResult& result) { return result.aovs.at(0).second; }

// About half the columns are smeared, each off by 0.0055 on average: 0.003 over the profile.
constexpr double kTolerance = 0.01;

// Checks a [0, 0.5] shutter's smear of a shape whose half-width at height y is halfWidth(y).
template <class HalfWidth>
void expectHalfFrameSmear(const engine::Image& coverage, HalfWidth halfWidth) {
    EXPECT_LT(meanAbsoluteError(coverage, expectedProfile(0.5, halfWidth)), kTolerance);
    // The tolerance tells shutters apart: a shutter 20% shorter or longer is far outside it.
    EXPECT_GT(meanAbsoluteError(coverage, expectedProfile(0.4, halfWidth)), 3 * kTolerance);
    EXPECT_GT(meanAbsoluteError(coverage, expectedProfile(0.6, halfWidth)), 3 * kTolerance);
}

}  // namespace

TEST(MotionBlur, MovingSphereSmearsAsTheAnalyticCoverage) {
    const auto scene = loadMotionScene(movingSphereScene("[0, 0.5]"), "smear_sphere");
    const auto result = engine_test::renderScene(*scene, scene->settings, {engine::Aov::Coverage});
    expectHalfFrameSmear(coverageOf(result), [](double y) { return std::sqrt(std::max(0.0, 1.0 - y * y)); });
}

TEST(MotionBlur, DeformingGridSmearsAsTheAnalyticCoverage) {
    // The grid's vertices move, not its node: deformation blur through vertex steps.
    const auto scene = loadMotionScene(deformingGridScene("[0, 0.5]"), "smear_grid");
    const auto result = engine_test::renderScene(*scene, scene->settings, {engine::Aov::Coverage});
    expectHalfFrameSmear(coverageOf(result), [](double) { return 1.0; });
}

TEST(MotionBlur, ClosedShutterShowsTheShapeAtTheFrameTime) {
    const auto scene = loadMotionScene(deformingGridScene("[0, 0]"), "sharp_grid");
    const auto result = engine_test::renderScene(*scene, scene->settings, {engine::Aov::Coverage});
    // Sharp: covered exactly where the square is at t = 0, x in (-4, -2).
    const engine::Image& coverage = coverageOf(result);
    for (int px = 0; px < kWidth; ++px) {
        const double x = -5.0 + kPixel * (px + 0.5);
        EXPECT_EQ(coverage.at(px, kHeight / 2)[0], std::abs(x - kStart) < 1.0 ? 1.0f : 0.0f) << "pixel " << px;
    }
}

TEST(MotionBlur, BlurredImageIsTheSameForAnyThreadCount) {
    const auto scene = loadMotionScene(movingSphereScene("[-0.25, 0.25]"), "smear_threads");
    engine::RenderSettings settings = scene->settings;
    settings.samplesPerPixel = 8;
    settings.integrator = engine::RenderObjectChoice("path");
    const auto one = engine_test::renderScene(*scene, settings, {engine::Aov::Coverage}, false, 1, 1.0);
    const auto three = engine_test::renderScene(*scene, settings, {engine::Aov::Coverage}, false, 3, 1.0);
    EXPECT_EQ(one.color.pixels, three.color.pixels);
    EXPECT_EQ(coverageOf(one).pixels, coverageOf(three).pixels);
}

TEST(MotionBlur, ShutterIsInFramesRelativeToTheFrameTime) {
    // At 4 frames per second, frame 4 (t = 1 s) with a shutter [-0.5, 0.5] spans t in
    // [0.875, 1.125] s: the sphere's centre sweeps [2.25, 3.75].
    const auto scene = loadMotionScene(movingSphereScene("[-0.5, 0.5]"), "smear_frames");
    engine::RenderSettings settings = scene->settings;
    settings.framesPerSecond = 4.0;
    const engine::EvaluatedScene evaluated = scene->evaluate(1.0, {}, {0.875, 1.125, 2});
    ASSERT_EQ(evaluated.instances[0].worldFromLocalSteps.size(), 2u);
    EXPECT_FLOAT_EQ(evaluated.instances[0].worldFromLocalSteps[0][3].x, 2.25f);
    EXPECT_FLOAT_EQ(evaluated.instances[0].worldFromLocalSteps[1][3].x, 3.75f);
    const auto result = engine_test::renderScene(*scene, settings, {engine::Aov::Coverage}, false, 0, 1.0);
    // Covered during the whole shutter: |x - c| < 1 for every c in [2.25, 3.75], x in (2.75, 3.25).
    const engine::Image& coverage = coverageOf(result);
    EXPECT_EQ(coverage.at(int((3.0 + 5.0) / kPixel), kHeight / 2)[0], 1.0f);
    // Never covered: before 1.25 or after 4.75.
    EXPECT_EQ(coverage.at(int((1.0 + 5.0) / kPixel), kHeight / 2)[0], 0.0f);
    EXPECT_EQ(coverage.at(int((4.9 + 5.0) / kPixel), kHeight / 2)[0], 0.0f);
    // Partly: x = 2 is covered while c < 3, half of the shutter.
    EXPECT_NEAR(coverage.at(int((2.0 + 5.0) / kPixel), kHeight / 2)[0], 0.5, 0.1);
}

// A shape that several instances share has its own BVH, kept from build to build by the shape's
// address. While kept, the accelerator must hold the shape: were it freed, a new shape of a
// later frame could be given its address and be traced through the old shape's BVH.
TEST(SharedShapeCache, HoldsTheShapeItKeepsABvhFor) {
    const auto accelerator = newEmbree();
    std::weak_ptr<const engine::Shape> shared;
    {
        const auto scene = loadMotionScene(R"({"version": 1,
          "geometries": {"ball": {"type": "sphere", "radius": 0.5}},
          "cameras": [{"name": "front", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0]}],
          "nodes": [{"name": "a", "geometry": "ball", "translate": [-1, 0, 0]},
                    {"name": "b", "geometry": "ball", "translate": [1, 0, 0]}]})",
                                           "shared_shape");
        const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
        ASSERT_EQ(evaluated.instances.size(), 2u);
        ASSERT_EQ(evaluated.instances[0].shape, evaluated.instances[1].shape);
        shared = evaluated.instances[0].shape;
        accelerator->build(evaluated);
    }
    EXPECT_FALSE(shared.expired()) << "the scene is gone and the accelerator keeps a BVH for a shape it let go";
    accelerator->build(engine::EvaluatedScene{});
    EXPECT_TRUE(shared.expired()) << "a build without the shape still holds it";
}

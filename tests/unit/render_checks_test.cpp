// Checks of the renderer that do not trust any golden image: analytic areas, a white
// furnace, agreement of two integrators, mask against coverage, and thread-count
// independence.

#include "render_support.h"

#include <engine/error.h>
#include <engine/image.h>
#include <engine/render.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using engine_test::channelMean;
using engine_test::loadSceneText;
using engine_test::renderScene;

namespace {

double maskArea(const engine::Image& mask) {
    double covered = 0.0;
    for (float value : mask.pixels) covered += value > 0.5f ? 1.0 : 0.0;
    return covered;
}

std::string sphereScene(const std::string& camera, double radius) {
    return R"({"version": 1,
      "render": {"width": 200, "height": 200, "spp": 1},
      "geometries": {"ball": {"type": "sphere", "radius": )" + std::to_string(radius) + R"(}},
      "cameras": [)" + camera + R"(],
      "nodes": [{"name": "ball", "geometry": "ball"}]})";
}

}  // namespace

TEST(RenderChecks, OrthographicSphereMaskAreaIsPiRSquared) {
    // The image spans 4 x 4 world units; a sphere of radius 1.3 covers pi r^2 of them.
    const double radius = 1.3, viewHeight = 4.0;
    const auto scene = loadSceneText(
        sphereScene(R"({"name": "c", "type": "orthographic", "from": [0, 0, 10], "to": [0, 0, 0], "height": 4})", radius),
        "ortho_sphere");
    const auto result = renderScene(*scene, scene->settings, {}, true);
    const double pixelArea = (viewHeight / 200.0) * (viewHeight / 200.0);
    const double expected = std::numbers::pi * radius * radius / pixelArea;
    EXPECT_NEAR(maskArea(result.mask), expected, 0.005 * expected);
}

TEST(RenderChecks, PerspectiveSphereMaskAreaMatchesItsSilhouette) {
    // Seen from distance d, a sphere's silhouette is a cone of half-angle asin(r / d); on the
    // image plane of a centred pinhole camera that is a disk of radius tan(asin(r / d)).
    const double radius = 1.0, distance = 6.0, fovDegrees = 30.0;
    const auto scene = loadSceneText(
        sphereScene(R"({"name": "c", "type": "perspective", "from": [0, 0, 6], "to": [0, 0, 0], "fov": 30})", radius),
        "perspective_sphere");
    const auto result = renderScene(*scene, scene->settings, {}, true);
    const double planeRadius = std::tan(std::asin(radius / distance));
    const double pixelsPerUnit = 100.0 / std::tan(fovDegrees * std::numbers::pi / 360.0);
    const double expected = std::numbers::pi * std::pow(planeRadius * pixelsPerUnit, 2.0);
    EXPECT_NEAR(maskArea(result.mask), expected, 0.01 * expected);
}

TEST(RenderChecks, WhiteFurnaceConvergesToTheEnvironmentRadiance) {
    // Every surface reflects all it receives, so under a uniform environment of radiance L
    // every pixel is L, however the light bounces between the box, the ball and the floor.
    const auto scene = loadSceneText(R"({"version": 1,
      "render": {"width": 48, "height": 48, "spp": 64, "max_depth": 64, "integrator": "path"},
      "materials": {"white": {"type": "diffuse", "albedo": 1}},
      "geometries": {"box": {"type": "box", "size": [1, 1, 1]}, "ball": {"type": "sphere", "radius": 0.4},
                     "floor": {"type": "quad", "size": [3, 3]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [1.5, 1.5, 2.5], "to": [0, 0.3, 0], "fov": 50}],
      "environment": {"type": "constant", "radiance": 0.5},
      "nodes": [
        {"name": "floor", "geometry": "floor", "material": "white", "rotate": [-90, 0, 0]},
        {"name": "box", "geometry": "box", "material": "white", "translate": [-0.4, 0.5, -0.3]},
        {"name": "ball", "geometry": "ball", "material": "white", "translate": [0.6, 0.4, 0.3]}]})",
                                     "white_furnace");
    const auto result = renderScene(*scene, scene->settings, {}, true);
    ASSERT_GT(maskArea(result.mask), 0.5 * 48 * 48);  // the view is mostly geometry
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channelMean(result.color, c, &result.mask), 0.5, 0.005);
    // No pixel strays far: a biased light or BSDF sample shows as a region, not as noise.
    int outliers = 0;
    for (float value : result.color.pixels) outliers += std::abs(value - 0.5f) > 0.1f ? 1 : 0;
    EXPECT_LT(outliers, int(result.color.pixels.size() / 100));
}

TEST(RenderChecks, WhittedAndPathAgreeOnDirectLight) {
    // Direct light only (path with max_depth 1): both integrators estimate the same integral,
    // from a point light (hard shadow) and a quad light (soft shadow), so 8x8-pixel block
    // means must agree within noise.
    const auto scene = loadSceneText(R"({"version": 1,
      "render": {"width": 64, "height": 64, "spp": 256, "max_depth": 1},
      "materials": {"grey": {"type": "diffuse", "albedo": 0.7}},
      "geometries": {"floor": {"type": "quad", "size": [6, 6]}, "block": {"type": "box", "size": [0.6, 0.6, 0.6]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 3, 3], "to": [0, 0, 0], "fov": 45}],
      "lights": [{"type": "point", "position": [1, 2, 0.5], "intensity": 3},
                 {"type": "quad", "center": [-1, 2, -0.5], "u": [0.8, 0, 0], "v": [0, 0, 0.8], "radiance": 4}],
      "nodes": [{"name": "floor", "geometry": "floor", "material": "grey", "rotate": [-90, 0, 0]},
                {"name": "block", "geometry": "block", "material": "grey", "translate": [0, 0.3, 0]}]})",
                                     "direct_light");
    engine::RenderSettings path = scene->settings, whitted = scene->settings;
    whitted.integrator.type = "whitted";  // with the same keys: max_depth 1
    const auto a = renderScene(*scene, path);
    const auto b = renderScene(*scene, whitted);
    double total = 0.0;
    for (int by = 0; by < 8; ++by)
        for (int bx = 0; bx < 8; ++bx) {
            double sumA = 0.0, sumB = 0.0;
            for (int y = by * 8; y < by * 8 + 8; ++y)
                for (int x = bx * 8; x < bx * 8 + 8; ++x) {
                    sumA += a.color.at(x, y)[1];
                    sumB += b.color.at(x, y)[1];
                }
            total += sumB;
            EXPECT_NEAR(sumA / 64.0, sumB / 64.0, 0.02 + 0.03 * sumB / 64.0) << "block " << bx << "," << by;
        }
    EXPECT_GT(total, 0.0);  // the scene is lit at all
}

TEST(RenderChecks, MaskAgreesWithCoverage) {
    const auto scene = loadSceneText(R"({"version": 1,
      "render": {"width": 80, "height": 60, "spp": 64, "filter": "box", "filter_radius": 0.5, "integrator": "normals"},
      "geometries": {"ball": {"type": "sphere", "radius": 0.8}, "block": {"type": "box", "size": [0.7, 1.4, 0.7]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0], "fov": 40}],
      "nodes": [{"name": "ball", "geometry": "ball", "translate": [-0.8, 0, 0]},
                {"name": "block", "geometry": "block", "translate": [1, 0, 0], "rotate": [20, 30, 0]}]})",
                                     "mask_coverage");
    const auto result = renderScene(*scene, scene->settings, {engine::Aov::Coverage}, true);
    ASSERT_EQ(result.aovs.size(), 1u);
    const engine::Image& coverage = result.aovs[0].second;
    double coverageSum = 0.0, edgePixels = 0.0;
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            const float c = coverage.at(x, y)[0], m = result.mask.at(x, y)[0];
            coverageSum += c;
            if (c > 0.0f && c < 1.0f) edgePixels += 1.0;
            if (c == 1.0f || c == 0.0f) {
                EXPECT_EQ(m, c) << x << "," << y;
            }
        }
    // Both measure the projected area; they differ only along edges, by under half a pixel each.
    EXPECT_GT(maskArea(result.mask), 300.0);
    EXPECT_NEAR(maskArea(result.mask), coverageSum, 0.5 * edgePixels);
}

TEST(RenderChecks, ImageDoesNotDependOnThreadCount) {
    const auto scene = loadSceneText(R"({"version": 1,
      "render": {"width": 70, "height": 50, "spp": 4, "max_depth": 4},
      "geometries": {"ball": {"type": "sphere", "radius": 0.8}, "floor": {"type": "quad", "size": [5, 5]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 1, 4], "to": [0, 0, 0]}],
      "environment": {"type": "constant", "radiance": 1},
      "lights": [{"type": "sphere", "center": [2, 3, 1], "radius": 0.3, "radiance": 20}],
      "nodes": [{"name": "ball", "geometry": "ball", "translate": [0, 0.8, 0]},
                {"name": "floor", "geometry": "floor", "rotate": [-90, 0, 0]}]})",
                                     "threads");
    const auto one = renderScene(*scene, scene->settings, {engine::Aov::Depth}, true, 1);
    const auto two = renderScene(*scene, scene->settings, {engine::Aov::Depth}, true, 2);
    EXPECT_EQ(one.color.pixels, two.color.pixels);
    EXPECT_EQ(one.mask.pixels, two.mask.pixels);
    EXPECT_EQ(one.aovs[0].second.pixels, two.aovs[0].second.pixels);
}

// A ball of radius 0.5 moving from x = -1 at t = 0 to x = +1 at t = 1, seen orthographically
// 4 units high on 40 x 40 pixels (10 pixels per unit).
const char* const kMovingBall = R"({"version": 1,
  "render": {"width": 40, "height": 40, "spp": 1, "integrator": "normals", "fps": 10},
  "geometries": {"ball": {"type": "sphere", "radius": 0.5}},
  "cameras": [{"name": "c", "type": "orthographic", "from": [0, 0, 5], "to": [0, 0, 0], "height": 4}],
  "nodes": [{"name": "ball", "geometry": "ball",
             "animation": {"translation": {"keys": [{"time": 0, "value": [-1, 0, 0]}, {"time": 1, "value": [1, 0, 0]}]}}}]})";

// Renders of the same time and camera (a progressive view's passes) reuse the evaluated scene
// and its accelerator; a new time builds them again. The images are the same either way.
TEST(RenderChecks, TheAcceleratorIsKeptForTheSameTimeAndCamera) {
    const auto scene = loadSceneText(kMovingBall, "kept-accelerator");
    engine::Renderer renderer(*scene, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    const engine::RenderResult first = renderer.render(request);
    EXPECT_TRUE(first.acceleratorBuilt);
    const engine::RenderResult again = renderer.render(request);
    EXPECT_FALSE(again.acceleratorBuilt);
    EXPECT_EQ(again.color.pixels, first.color.pixels);
    request.time = 0.5;
    const engine::RenderResult later = renderer.render(request);
    EXPECT_TRUE(later.acceleratorBuilt);
    EXPECT_NE(later.color.pixels, first.color.pixels) << "the ball moved";
    request.time = 0.0;
    EXPECT_EQ(renderer.render(request).color.pixels, first.color.pixels);
}

TEST(RenderChecks, AnimatedNodesMoveBetweenFrames) {
    const auto scene = loadSceneText(kMovingBall, "animated");
    ASSERT_TRUE(scene->isAnimated());
    auto centreX = [&](double time) {
        const auto result = renderScene(*scene, scene->settings, {}, true, 0, time);
        double sum = 0.0, count = 0.0;
        for (int y = 0; y < 40; ++y)
            for (int x = 0; x < 40; ++x)
                if (result.mask.at(x, y)[0] > 0.5f) sum += x + 0.5, count += 1.0;
        return sum / count;
    };
    // World x = -1, 0, +1 maps to pixel 10, 20, 30 (10 pixels per unit).
    EXPECT_NEAR(centreX(0.0), 10.0, 0.5);
    EXPECT_NEAR(centreX(0.5), 20.0, 0.5);
    EXPECT_NEAR(centreX(1.0), 30.0, 0.5);
}

TEST(RenderChecks, RefusesImagesOverTheLimitBeforeAllocating) {
    const auto scene = loadSceneText(sphereScene(R"({"name": "c", "type": "perspective"})", 1.0), "too_big");
    engine::RenderSettings settings = scene->settings;
    settings.width = 16384;
    settings.height = 16384;  // each side allowed, the pixel count is not
    EXPECT_THROW(renderScene(*scene, settings), engine::Error);
}

TEST(RenderChecks, PassesOfSamplesAverageToOneRenderOfAllOfThem) {
    const auto scene = loadSceneText(R"({"version": 1,
      "render": {"width": 24, "height": 16, "spp": 2, "max_depth": 3},
      "geometries": {"ball": {"type": "sphere", "radius": 0.8}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 4], "to": [0, 0, 0]}],
      "environment": {"type": "constant", "radiance": 1},
      "nodes": [{"name": "ball", "geometry": "ball"}]})",
                                     "progressive");
    engine::Renderer renderer(*scene, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    const engine::Image first = renderer.render(request).color;
    request.firstSample = 2;
    const engine::Image second = renderer.render(request).color;
    request.firstSample = 0;
    request.settings.samplesPerPixel = 4;
    const engine::Image all = renderer.render(request).color;
    EXPECT_NE(first.pixels, second.pixels);  // the passes really draw different samples
    for (std::size_t i = 0; i < all.pixels.size(); ++i)
        ASSERT_NEAR(all.pixels[i], 0.5f * (first.pixels[i] + second.pixels[i]), 1e-5f) << i;
}

// render.integrator as an object: its keys reach the integrator the renderer makes, the old
// render.max_depth means the same, and a renderer asked for other keys makes a new one.

#include "render_support.h"

#include <engine/render.h>

#include <gtest/gtest.h>

#include <string>

namespace {

// Two facing grey plates lit by a point light between them: most of the light on the floor
// comes from bounces, so the depth of the paths shows.
std::unique_ptr<engine::Scene> platesScene(const std::string& render, const std::string& name) {
    return engine_test::loadSceneText(R"({"version": 1,
      "render": )" + render + R"(,
      "materials": {"grey": {"type": "diffuse", "albedo": 0.9}},
      "geometries": {"plate": {"type": "quad", "size": [20, 20]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0.5, -3], "to": [0, 0, 0], "fov": 60}],
      "lights": [{"type": "point", "position": [0, 0.5, 0], "intensity": 2}],
      "nodes": [{"name": "floor", "geometry": "plate", "material": "grey", "rotate": [-90, 0, 0]},
                {"name": "ceiling", "geometry": "plate", "material": "grey", "rotate": [90, 0, 0], "translate": [0, 1, 0]}]})",
                                      name);
}

const char* kSize = R"("width": 24, "height": 16, "spp": 16)";

double meanGreen(const engine::RenderResult& result) { return engine_test::channelMean(result.color, 1); }

}  // namespace

TEST(IntegratorParameters, MaxDepthOfTheIntegratorObjectLimitsThePaths) {
    const auto direct = platesScene(std::string("{") + kSize + R"(, "integrator": {"type": "path", "max_depth": 1}})", "direct");
    const auto bounced = platesScene(std::string("{") + kSize + R"(, "integrator": {"type": "path", "max_depth": 12}})", "bounced");

    const double directMean = meanGreen(engine_test::renderScene(*direct, direct->settings));
    const double bouncedMean = meanGreen(engine_test::renderScene(*bounced, bounced->settings));

    EXPECT_GT(directMean, 0.0);
    EXPECT_GT(bouncedMean, 1.5 * directMean);
}

TEST(IntegratorParameters, RenderMaxDepthIsTheSameAsTheIntegratorsKey) {
    const auto alias = platesScene(std::string("{") + kSize + R"(, "max_depth": 2, "integrator": "path"})", "alias");
    const auto key = platesScene(std::string("{") + kSize + R"(, "integrator": {"type": "path", "max_depth": 2}})", "key");

    EXPECT_EQ(engine_test::renderScene(*alias, alias->settings).color.pixels,
              engine_test::renderScene(*key, key->settings).color.pixels);
}

TEST(IntegratorParameters, ARendererAskedForOtherKeysMakesANewIntegrator) {
    const auto direct = platesScene(std::string("{") + kSize + R"(, "integrator": {"type": "path", "max_depth": 1}})", "direct");
    const auto bounced = platesScene(std::string("{") + kSize + R"(, "integrator": {"type": "path", "max_depth": 12}})", "bounced");
    engine::Renderer renderer(*bounced, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = bounced->settings;
    const engine::RenderResult first = renderer.render(request);

    request.settings.integrator = direct->settings.integrator;  // the same type, other keys
    const engine::RenderResult second = renderer.render(request);

    EXPECT_EQ(second.color.pixels, engine_test::renderScene(*direct, direct->settings).color.pixels);
    EXPECT_NE(second.color.pixels, first.color.pixels);
}

// A morph texture on a quad, rendered: the picture follows the scene's time, so the
// renderer hands each frame's time to the textures.

#include "anim2d_test_support.h"
#include "render_support.h"

#include <gtest/gtest.h>

namespace {

TEST(MorphTextureRender, AQuadShowsTheMorphAtTheFramesTime) {
    const auto folder = engine_test::testOutputFolder("scenes/anim2d_morph_render");  // beside the scene file
    const engine::WriteOptions exact{engine::PixelFormat::Float, true};
    engine::writeImage(folder / "dark.exr", anim2dtest::makeImage(2, 2, 3, [](int, int, int) { return 0.2f; }), exact);
    engine::writeImage(folder / "light.exr", anim2dtest::makeImage(2, 2, 3, [](int, int, int) { return 0.8f; }), exact);
    anim2dtest::writeText(folder / "lines.json", R"({"lines": [{"source": [0, 0, 2, 0], "target": [0, 0, 2, 2]}]})");
    const auto scene = engine_test::loadSceneText(R"({"version": 1,
      "render": {"width": 8, "height": 8, "spp": 1},
      "textures": {"fade": {"type": "morph", "first": "dark.exr", "second": "light.exr", "lines": "lines.json", "duration": 1}},
      "materials": {"screen": {"type": "emissive", "radiance": "fade"}},
      "geometries": {"panel": {"type": "quad", "size": [4, 4]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 3], "to": [0, 0, 0], "fov": 30}],
      "nodes": [{"name": "panel", "geometry": "panel", "material": "screen"}]})",
                                                  "anim2d_morph_render/scene");
    const auto meanRed = [&](double time) {
        return engine_test::channelMean(engine_test::renderScene(*scene, scene->settings, {}, false, 1, time).color, 0);
    };
    EXPECT_NEAR(meanRed(0.0), 0.2, 1e-3);
    EXPECT_NEAR(meanRed(0.5), 0.5, 1e-3);  // constant images: the dissolve alone
    EXPECT_NEAR(meanRed(1.0), 0.8, 1e-3);
}

}  // namespace

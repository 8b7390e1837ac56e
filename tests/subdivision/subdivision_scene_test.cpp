// scenes/subdivision.json in both backends: a cube cage beside its Catmull-Clark surface, a
// creased cube and CesiumMan subdivided after skinning, drawn by OpenGL and ray traced by Embree
// over the same pixels (within the 0.5%), with the refined triangle counts.

#include "gl_support.h"
#include "render_support.h"

#include <subdivision/subdivision.h>

#include <engine/render.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

namespace {

TEST(SubdivisionScene, BothBackendsCoverTheSamePixels) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const auto scene = engine::loadScene(std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/subdivision.json", engine_test::fullRegistry());
    engine::RenderSettings settings = scene->settings;
    settings.width = 160;
    settings.height = 120;
    settings.samplesPerPixel = 1;
    scene->settings.width = settings.width;
    scene->settings.height = settings.height;
    const double time = scene->frameTime(5);
    const engine::RenderResult embree = engine_test::renderScene(*scene, settings, {}, true, 0, time);
    const gl_test::GlFrame gl = gl_test::drawScene(*scene, time);
    ASSERT_EQ(gl.mask.pixels.size(), embree.mask.pixels.size());
    std::size_t differing = 0, covered = 0;
    for (std::size_t i = 0; i < gl.mask.pixels.size(); ++i) {
        differing += (gl.mask.pixels[i] > 0.5f) != (embree.mask.pixels[i] > 0.5f) ? 1 : 0;
        covered += embree.mask.pixels[i] > 0.5f ? 1 : 0;
    }
    std::cout << differing << " of " << gl.mask.pixels.size() << " mask pixels differ between OpenGL and Embree\n";
    EXPECT_GT(covered, gl.mask.pixels.size() / 4);
    EXPECT_LE(double(differing) / double(gl.mask.pixels.size()), 0.005) << differing << " pixels differ";
    // The floor's 2 triangles, the cage's 12, two cubes' 6 * 4^3 quads and CesiumMan's 4672
    // triangles as 3 quads each at level 1.
    EXPECT_EQ(embree.accelerator.triangleCount, 2u + 12u + 2u * 2u * 6u * 64u + 2u * 3u * 4672u);
}

// The subdivided CesiumMan keeps one topology id, so Embree builds it once and refits it on the
// following frames (the cubes are static: neither built as deforming nor refitted).
TEST(SubdivisionScene, TheSubdividedCharacterIsRefittedFromFrameToFrame) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const auto scene = engine::loadScene(std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/subdivision.json", engine_test::fullRegistry());
    engine::Renderer renderer(*scene, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    request.settings.width = 16;
    request.settings.height = 12;
    request.settings.samplesPerPixel = 1;
    for (int frame = 0; frame < 3; ++frame) {
        request.time = scene->frameTime(frame);
        const engine::RenderResult result = renderer.render(request);
        EXPECT_EQ(result.accelerator.deformingBuilt, frame == 0 ? 1u : 0u) << "frame " << frame;
        EXPECT_EQ(result.accelerator.deformingRefitted, frame == 0 ? 0u : 1u) << "frame " << frame;
    }
}

}  // namespace

// Golden images of the OpenGL backend: every scene in tests/golden/ drawn headless (OSMesa,
// llvmpipe) at its own settings and compared with tests/golden-gl/references/<name>.png, as
// the renderer's golden test compares them (in 8-bit display space, golden_support.h). A failure writes the
// actual image and a difference image into the build tree and names them.
// `tools/update-goldens --gl` regenerates the references; nothing here ever writes them.

#include "gl_support.h"
#include "golden_support.h"

#include <engine/scene_loader.h>

namespace {

// One set of limits for every scene: llvmpipe draws deterministically (no Monte Carlo noise),
// so the mean and bias limits are a small fraction of a level. Another Mesa version may
// rasterise a few edge pixels differently, by any amount: up to 0.2% of the pixels may differ
// by more than 2 levels, and a 4x4 block by 16 levels (one of its pixels entirely). Today
// terrain-planet differs from its reference in 12 pixels (up to 59 levels, worst block 3.7).
const engine_test::GoldenLimits kGlGoldenLimits{2, 0.002, 0.05, 0.25, 16.0, "OpenGL: deterministic; margin for another Mesa's edge pixels"};

const std::filesystem::path kReferenceFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden-gl" / "references";

class GlGoldenImage : public testing::TestWithParam<std::string> {};

TEST_P(GlGoldenImage, MatchesReference) {
    const std::string name = GetParam();
    const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (name + ".json"), engine_test::fullRegistry());
    const gl_test::GlFrame frame = gl_test::drawScene(*scene, scene->frameTime(scene->settings.frameStart));
    engine_test::expectMatchesReference(frame.color, kReferenceFolder / (name + ".png"), name, "golden-gl",
                                        "tools/update-goldens --gl " + name, kGlGoldenLimits);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlGoldenImage, testing::ValuesIn(engine_test::goldenScenes()), engine_test::goldenTestName);

}  // namespace

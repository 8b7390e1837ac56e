// Golden-image tests of the Embree renderer: every scene in tests/golden/ renders with its
// own settings at its first frame and is compared with tests/golden/references/<name>.png
// (tests/support/golden_support.h has the comparison and its thresholds).

#include "golden_support.h"

#include <engine/scene_loader.h>

namespace {

class GoldenImage : public testing::TestWithParam<std::string> {};

TEST_P(GoldenImage, MatchesReference) {
    const std::string name = GetParam();
    const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (name + ".json"), engine_test::fullRegistry());
    // A scene shows its first frame, so an animated golden scene picks its pose with "frames".
    const engine::RenderResult result = engine_test::renderScene(*scene, scene->settings, {}, false, 0,
                                                                 scene->frameTime(scene->settings.frameStart));
    engine_test::expectMatchesReference(result.color, engine_test::kGoldenSceneFolder / "references" / (name + ".png"),
                                        name, "golden", "tools/update-goldens " + name);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenImage, testing::ValuesIn(engine_test::goldenScenes()), engine_test::goldenTestName);

}  // namespace

// Golden-image tests of the Embree renderer: every scene in tests/golden/ renders with its
// own settings at its first frame and is compared in display space with
// tests/golden/references/<name>.png, within the scene's limits (golden_limits.h; the
// comparison is in tests/support/golden_support.h).

#include "golden_limits.h"
#include "golden_support.h"

#include <engine/scene_loader.h>

namespace {

std::unique_ptr<engine::Scene> loadGoldenScene(const std::string& name) {
    return engine::loadScene(engine_test::kGoldenSceneFolder / (name + ".json"), engine_test::fullRegistry());
}

class GoldenImage : public testing::TestWithParam<std::string> {};

TEST_P(GoldenImage, MatchesReference) {
    const std::string name = GetParam();
    const auto scene = loadGoldenScene(name);
    engine_test::expectMatchesReference(engine_test::renderGoldenFrame(*scene),
                                        engine_test::kGoldenSceneFolder / "references" / (name + ".png"), name, "golden",
                                        "tools/update-goldens " + name, engine_test::limitsFor(engine_test::kGoldenLimits, name));
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenImage, testing::ValuesIn(engine_test::goldenScenes()), engine_test::goldenTestName);

// docs/terrain.md: the terrain's mesh and height-field representations give the same image,
// within the golden limits of the mesh's scene (the scenes differ only in "representation").
TEST(GoldenAgreement, TerrainHeightFieldRendersAsTheMesh) {
    const auto heightField = loadGoldenScene("terrain-notes-heightfield");
    engine_test::expectMatchesReference(engine_test::renderGoldenFrame(*heightField),
                                        engine_test::kGoldenSceneFolder / "references" / "terrain-notes.png",
                                        "terrain-notes-heightfield-as-mesh", "golden",
                                        "(nothing: the two representations must agree)",
                                        engine_test::limitsFor(engine_test::kGoldenLimits, "terrain-notes"));
}

}  // namespace

// scenes/fox-walk-run.json: the Fox crossfading from Walk to Run across a fractal terrain with
// its four feet planted. Its lowest vertex (a sole) is checked against the scene's drawn
// terrain (the node's own terrain.fractal, asked through engine::Ground): on the surface with
// planting, well off it without (the same character without the foot_planting key). Then a
// few frames render at a low resolution.

#include "character_test_support.h"
#include "render_support.h"

#include <engine/ground.h>
#include <engine/render.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

std::shared_ptr<engine::Geometry> geometryNamed(const engine::Scene& scene, const std::string& name) {
    for (std::size_t i = 0; i < scene.geometryNames.size(); ++i)
        if (scene.geometryNames[i] == name) return scene.geometries[i];
    ADD_FAILURE() << "no geometry " << name;
    return nullptr;
}

// The lowest height of the fox's vertices over the ground below each (model units: cm).
float lowestClearance(const engine::Geometry& fox, const engine::Ground& ground, double time) {
    const std::shared_ptr<const engine::Shape> shape = fox.evaluate(time);
    const engine::TriangleMesh* mesh = shape->triangles();
    float lowest = 1e30f;
    for (const glm::vec3& p : mesh->positions) lowest = std::min(lowest, p.y - *ground.heightAt(p.x, p.z));
    return lowest;
}

const std::filesystem::path kScene = std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/fox-walk-run.json";

}  // namespace

TEST(FoxWalkRun, FeetStayOnTheTerrainWithPlantingAndNotWithout) {
    const auto scene = engine::loadScene(kScene, character_test::registry());
    const auto fox = geometryNamed(*scene, "fox"), terrain = geometryNamed(*scene, "terrain");
    ASSERT_TRUE(fox && terrain);
    const engine::Ground* ground = engine::ground(*terrain);
    ASSERT_NE(ground, nullptr);
    // The same fox, feet as animated on a flat floor.
    const auto unplanted = character_test::createCharacter(
        R"({"type": "character", "file": ")" + (kScene.parent_path() / "characters/Fox/Fox.glb").string() +
        R"(", "animation": "Walk", "blend_with": "Run", "crossfade": [1, 2], "travel": [0, 0, 150]})");
    // Over the frames, the mean distance of the lowest vertex from the terrain: some frames of
    // the run have every foot off the ground, so it is not zero even when planted.
    double planted = 0.0, notPlanted = 0.0;
    int frames = 0;
    for (int frame = 0; frame < 96; frame += 5, ++frames) {
        const double time = scene->frameTime(frame);
        planted += std::abs(lowestClearance(*fox, *ground, time));
        notPlanted += std::abs(lowestClearance(*unplanted, *ground, time));
    }
    planted /= frames;
    notPlanted /= frames;
    // cm, of a fox 155 cm long; measured 3.97 and 18.87. The feet are not turned to the slope,
    // so a toe or heel is off the surface by the slope times the foot's length.
    EXPECT_LT(planted, 5.0);
    EXPECT_GT(notPlanted, 15.0);
    std::printf("lowest vertex off the terrain: %.2f cm planted, %.2f cm unplanted (mean of %d frames)\n", planted, notPlanted, frames);
}

TEST(FoxWalkRun, RendersAFewSmallFrames) {
    const auto scene = engine::loadScene(kScene, character_test::registry());
    engine::Renderer renderer(*scene, character_test::registry());
    for (int frame : {0, 47, 95}) {
        engine::RenderRequest request;
        request.settings = scene->settings;
        request.settings.width = 48;
        request.settings.height = 27;
        request.settings.samplesPerPixel = 1;
        request.mask = true;
        request.time = scene->frameTime(frame);
        const engine::RenderResult result = renderer.render(request);
        EXPECT_GT(engine_test::channelMean(result.mask, 0), 0.5) << "frame " << frame << ": the terrain and the fox";
    }
}

// Foot planting (plugins/character/foot_planting.h) of the walking CesiumMan on a sloped ground
// (an analytic plane written here) and on a fractal terrain (the terrain plugin's
// terrain.fractal through engine::Ground): with planting, every planted foot (one the walk puts
// on its flat floor) rests on the surface at its (x, z); without, it does not. The terrain's
// heights are checked against its own mesh, and the character's foot_planting key errors.

#include "character_test_support.h"

#include <animation_jobs.h>
#include <foot_planting.h>
#include <gltf_import.h>

#include <engine/ground.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace character;

namespace {

// y = a x + b z + c.
class SlopedGround final : public engine::Ground {
public:
    SlopedGround(float a, float b, float c) : a_(a), b_(b), c_(c) {}
    std::optional<float> heightAt(float x, float z) const override { return a_ * x + b_ * z + c_; }

private:
    float a_, b_, c_;
};

const CharacterAsset& cesiumMan() {
    static const CharacterAsset asset = importGltf(std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/characters/CesiumMan/CesiumMan.gltf");
    return asset;
}

std::uint32_t joint(const std::string& name) {
    const auto& names = cesiumMan().skeleton.names;
    const auto found = std::find(names.begin(), names.end(), name);
    EXPECT_NE(found, names.end()) << name;
    return std::uint32_t(found - names.begin());
}

// CesiumMan's legs (its nodes have no names, so the importer calls them by their index in the
// file): hip, knee and ankle joints of each side.
std::vector<Leg> cesiumLegs() { return {{joint("node 3"), joint("node 4"), joint("node 5")}, {joint("node 7"), joint("node 8"), joint("node 9")}}; }

// The walk at `samples` times over its cycle, as local poses.
std::vector<std::vector<JointTransform>> walkPoses(int samples) {
    const CharacterAsset& asset = cesiumMan();
    const Clip& clip = asset.clips[0];
    std::vector<std::vector<JointTransform>> poses;
    for (int i = 0; i < samples; ++i) {
        std::vector<JointTransform> pose(asset.skeleton.size());
        EXPECT_TRUE((SamplingJob{&clip, clip.start + clip.duration() * float(i) / float(samples), asset.skeleton.rest, pose}.run()));
        poses.push_back(std::move(pose));
    }
    return poses;
}

std::vector<glm::mat4> modelsOf(const std::vector<JointTransform>& pose) {
    std::vector<glm::mat4> models(pose.size());
    EXPECT_TRUE((LocalToModelJob{&cesiumMan().skeleton, pose, glm::mat4(1.0f), models}.run()));
    return models;
}

// A foot whose ankle is this close to its lowest is on the floor (the heel rolls a little).
constexpr float kContact = 0.01f;

struct PlantingFigures {
    int planted = 0;            // foot contacts checked
    float worstPlanted = 0.0f;  // largest |sole - ground| of a planted foot, planting on
    float worstUnplanted = 0.0f;  // the same figure without planting
    float largestDrop = 0.0f;   // how far the hip was lowered below the lift at most
    float worstTarget = 0.0f;   // largest distance of an ankle from its target height, planting on
};

// Runs the walk over `ground`. A foot is planted at a sample when the flat-floor walk has its
// ankle within kContact of the ankle's lowest height over the cycle (its height when the foot is
// flat on the floor: the sole's offset).
PlantingFigures plantWalk(const engine::Ground& ground) {
    const std::vector<Leg> legs = cesiumLegs();
    const auto poses = walkPoses(120);
    std::vector<float> sole(legs.size(), 1e30f);
    for (const auto& pose : poses) {
        const auto models = modelsOf(pose);
        for (std::size_t l = 0; l < legs.size(); ++l) sole[l] = std::min(sole[l], models[legs[l].ankle][3].y);
    }
    PlantingFigures figures;
    for (const auto& pose : poses) {
        const auto flat = modelsOf(pose);
        std::vector<JointTransform> planted(pose.size());
        std::vector<glm::mat4> models(pose.size());
        glm::mat4 root;
        EXPECT_TRUE((FootPlantingJob{&cesiumMan().skeleton, legs, &ground, glm::mat4(1.0f), pose, planted, models, &root}.run()));
        // The lift the job documents: the ground under the middle of the hips.
        const glm::vec3 hips = 0.5f * (glm::vec3(flat[legs[0].hip][3]) + glm::vec3(flat[legs[1].hip][3]));
        figures.largestDrop = std::max(figures.largestDrop, *ground.heightAt(hips.x, hips.z) - root[3].y);
        for (std::size_t l = 0; l < legs.size(); ++l) {
            const glm::vec3 animated(flat[legs[l].ankle][3]), solved(models[legs[l].ankle][3]);
            // Every foot, on the floor or swinging, keeps its clearance over the ground.
            figures.worstTarget = std::max(figures.worstTarget, std::abs(solved.y - animated.y - *ground.heightAt(animated.x, animated.z)));
            if (animated.y - sole[l] > kContact) continue;
            ++figures.planted;
            figures.worstPlanted = std::max(figures.worstPlanted, std::abs(solved.y - sole[l] - *ground.heightAt(solved.x, solved.z)));
            figures.worstUnplanted = std::max(figures.worstUnplanted, std::abs(animated.y - sole[l] - *ground.heightAt(animated.x, animated.z)));
            // Where the animation put it across the ground.
            EXPECT_LT(glm::length(glm::vec2(solved.x - animated.x, solved.z - animated.z)), 1e-4f);
        }
    }
    return figures;
}

std::shared_ptr<engine::Geometry> fractalTerrain() {
    return character_test::createCharacter(R"({"type": "terrain.fractal", "exponent": 6, "extent": 6, "H": 1.6, "d": 0.25, "seed": 7})");
}

}  // namespace

TEST(FootPlanting, PlantedFeetRestOnASlopedGround) {
    const SlopedGround ground(0.25f, -0.15f, 0.4f);
    const PlantingFigures figures = plantWalk(ground);
    EXPECT_GE(figures.planted, 10);
    EXPECT_LT(figures.worstPlanted, kContact + 1e-4f);  // the contact slack, plus the IK's error
    EXPECT_GT(figures.worstUnplanted, 0.3f);
    EXPECT_LT(figures.worstTarget, 1e-4f);
    std::printf("sloped: %d contacts, worst %.5f m planted, %.3f m unplanted, hip lowered %.3f m at most\n", figures.planted,
                figures.worstPlanted, figures.worstUnplanted, figures.largestDrop);
}

TEST(FootPlanting, TheHipIsLoweredWhenAFootCannotReach) {
    // Steep enough that a downhill foot cannot reach the ground from the hips' height over it.
    const SlopedGround ground(0.6f, 0.6f, 0.0f);
    const PlantingFigures figures = plantWalk(ground);
    EXPECT_LT(figures.worstPlanted, kContact + 1e-4f);
    EXPECT_GT(figures.largestDrop, 0.01f);
    EXPECT_LT(figures.worstTarget, 1e-4f);
    std::printf("steep: %d contacts, worst %.5f m planted, hip lowered %.3f m at most\n", figures.planted, figures.worstPlanted,
                figures.largestDrop);
}

TEST(FootPlanting, PlantedFeetRestOnAFractalTerrain) {
    const auto terrain = fractalTerrain();
    const engine::Ground* ground = engine::ground(*terrain);
    ASSERT_NE(ground, nullptr);
    const PlantingFigures figures = plantWalk(*ground);
    EXPECT_GE(figures.planted, 10);
    EXPECT_LT(figures.worstPlanted, kContact + 1e-4f);
    EXPECT_GT(figures.worstUnplanted, 0.02f);
    EXPECT_LT(figures.worstTarget, 1e-4f);
    std::printf("fractal: %d contacts, worst %.5f m planted, %.3f m unplanted\n", figures.planted, figures.worstPlanted,
                figures.worstUnplanted);
}

// The terrain's heightAt against the mesh the terrain draws: its vertices, and the midpoints of
// its triangles' edges (on the triangulated surface), and nothing outside the square.
TEST(FootPlanting, TerrainHeightsAreThoseOfItsMesh) {
    const auto terrain = fractalTerrain();
    const engine::Ground* ground = engine::ground(*terrain);
    ASSERT_NE(ground, nullptr);
    const std::shared_ptr<const engine::Shape> shape = terrain->evaluate(0.0);
    const engine::TriangleMesh* mesh = shape->triangles();
    ASSERT_NE(mesh, nullptr);
    for (const glm::vec3& p : mesh->positions) EXPECT_NEAR(*ground->heightAt(p.x, p.z), p.y, 1e-5f);
    for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
        const glm::vec3 a = mesh->positions[mesh->indices[3 * t]], b = mesh->positions[mesh->indices[3 * t + 1]];
        const glm::vec3 mid = 0.5f * (a + b);
        EXPECT_NEAR(*ground->heightAt(mid.x, mid.z), mid.y, 1e-5f) << "triangle " << t;
    }
    EXPECT_FALSE(ground->heightAt(3.01f, 0.0f).has_value());
    EXPECT_FALSE(ground->heightAt(0.0f, -3.01f).has_value());
}

TEST(FootPlanting, RefusesLegsThatAreNotChains) {
    const std::vector<JointTransform> pose = cesiumMan().skeleton.rest;
    std::vector<JointTransform> planted(pose.size());
    std::vector<glm::mat4> models(pose.size());
    const SlopedGround ground(0.0f, 0.0f, 0.0f);
    const std::vector<Leg> skipping{{joint("node 3"), joint("node 5"), joint("node 6")}}, pastTheEnd{{joint("node 3"), joint("node 4"), 500}};
    EXPECT_FALSE((FootPlantingJob{&cesiumMan().skeleton, skipping, &ground, glm::mat4(1.0f), pose, planted, models}.run()));
    EXPECT_FALSE((FootPlantingJob{&cesiumMan().skeleton, pastTheEnd, &ground, glm::mat4(1.0f), pose, planted, models}.run()));
    EXPECT_FALSE((FootPlantingJob{&cesiumMan().skeleton, cesiumLegs(), nullptr, glm::mat4(1.0f), pose, planted, models}.run()));
    EXPECT_TRUE((FootPlantingJob{&cesiumMan().skeleton, cesiumLegs(), &ground, glm::mat4(1.0f), pose, planted, models}.run()));
}

TEST(FootPlanting, SceneKeyErrorsNameTheKey) {
    const std::string man = std::string(R"({"type": "character", "file": ")") + ENGINE_SOURCE_DIR + R"(/scenes/characters/CesiumMan/CesiumMan.gltf", )";
    const auto errorOf = [&](const std::string& planting) {
        try {
            character_test::createCharacter(man + R"("foot_planting": )" + planting + "}");
        } catch (const engine::SceneError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string legs = R"("legs": [{"hip": "node 3", "knee": "node 4", "ankle": "node 5"}])";
    EXPECT_NE(errorOf(R"({"ground": {"type": "sphere"}, )" + legs + "}").find("geometry.foot_planting.ground: a geometry of type \"sphere\" is not a ground"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"ground": {"type": "terrain.fractal", "exponent": 3}, "legs": [{"hip": "node 3", "knee": "node 4", "ankle": "heel"}]})")
                  .find("legs[0].ankle: no joint \"heel\""),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"ground": {"type": "terrain.fractal", "exponent": 3}, "legs": [{"hip": "node 3", "knee": "node 5", "ankle": "node 6"}]})")
                  .find("the knee's parent joint is not the hip"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"ground": {"type": "terrain.fractal", "exponent": 3}})").find("foot_planting.legs"), std::string::npos);
    EXPECT_NE(errorOf(R"({"ground": {"type": "terrain.fractal", "exponent": 3, "hieght": 1}, )" + legs + "}").find("hieght"), std::string::npos);
    EXPECT_EQ(errorOf(R"({"ground": {"type": "terrain.fractal", "exponent": 3}, )" + legs + "}"), "no error");
}

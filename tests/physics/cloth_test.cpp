// The cloth on the plugin's own code: Provot's strain limit holds where plain springs stretch
// far more, draped sheets never enter a sphere or a CSG solid (by the solid's own inside
// test), states are the same bits on any thread count and round-trip through their bytes, and
// the shape keeps one topology with smooth normals and uvs.

#include "cloth.h"
#include "stepping.h"
#include "invalid_setting.h"

#include <csg/solid.h>

#include <engine/simulation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using physics_test::contextFor;
using physics_test::simulate;

using physics::ClothSettings;
using physics::ClothSimulation;
using physics::ClothState;

// A 10 x 10 sheet hanging from two corners in the xy plane, its springs soft enough to
// stretch several times the 2% limit under its weight.
ClothSettings hangingSheet() {
    ClothSettings s;
    s.resolution = {10, 10};
    s.size = {1.0f, 1.0f};
    s.plane = ClothSettings::Plane::XY;
    s.pinned = {{0, 9}, {9, 9}};
    s.mass = 0.3f;
    s.stretchStiffness = 50.0f;
    s.shearStiffness = 15.0f;
    s.bendStiffness = 1.0f;
    s.damping = 2.0f;
    s.substeps = 8;
    s.strainLimit = 0.02f;
    return s;
}

TEST(Cloth, StrainLimitingHoldsStructuralSpringsAtTheLimitWherePlainSpringsStretchFar) {
    const ClothSimulation limited(hangingSheet());
    ClothSettings plainSettings = hangingSheet();
    plainSettings.strainIterations = 0;
    const ClothSimulation plain(plainSettings);
    // 1.25 seconds: the sheet stretches, swings and settles (damping 2/s).
    const auto limitedState = simulate<ClothState>(limited, 75);
    const auto plainState = simulate<ClothState>(plain, 75);
    const float limitedStrain = limited.maxStructuralStrain(*limitedState);
    const float plainStrain = plain.maxStructuralStrain(*plainState);
    EXPECT_LE(limitedStrain, 0.02f + 1e-6f);  // float rounding of the lengths
    EXPECT_GT(limitedStrain, 0.01f);  // it hangs taut against the limit, not slack
    EXPECT_GT(plainStrain, 5.0f * 0.02f) << "the soft springs alone should stretch far past the limit";
    // Settled: nothing moves faster than a few centimetres per second.
    for (const glm::vec3& v : limitedState->velocities) ASSERT_LT(glm::length(v), 0.1f);
    std::printf("largest structural strain: %.4f limited to 2%%, %.4f without\n", limitedStrain, plainStrain);
}

// A 10 x 10 sheet dropped from 0.3 m above an obstacle `colliders`, checked after every step.
void expectNeverInside(const physics::Colliders& colliders, const std::function<bool(glm::vec3)>& inside,
                       const std::function<float(glm::vec3)>& clearance) {
    ClothSettings s;
    s.resolution = {10, 10};
    s.size = {1.6f, 1.6f};
    s.center = {0.05f, 0.8f, 0.0f};
    s.thickness = 0.01f;
    s.substeps = 10;
    s.colliders = colliders;
    const ClothSimulation cloth(s);
    auto state = cloth.initialState();
    float closest = 1e9f;
    for (int i = 0; i < 60; ++i) {
        cloth.step(*state, contextFor(cloth, i));
        const auto& positions = static_cast<const ClothState&>(*state).positions;
        for (std::size_t v = 0; v < positions.size(); ++v) {
            ASSERT_FALSE(inside(positions[v])) << "vertex " << v << " inside after step " << i;
            closest = std::min(closest, clearance(positions[v]));
        }
    }
    // It did land: some vertex rests against the obstacle, about a thickness away.
    EXPECT_LT(closest, 0.02f);
}

TEST(Cloth, ADrapeOverASphereNeverEntersIt) {
    physics::Colliders colliders;
    const glm::vec3 center(0.0f, 0.0f, 0.0f);
    const float radius = 0.5f;
    colliders.add(physics::SphereCollider{center, radius});
    expectNeverInside(
        colliders, [&](glm::vec3 p) { return glm::length(p - center) < radius; },
        [&](glm::vec3 p) { return glm::length(p - center) - radius; });
}

TEST(Cloth, ADrapeOverACsgSolidNeverEntersItByTheSolidsOwnTest) {
    // A box with a cylinder cut out of its top, the cylinder's axis along x: the sheet sags into the groove.
    auto solid = std::make_shared<csg::Solid>();
    const std::uint32_t box = solid->addLeaf(csg::Primitive::box({0.8, 0.6, 0.8}), csg::Affine{});
    const std::uint32_t groove = solid->addLeaf(
        csg::Primitive::cylinder(0.2, 1.0),
        csg::Affine::trs({0.0, 0.3, 0.0}, glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1)), glm::dvec3(1.0)));
    solid->finalize(solid->addOperation(csg::Operation::Difference, box, groove));
    physics::Colliders colliders;
    colliders.add(solid);
    expectNeverInside(
        colliders, [&](glm::vec3 p) { return solid->contains(glm::dvec3(p)); },
        [&](glm::vec3 p) { return float(solid->distanceBound(glm::dvec3(p))); });
}

TEST(Cloth, APlaneStopsTheSheetAtItsThickness) {
    ClothSettings s;
    s.resolution = {4, 4};
    s.center = {0.0f, 0.2f, 0.0f};
    s.thickness = 0.02f;
    s.colliders.add(physics::PlaneCollider{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    const ClothSimulation cloth(s);
    const auto state = simulate<ClothState>(cloth, 60);
    for (const glm::vec3& p : state->positions) EXPECT_NEAR(p.y, 0.02f, 1e-4f);
}

// 34 x 34 vertices: more than one chunk of work, so two threads do share it.
ClothSettings windySheet() {
    ClothSettings s = hangingSheet();
    s.resolution = {34, 34};
    s.pinned = {{0, 33}, {0, 0}};
    s.strainLimit = 0.1f;
    s.substeps = 12;
    s.wind = {3.0f, 0.0f, 1.0f};
    s.gust = 0.5f;
    s.colliders.add(physics::SphereCollider{{0.6f, -0.2f, 0.1f}, 0.3f});
    return s;
}

TEST(Cloth, StatesAreTheSameBitsOnOneAndTwoThreads) {
    const ClothSimulation cloth(windySheet());
    const auto one = simulate<ClothState>(cloth, 3, 1);
    const auto two = simulate<ClothState>(cloth, 3, 2);
    engine::StateWriter a, b;
    one->write(a);
    two->write(b);
    EXPECT_EQ(a.bytes(), b.bytes());
    // And the wind did move it, so the comparison is of something.
    EXPECT_NE(one->positions, static_cast<const ClothState&>(*cloth.initialState()).positions);
}

TEST(Cloth, StatesRoundTripThroughTheirBytesAndWrongSizesAreRefused) {
    const ClothSimulation cloth(hangingSheet());
    const auto state = simulate<ClothState>(cloth, 3);
    engine::StateWriter writer;
    state->write(writer);
    engine::StateReader reader(writer.bytes().data(), writer.bytes().size());
    const auto read = cloth.readState(reader);
    reader.expectEnd();
    engine::StateWriter again;
    read->write(again);
    EXPECT_EQ(again.bytes(), writer.bytes());

    ClothSettings smaller = hangingSheet();
    smaller.resolution = {9, 10};
    smaller.pinned = {{0, 9}};
    engine::StateReader wrong(writer.bytes().data(), writer.bytes().size());
    EXPECT_THROW(ClothSimulation(smaller).readState(wrong), engine::Error);
}

TEST(Cloth, TheShapeKeepsOneTopologyWithSmoothNormalsAndUvs) {
    ClothSettings s;
    s.resolution = {5, 4};
    const ClothSimulation cloth(s);
    auto state = cloth.initialState();
    const auto rest = cloth.shape(*state);
    cloth.step(*state, contextFor(cloth, 0));
    const auto moved = cloth.shape(*state);
    ASSERT_TRUE(rest->triangles() && moved->triangles());
    EXPECT_NE(rest->topologyId(), 0u);
    EXPECT_EQ(rest->topologyId(), moved->topologyId());
    const engine::TriangleMesh& mesh = *rest->triangles();
    EXPECT_EQ(mesh.positions.size(), 20u);
    EXPECT_EQ(mesh.triangleCount(), 2u * 4u * 3u);
    ASSERT_EQ(mesh.uvs.size(), 20u);
    EXPECT_EQ(mesh.uvs[cloth.vertexIndex(4, 3)], glm::vec2(1.0f, 1.0f));
    EXPECT_NO_THROW(engine::validateMesh(mesh, "cloth"));
    // At rest in the xz plane every triangle is counter-clockwise seen from above, and every normal is up.
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                        c = mesh.positions[mesh.indices[3 * t + 2]];
        EXPECT_GT(glm::cross(b - a, c - a).y, 0.0f);
    }
    for (const glm::vec3& n : mesh.normals) EXPECT_NEAR(glm::distance(n, glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
    for (const glm::vec3& n : moved->triangles()->normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

std::string settingError(const ClothSettings& settings) {
    try {
        ClothSimulation cloth(settings);
    } catch (const physics::InvalidSetting& e) {
        return e.key() + ": " + e.what();
    }
    return "no error";
}

TEST(Cloth, SettingsItCannotSimulateAreErrorsNamingTheKey) {
    ClothSettings s = hangingSheet();
    s.pinned = {{10, 0}};
    EXPECT_EQ(settingError(s).rfind("pinned: vertex [10, 0] is off the grid of 10 x 10", 0), 0u) << settingError(s);
    s = hangingSheet();
    s.mass = -1.0f;
    EXPECT_EQ(settingError(s).rfind("mass:", 0), 0u) << settingError(s);
    s = hangingSheet();
    s.size = {1.0f, 0.0f};
    EXPECT_EQ(settingError(s).rfind("size:", 0), 0u) << settingError(s);
    s = hangingSheet();
    s.resolution = {2, 100000};
    EXPECT_EQ(settingError(s).rfind("resolution:", 0), 0u) << settingError(s);
    s = hangingSheet();
    s.stretchStiffness = 1e6f;
    EXPECT_NE(settingError(s).find("substeps: time_step / substeps"), std::string::npos) << settingError(s);
    EXPECT_NE(settingError(s).find("stability bound"), std::string::npos);
    s = hangingSheet();
    s.integrator = physics::Integrator::ExplicitEuler;
    s.damping = 0.0f;
    EXPECT_NE(settingError(s).find("explicit_euler"), std::string::npos) << settingError(s);
    s.damping = 2.0f;
    s.substeps = 4000;
    EXPECT_EQ(settingError(s), "no error");
}

}  // namespace

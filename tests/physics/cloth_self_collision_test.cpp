// Cloth self-collision (Bridson, Fedkiw and Anderson's proximity repulsion) on the plugin's own
// code: a sheet that falls over onto the ground folds onto itself; with self-collision no vertex
// ends within half the thickness of a triangle it is not a corner of (a scan of every pair
// here), where without it the layers pass into each other; the states are the same bits on
// one and two threads; and a thickness the rest shape already violates is refused.

#include "cloth.h"
#include "invalid_setting.h"
#include "stepping.h"
#include "surface_colliders.h"

#include <gtest/gtest.h>

#include <cstring>

namespace {

using physics::ClothSettings;
using physics::ClothSimulation;
using physics::ClothState;

// A 0.6 m square sheet falling upright from half a metre above the ground onto it, where it
// crumples and folds over onto itself (a breeze breaks the symmetry).
ClothSettings fallingSheet(bool selfCollision) {
    ClothSettings s;
    s.resolution = {16, 16};
    s.size = {0.6f, 0.6f};
    s.plane = ClothSettings::Plane::XY;
    s.center = {0.0f, 0.8f, 0.0f};
    s.mass = 0.1f;
    s.damping = 0.5f;
    s.wind = {0.0f, 0.0f, 0.4f};
    s.substeps = 30;
    s.thickness = 0.01f;
    s.friction = 0.8f;
    s.colliders.add(physics::PlaneCollider{});
    s.selfCollision = selfCollision;
    return s;
}

// The smallest distance between a vertex and a triangle it is not a corner of, by a scan of
// every pair.
float closestPair(const ClothSimulation& cloth, const ClothState& state) {
    const auto shape = cloth.shape(state);
    const std::vector<std::uint32_t>& indices = shape->triangles()->indices;
    float closest = 1e9f;
    for (std::size_t i = 0; i < state.positions.size(); ++i)
        for (std::size_t t = 0; t < indices.size() / 3; ++t) {
            if (indices[3 * t] == i || indices[3 * t + 1] == i || indices[3 * t + 2] == i) continue;
            const glm::vec3 q = physics::nearestPointOnTriangle(state.positions[i], state.positions[indices[3 * t]],
                                                                state.positions[indices[3 * t + 1]], state.positions[indices[3 * t + 2]]);
            closest = std::min(closest, glm::distance(state.positions[i], q));
        }
    return closest;
}

TEST(ClothSelfCollision, AFoldedSheetKeepsItsLayersApartWhereWithoutItTheyPassIntoEachOther) {
    const ClothSimulation with(fallingSheet(true)), without(fallingSheet(false));
    const auto folded = physics_test::simulate<ClothState>(with, 60);
    const auto crossed = physics_test::simulate<ClothState>(without, 60);
    // It fell and crumpled into a heap low on the ground.
    float highest = 0.0f;
    for (const glm::vec3& p : folded->positions) highest = std::max(highest, p.y);
    EXPECT_LT(highest, 0.2f) << "the sheet should have fallen and crumpled";
    const float thickness = with.settings().thickness;
    const float apart = closestPair(with, *folded), together = closestPair(without, *crossed);
    EXPECT_GE(apart, 0.5f * thickness);
    EXPECT_LT(together, 0.2f * thickness) << "without self-collision the layers should meet";
}

TEST(ClothSelfCollision, StatesAreTheSameBitsOnOneAndTwoThreads) {
    const ClothSimulation cloth(fallingSheet(true));
    const auto one = physics_test::simulate<ClothState>(cloth, 20, 1);
    const auto two = physics_test::simulate<ClothState>(cloth, 20, 2);
    EXPECT_EQ(0, std::memcmp(one->positions.data(), two->positions.data(), one->positions.size() * sizeof(glm::vec3)));
    EXPECT_EQ(0, std::memcmp(one->velocities.data(), two->velocities.data(), one->velocities.size() * sizeof(glm::vec3)));
}

TEST(ClothSelfCollision, AThicknessTheRestShapeViolatesIsRefused) {
    ClothSettings s = fallingSheet(true);
    s.thickness = 0.03f;  // the grid's 0.04 m cells put a vertex 0.028 m from a diagonal
    try {
        const ClothSimulation cloth(s);
        ADD_FAILURE() << "a thickness above the rest shape's clearance should be refused";
    } catch (const physics::InvalidSetting& e) {
        EXPECT_EQ(e.key(), "thickness");
    }
}

}  // namespace

// The air on a cloth: a single triangle in an oblique wind feels the drag along its normal and
// the lift across the wind that the test computes from the flat plate's angle of attack, a
// third on each corner, for either winding of the triangle.

#include "cloth.h"
#include "stepping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

// One triangle of `mass` kg, at rest, no springs to speak of and no gravity, so that one
// symplectic Euler step of h gives every corner the velocity h * (force / 3) / (mass / 3).
physics::ClothSettings lonelyTriangle(bool flipped) {
    auto mesh = std::make_shared<physics::ClothMesh>();
    mesh->positions = {{0.0f, 0.0f, 0.0f}, {0.4f, 0.1f, 0.0f}, {0.1f, 0.2f, 0.5f}};
    mesh->triangles = {flipped ? glm::uvec3(0, 2, 1) : glm::uvec3(0, 1, 2)};
    physics::ClothSettings s;
    s.mesh = mesh;
    s.mass = 0.5f;
    s.stretchStiffness = 0.0f;
    s.bendStiffness = 0.0f;
    s.damping = 0.0f;
    s.gravity = glm::vec3(0.0f);
    s.wind = {3.0f, -1.0f, 2.0f};
    s.drag = 0.8f;
    s.lift = 1.5f;
    s.substeps = 1;
    s.strainIterations = 0;
    return s;
}

TEST(ClothAir, ATrianglesDragAndLiftAreTheFlatPlatesInTheWind) {
    for (bool flipped : {false, true}) {
        const physics::ClothSettings s = lonelyTriangle(flipped);
        const physics::ClothSimulation cloth(s);
        const auto state = physics_test::simulate<physics::ClothState>(cloth, 1);

        // The test's own figures, in double precision: normal, area, angle of attack.
        const glm::dvec3 a(s.mesh->positions[0]), b(s.mesh->positions[1]), c(s.mesh->positions[2]);
        const glm::dvec3 cross = glm::cross(b - a, c - a);
        const double area = 0.5 * glm::length(cross);
        const glm::dvec3 n = glm::normalize(cross), u(s.wind);
        const double speed = glm::length(u);
        const double sinAttack = std::abs(glm::dot(u, n)) / speed;  // the wind's angle to the plane
        const double cosAttack = std::sqrt(1.0 - sinAttack * sinAttack);
        // The side the wind pushes the plate to, and the lift's direction: across the wind,
        // in the plane of the wind and the normal, on that side.
        const glm::dvec3 pushed = glm::dot(u, n) > 0.0 ? n : -n;
        const glm::dvec3 across = glm::normalize(pushed - glm::dot(pushed, u) / (speed * speed) * u);
        const glm::dvec3 drag = s.drag * area * glm::dot(u, n) * n;
        const glm::dvec3 lift = s.lift * area * speed * sinAttack * cosAttack * across;
        const glm::dvec3 expected = drag + lift;
        ASSERT_GT(glm::length(lift), 0.2 * glm::length(drag)) << "the wind must be oblique enough for lift to show";

        const double h = cloth.timeStep();
        for (int corner = 0; corner < 3; ++corner) {
            const glm::dvec3 force = glm::dvec3(state->velocities[std::size_t(corner)]) * double(s.mass) / h;
            for (int axis = 0; axis < 3; ++axis)
                EXPECT_NEAR(force[axis], expected[axis], 1e-4 * glm::length(expected)) << "corner " << corner << " flipped " << flipped;
        }
        // The lift is at right angles to the wind.
        const glm::dvec3 force = glm::dvec3(state->velocities[0]) * double(s.mass) / h;
        EXPECT_NEAR(glm::dot(force - drag, u), 0.0, 1e-4 * glm::length(lift) * speed);
    }
}

TEST(ClothAir, NoLiftWithTheWindAlongTheNormalOrInThePlane) {
    physics::ClothSettings s = lonelyTriangle(false);
    s.drag = 0.0f;
    const glm::vec3 a = s.mesh->positions[0], b = s.mesh->positions[1], c = s.mesh->positions[2];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (const glm::vec3& wind : {2.0f * n, 2.0f * glm::normalize(b - a)}) {
        s.wind = wind;
        const physics::ClothSimulation cloth(s);
        const auto state = physics_test::simulate<physics::ClothState>(cloth, 1);
        EXPECT_LT(glm::length(state->velocities[0]), 1e-6f);
    }
}

}  // namespace

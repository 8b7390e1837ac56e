// The air particles are dragged through: curl-noise turbulence has no divergence (checked
// numerically, by central differences of the field, against the size of its derivatives) and
// is a function of its seed; the vortex turns at the speeds of a Rankine vortex; and a
// particle whose drag takes the air's velocity in one step moves with the air.

#include "air_flow.h"
#include "particles.h"
#include "stepping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using physics::CurlNoise;
using physics::Vortex;

TEST(CurlNoise, HasNoDivergenceWhereItsDerivativesAreLarge) {
    const CurlNoise noise(2.0f, 0.7f, 5);
    auto field = [&](const glm::vec3& p) { return glm::dvec3(noise.velocity(p)); };
    double largestDivergence = 0.0, typicalDerivative = 0.0, speed = 0.0;
    int samples = 0;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
            for (int k = 0; k < 10; ++k, ++samples) {
                // Off the lattice (0.7 m cells), where every term of the noise contributes.
                const glm::vec3 p = glm::vec3(float(i), float(j), float(k)) * 0.331f + glm::vec3(0.05f, -1.3f, 2.1f);
                glm::dmat3 d(0.0);
                for (int axis = 0; axis < 3; ++axis) {
                    glm::vec3 step(0.0f);
                    step[axis] = 1e-3f;
                    d[axis] = (field(p + step) - field(p - step)) / 2e-3;
                }
                const double divergence = d[0][0] + d[1][1] + d[2][2];
                largestDivergence = std::max(largestDivergence, std::abs(divergence));
                typicalDerivative += (std::abs(d[0][0]) + std::abs(d[1][1]) + std::abs(d[2][2])) / 3.0;
                speed += glm::length(field(p));
            }
    typicalDerivative /= samples;
    speed /= samples;
    // The field moves (about `speed` m/s) and varies (its derivatives are about speed / scale)...
    EXPECT_GT(speed, 0.5);
    EXPECT_GT(typicalDerivative, 0.5);
    // ... while the sum of the three diagonal terms cancels to what the differences' rounding
    // and truncation leave, well under a hundredth of one term.
    EXPECT_LT(largestDivergence, 1e-2 * typicalDerivative);
}

TEST(CurlNoise, TheDifferenceOfAPotentialWithoutCurlIsNotDivergenceFree) {
    // The check above can fail: the gradient of one potential component (not a curl) has a
    // divergence (its Laplacian) as large as its derivatives.
    const CurlNoise noise(1.0f, 0.7f, 5);
    auto gradient = [&](const glm::vec3& p) {
        glm::vec3 g;
        noise.potential(0, p, g);
        return glm::dvec3(g);
    };
    double largest = 0.0;
    for (int i = 0; i < 20; ++i) {
        const glm::vec3 p(0.13f * float(i), 0.4f, -0.2f + 0.07f * float(i));
        glm::dmat3 d(0.0);
        for (int axis = 0; axis < 3; ++axis) {
            glm::vec3 step(0.0f);
            step[axis] = 1e-3f;
            d[axis] = (gradient(p + step) - gradient(p - step)) / 2e-3;
        }
        largest = std::max(largest, std::abs(d[0][0] + d[1][1] + d[2][2]));
    }
    EXPECT_GT(largest, 1.0);
}

TEST(CurlNoise, IsAFunctionOfItsSeed) {
    const CurlNoise a(1.0f, 1.0f, 3), again(1.0f, 1.0f, 3), other(1.0f, 1.0f, 4);
    int differ = 0;
    for (int i = 0; i < 50; ++i) {
        const glm::vec3 p(0.37f * float(i), -0.21f * float(i), 0.5f);
        EXPECT_EQ(a.velocity(p), again.velocity(p));
        differ += a.velocity(p) != other.velocity(p);
    }
    EXPECT_EQ(differ, 50);
}

TEST(Vortex, TurnsLikeASolidWithinItsCoreAndFallsOffAsOneOverTheDistanceOutside) {
    const Vortex vortex{glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f), 3.0f, 0.5f};
    // Counter-clockwise seen from +y: at +x of the axis the air moves towards -z.
    const glm::vec3 inside = vortex.velocity(glm::vec3(1.25f, 7.0f, 0.0f));
    EXPECT_NEAR(inside.x, 0.0f, 1e-6f);
    EXPECT_NEAR(inside.y, 0.0f, 1e-6f);
    EXPECT_NEAR(inside.z, -3.0f * 0.25f / 0.5f, 1e-6f);
    const glm::vec3 outside = vortex.velocity(glm::vec3(1.0f, -2.0f, 2.0f));  // 2 m from the axis, at +z
    EXPECT_NEAR(outside.x, 3.0f * 0.5f / 2.0f, 1e-6f);
    EXPECT_NEAR(glm::length(outside), 0.75f, 1e-6f);
    EXPECT_EQ(vortex.velocity(glm::vec3(1.0f, 3.0f, 0.0f)), glm::vec3(0.0f));  // on the axis
}

TEST(AirFlow, AParticleWhoseDragTakesTheAirsVelocityInOneStepMovesWithTheAir) {
    physics::ParticleSettings s;
    s.position = {0.3f, 0.2f, -0.1f};
    s.speed = 0.0f;
    s.rate = 60.0f;
    s.maxParticles = 1;
    s.gravity = glm::vec3(0.0f);
    s.wind = {0.5f, 0.0f, 0.0f};
    s.vortex = {glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f), 2.0f, 1.0f};
    s.turbulence = CurlNoise(1.5f, 0.4f, 9);
    s.drag = float(1.0 / s.timeStep);  // drag * h = 1: v <- v + (air - v)
    const physics::ParticleSimulation particles(s);
    const auto state = physics_test::simulate<physics::ParticleState>(particles, 1);
    ASSERT_EQ(state->velocities.size(), 1u);
    const glm::vec3 air = s.wind + s.vortex.velocity(s.position) + s.turbulence.velocity(s.position);
    EXPECT_NEAR(state->velocities[0].x, air.x, 1e-5f);
    EXPECT_NEAR(state->velocities[0].y, air.y, 1e-5f);
    EXPECT_NEAR(state->velocities[0].z, air.z, 1e-5f);
    EXPECT_GT(glm::length(air - s.wind), 0.5f);  // the vortex and turbulence are there
}

}  // namespace

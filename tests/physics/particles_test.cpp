// The particle system on the plugin's own code: a particle under gravity alone follows the
// parabola within symplectic Euler's known error, contacts keep the share of speed that
// restitution and friction say, emission follows its rate, cone and disk, particles die at
// their lifetime, and states are the same bits on one and two threads.

#include "particles.h"
#include "stepping.h"

#include <engine/simulation.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using physics::ParticleSettings;
using physics::ParticleSimulation;
using physics::ParticleState;
using physics_test::simulate;

TEST(Particles, AParticleUnderGravityAloneFollowsTheParabolaWithinSymplecticEulersError) {
    ParticleSettings s;
    s.position = {0.0f, 1.0f, 0.0f};
    s.direction = {1.0f, 1.0f, 0.0f};
    s.speed = 5.0f;
    s.spread = 0.0f;
    s.rate = 60.0f;  // one particle in the first step of 1/60 s...
    s.maxParticles = 1;  // ... and no more
    s.lifetime = 100.0f;
    const ParticleSimulation particles(s);
    const int n = 90;
    const auto state = simulate<ParticleState>(particles, n);
    ASSERT_EQ(state->positions.size(), 1u);
    // Born at the start of the first step: n steps old.
    const float h = float(s.timeStep), t = h * float(n);
    const glm::vec3 v0 = s.speed * glm::normalize(s.direction);
    const glm::vec3 exact = s.position + v0 * t + 0.5f * s.gravity * t * t;
    // Symplectic Euler under a constant acceleration lands (1/2) g h t beyond the parabola.
    const glm::vec3 expected = exact + 0.5f * s.gravity * h * t;
    EXPECT_NEAR(state->positions[0].x, expected.x, 1e-4f);
    EXPECT_NEAR(state->positions[0].y, expected.y, 1e-4f);
    EXPECT_GT(std::abs(state->positions[0].y - exact.y), 0.05f);  // the error is there, and known
    EXPECT_NEAR(state->velocities[0].y, v0.y + s.gravity.y * t, 1e-4f);
}

TEST(Particles, AContactKeepsRestitutionOfTheNormalSpeedAndFrictionTakesTangentialSpeed) {
    physics::Colliders colliders;
    colliders.add(physics::PlaneCollider{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    const physics::ContactResponse response{0.5f, 0.2f};
    glm::vec3 position(0.0f, -0.01f, 0.0f), velocity(3.0f, -2.0f, 0.0f);
    colliders.resolve(position, velocity, glm::vec3(0.0f, 0.1f, 0.0f), 0.02f, response);
    EXPECT_FLOAT_EQ(position.y, 0.02f);
    EXPECT_FLOAT_EQ(velocity.y, 1.0f);                          // 0.5 of 2 m/s, reversed
    EXPECT_FLOAT_EQ(velocity.x, 3.0f - 0.2f * (1.5f * 2.0f));  // Coulomb: mu times the normal speed change
    // Friction never reverses the sliding.
    glm::vec3 slow(0.1f, -2.0f, 0.0f);
    position = glm::vec3(0.0f);
    colliders.resolve(position, slow, glm::vec3(0.0f, 0.1f, 0.0f), 0.01f, response);
    EXPECT_FLOAT_EQ(slow.x, 0.0f);
}

TEST(Particles, ABouncingParticleRisesToRestitutionSquaredOfItsDrop) {
    ParticleSettings s;
    s.position = {0.0f, 2.0f, 0.0f};
    s.speed = 0.0f;
    s.maxParticles = 1;
    s.lifetime = 100.0f;
    s.radius = 0.01f;
    s.timeStep = 1.0 / 600.0;
    s.rate = 600.0f;
    s.response = {0.6f, 0.0f};
    s.colliders.add(physics::PlaneCollider{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    const ParticleSimulation particles(s);
    auto state = particles.initialState();
    engine::StepContext context;
    context.timeStep = s.timeStep;
    context.threads = 1;
    float highestAfterBounce = 0.0f;
    bool bounced = false;
    for (int i = 0; i < 1800; ++i) {
        context.stepIndex = i;
        particles.step(*state, context);
        const auto& p = static_cast<const ParticleState&>(*state);
        bounced = bounced || p.velocities[0].y > 0.0f;
        if (bounced && p.velocities[0].y > 0.0f) highestAfterBounce = std::max(highestAfterBounce, p.positions[0].y);
        if (bounced && p.velocities[0].y < 0.0f) break;
        ASSERT_GE(p.positions[0].y, s.radius - 1e-6f);
    }
    ASSERT_TRUE(bounced);
    const float drop = 2.0f - s.radius;
    EXPECT_NEAR(highestAfterBounce - s.radius, 0.36f * drop, 0.02f * drop);
}

TEST(Particles, EmissionFollowsItsRateConeAndDiskAndParticlesDieAtTheirLifetime) {
    ParticleSettings s;
    s.emitter = ParticleSettings::Emitter::Disk;
    s.position = {1.0f, 0.0f, 0.0f};
    s.direction = {0.0f, 0.0f, 2.0f};
    s.emitterRadius = 0.3f;
    s.rate = 150.0f;
    s.spread = 20.0f;
    s.speed = 1.0f;
    s.speedJitter = 0.5f;
    s.lifetime = 0.51f;  // between steps, so that no rounding of the ages decides
    s.gravity = glm::vec3(0.0f);
    const ParticleSimulation particles(s);
    const int n = 60;  // one second
    const auto state = simulate<ParticleState>(particles, n);
    // Alive: those born in the last 30 steps (younger than 0.51 s), 2.5 per step.
    EXPECT_EQ(state->positions.size(), particles.bornBefore(n) - particles.bornBefore(n - 30));
    EXPECT_EQ(particles.bornBefore(n), 150u);
    const float cosSpread = std::cos(glm::radians(20.0f));
    for (std::size_t i = 0; i < state->positions.size(); ++i) {
        const glm::vec3 v = state->velocities[i];
        EXPECT_GE(glm::length(v), 0.5f - 1e-5f);
        EXPECT_LE(glm::length(v), 1.5f + 1e-5f);
        EXPECT_GE(v.z / glm::length(v), cosSpread - 1e-5f);
        // Back to where it was born: on the disk around the emitter, in the plane z = 0.
        const glm::vec3 birth = state->positions[i] - state->ages[i] * v;
        EXPECT_NEAR(birth.z, 0.0f, 1e-4f);
        EXPECT_LE(glm::length(glm::vec2(birth.x - 1.0f, birth.y)), 0.3f + 1e-4f);
        EXPECT_LT(state->ages[i], 0.51f);
    }
}

TEST(Particles, StatesAreTheSameBitsOnOneAndTwoThreadsAndRoundTrip) {
    ParticleSettings s;
    s.rate = 60000.0f;  // 1000 a step: several chunks of work after a few steps
    s.spread = 60.0f;
    s.speedJitter = 0.3f;
    s.lifetimeJitter = 0.5f;
    s.attractor = {0.0f, 1.0f, 0.0f};
    s.attraction = 2.0f;
    s.wind = {1.0f, 0.0f, 0.0f};
    s.drag = 0.5f;
    s.colliders.add(physics::SphereCollider{{0.3f, 0.8f, 0.0f}, 0.25f});
    s.colliders.add(physics::PlaneCollider{glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    const ParticleSimulation particles(s);
    const auto one = simulate<ParticleState>(particles, 8, 1);
    const auto two = simulate<ParticleState>(particles, 8, 2);
    ASSERT_EQ(one->positions.size(), 8000u);
    engine::StateWriter a, b;
    one->write(a);
    two->write(b);
    EXPECT_EQ(a.bytes(), b.bytes());
    engine::StateReader reader(a.bytes().data(), a.bytes().size());
    const auto read = particles.readState(reader);
    reader.expectEnd();
    engine::StateWriter again;
    read->write(again);
    EXPECT_EQ(again.bytes(), a.bytes());
    // The shape: a sphere per particle.
    const auto shape = particles.shape(*one);
    EXPECT_EQ(shape->primitiveCount(), 8000u);
    EXPECT_EQ(shape->triangles(), nullptr);
}

}  // namespace

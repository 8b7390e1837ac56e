// The mass-spring integrators against what theory says of them: a free mass under gravity
// lands off the closed-form parabola by exactly the integrator's known first-order error, an
// undamped oscillator's energy stays bounded with symplectic Euler and grows with explicit
// Euler, and the stability bound is one the true frequency respects.

#include "invalid_setting.h"
#include "mass_spring.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using physics::Integrator;
using physics::MassSpringSystem;

engine::StepContext serialContext() {
    engine::StepContext context;
    context.threads = 1;
    return context;
}

// n steps of length h of one mass under gravity alone from x0 with velocity v0.
glm::vec3 fallingMass(Integrator integrator, glm::vec3 x0, glm::vec3 v0, glm::vec3 g, float h, int n) {
    const MassSpringSystem system({2.0f}, {}, {false});
    std::vector<glm::vec3> x{x0}, v{v0};
    const std::vector<glm::vec3> forces{2.0f * g};
    const engine::StepContext context = serialContext();
    for (int i = 0; i < n; ++i) system.advance(integrator, x, v, forces, 0.0f, h, context);
    return x[0];
}

TEST(MassSpringIntegrators, AFallingMassMissesTheParabolaByTheIntegratorsKnownError) {
    const glm::vec3 x0(0.0f, 10.0f, 0.0f), v0(3.0f, 4.0f, 0.0f), g(0.0f, -9.81f, 0.0f);
    const float h = 1.0f / 240.0f;
    const int n = 240;
    const float t = h * float(n);
    const glm::vec3 exact = x0 + v0 * t + 0.5f * g * t * t;
    // With constant acceleration, symplectic Euler's x_n = x0 + v0 t + g h^2 n (n + 1) / 2
    // lies (1/2) g h t beyond the parabola; explicit Euler's, with n (n - 1), as far short of it.
    const glm::vec3 drift = 0.5f * g * h * t;
    const glm::vec3 symplectic = fallingMass(Integrator::SymplecticEuler, x0, v0, g, h, n);
    const glm::vec3 explicitEuler = fallingMass(Integrator::ExplicitEuler, x0, v0, g, h, n);
    EXPECT_NEAR(symplectic.y, exact.y + drift.y, 1e-4f);
    EXPECT_NEAR(explicitEuler.y, exact.y - drift.y, 1e-4f);
    // Horizontally there is no acceleration: both are exact up to rounding.
    EXPECT_NEAR(symplectic.x, exact.x, 1e-4f);
    EXPECT_NEAR(explicitEuler.x, exact.x, 1e-4f);
    // The error is first order: half the step, half the error.
    const glm::vec3 finer = fallingMass(Integrator::SymplecticEuler, x0, v0, g, h / 2.0f, 2 * n);
    EXPECT_NEAR(finer.y - exact.y, 0.5f * drift.y, 1e-4f);
}

// A mass on a spring to a pinned anchor, released stretched: the energy (kinetic plus
// spring) of every step, relative to the first.
struct EnergyRange {
    double lowest = 1.0, highest = 1.0, last = 1.0;
};

EnergyRange oscillatorEnergy(Integrator integrator, double stepTimesOmega, int steps) {
    const float mass = 0.5f, stiffness = 200.0f, rest = 1.0f;
    const MassSpringSystem system({1.0f, mass}, {{0, 1, rest, stiffness}}, {true, false});
    const float omega = std::sqrt(stiffness / mass);
    const float h = float(stepTimesOmega) / omega;
    std::vector<glm::vec3> x{glm::vec3(0.0f), glm::vec3(rest + 0.1f, 0.0f, 0.0f)}, v(2, glm::vec3(0.0f)), forces;
    const engine::StepContext context = serialContext();
    const double initial = system.potentialEnergy(x);
    EnergyRange range;
    for (int i = 0; i < steps; ++i) {
        system.springForces(x, forces, context);
        system.advance(integrator, x, v, forces, 0.0f, h, context);
        range.last = (system.kineticEnergy(v) + system.potentialEnergy(x)) / initial;
        range.lowest = std::min(range.lowest, range.last);
        range.highest = std::max(range.highest, range.last);
    }
    return range;
}

TEST(MassSpringIntegrators, SymplecticEulerKeepsAnOscillatorsEnergyBoundedAndExplicitEulerGrowsIt) {
    // h omega = 0.01 over 10,000 steps (16 periods). Symplectic Euler conserves a modified
    // energy within O(h omega) of the true one; explicit Euler multiplies the energy by
    // 1 + (h omega)^2 every step: e^1 over the run.
    const EnergyRange symplectic = oscillatorEnergy(Integrator::SymplecticEuler, 0.01, 10000);
    EXPECT_GT(symplectic.lowest, 0.99);
    EXPECT_LT(symplectic.highest, 1.01);
    const EnergyRange explicitEuler = oscillatorEnergy(Integrator::ExplicitEuler, 0.01, 10000);
    EXPECT_NEAR(explicitEuler.last, std::exp(1.0), 0.05);
}

TEST(MassSpringIntegrators, TheStabilityBoundIsOneTheTrueFrequencyRespects) {
    const MassSpringSystem system({1.0f, 0.5f}, {{0, 1, 1.0f, 200.0f}}, {true, false});
    const double omega = std::sqrt(200.0 / 0.5);
    // Gershgorin bounds omega_max^2 by 2 k / m, so the bound is below the true 2 / omega...
    EXPECT_LE(system.stableStep(Integrator::SymplecticEuler, 0.0), 2.0 / omega);
    EXPECT_NEAR(system.stableStep(Integrator::SymplecticEuler, 0.0), 2.0 / (omega * std::sqrt(2.0)), 1e-9);
    EXPECT_NEAR(system.stableStep(Integrator::ExplicitEuler, 3.0), 3.0 / (2.0 * omega * omega), 1e-9);
    // ... and the true limit is real: below 2 / omega the energy stays bounded (swinging by a
    // factor of about (2 + h omega) / (2 - h omega)), above it grows without end.
    EXPECT_LT(oscillatorEnergy(Integrator::SymplecticEuler, 1.9, 40).highest, 1e2);
    EXPECT_GT(oscillatorEnergy(Integrator::SymplecticEuler, 2.1, 40).highest, 1e6);
}

TEST(MassSpringIntegrators, DampingOnlyTakesEnergy) {
    const float mass = 0.5f;
    const MassSpringSystem system({1.0f, mass}, {{0, 1, 1.0f, 200.0f}}, {true, false});
    std::vector<glm::vec3> x{glm::vec3(0.0f), glm::vec3(1.1f, 0.0f, 0.0f)}, v(2, glm::vec3(0.0f)), forces;
    const engine::StepContext context = serialContext();
    double previous = system.potentialEnergy(x);
    for (int i = 0; i < 2000; ++i) {
        system.springForces(x, forces, context);
        system.advance(Integrator::SymplecticEuler, x, v, forces, 2.0f, 1e-3f, context);
        // Symplectic Euler's energy wobbles by O(h omega) within a period, so compare periods apart.
        if (i % 500 == 499) {
            const double energy = system.kineticEnergy(v) + system.potentialEnergy(x);
            EXPECT_LT(energy, 0.5 * previous) << "step " << i;
            previous = energy;
        }
    }
}

std::string settingErrorKey(std::vector<float> masses, std::vector<physics::Spring> springs) {
    try {
        MassSpringSystem(std::move(masses), std::move(springs), {});
    } catch (const physics::InvalidSetting& e) {
        return e.key() + ": " + e.what();
    }
    return "no error";
}

TEST(MassSpringSystem, RefusesBadMassesAndSpringsNamingTheKey) {
    EXPECT_EQ(settingErrorKey({1.0f, -0.5f}, {}).rfind("mass: vertex 1 has mass -0.5", 0), 0u) << settingErrorKey({1.0f, -0.5f}, {});
    EXPECT_EQ(settingErrorKey({1.0f, 0.0f}, {}).rfind("mass:", 0), 0u);
    EXPECT_EQ(settingErrorKey({1.0f, 1.0f}, {{0, 1, 0.0f, 10.0f}}).rfind("springs: spring 0 (0-1) has rest length 0", 0), 0u)
        << settingErrorKey({1.0f, 1.0f}, {{0, 1, 0.0f, 10.0f}});
    EXPECT_EQ(settingErrorKey({1.0f, 1.0f}, {{0, 2, 1.0f, 10.0f}}).rfind("springs:", 0), 0u);
    EXPECT_EQ(settingErrorKey({1.0f, 1.0f}, {{1, 1, 1.0f, 10.0f}}).rfind("springs:", 0), 0u);
    EXPECT_EQ(settingErrorKey({1.0f, 1.0f}, {{0, 1, 1.0f, -1.0f}}).rfind("springs:", 0), 0u);
    EXPECT_EQ(settingErrorKey({1.0f, 1.0f}, {{0, 1, 1.0f, 10.0f}}), "no error");
}

}  // namespace

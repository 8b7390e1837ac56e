// Implicit Euler (Baraff and Witkin) on the plugin's own code: its conjugate gradients reach
// their tolerance on the linear system, which the test assembles itself from the springs'
// exact Jacobian (itself checked against finite differences of the force code); a hanging
// chain settles where the closed-form statics put it, at a step seven times the symplectic
// bound, where symplectic Euler blows up; a cloth stepped once per frame stays bounded and
// settles where the cloth refuses symplectic Euler; and the bits do not depend on threads.

#include "cloth.h"
#include "implicit_euler.h"
#include "invalid_setting.h"
#include "mass_spring.h"
#include "stepping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace {

using physics::ConjugateGradientSettings;
using physics::ImplicitEulerSolver;
using physics::Integrator;
using physics::MassSpringSystem;
using physics::Spring;

engine::StepContext oneThread() {
    engine::StepContext context;
    context.threads = 1;
    return context;
}

// A 4 x 4 net of unequal masses, one corner pinned, every spring (grid edges and diagonals)
// stretched by at least 20%, the vertices moving.
struct StretchedNet {
    std::vector<float> masses;
    std::vector<Spring> springs;
    std::vector<bool> pinned;
    std::vector<glm::vec3> positions, velocities;

    StretchedNet() {
        constexpr int n = 4;
        for (int row = 0; row < n; ++row)
            for (int column = 0; column < n; ++column) {
                const float i = float(row * n + column);
                positions.emplace_back(1.4f * float(column) + 0.05f * std::sin(3.0f * i), 0.1f * std::cos(2.0f * i),
                                       1.4f * float(row) + 0.05f * std::sin(5.0f * i));
                velocities.emplace_back(std::sin(i), std::cos(1.7f * i), 0.5f * std::sin(0.3f * i));
                masses.push_back(0.01f * (1.0f + 0.1f * i));
                pinned.push_back(i == 0.0f);
            }
        auto join = [&](int a, int b, float rest, float stiffness) {
            springs.push_back({std::uint32_t(a), std::uint32_t(b), rest, stiffness});
        };
        for (int row = 0; row < n; ++row)
            for (int column = 0; column < n; ++column) {
                const int i = row * n + column;
                if (column + 1 < n) join(i, i + 1, 1.0f, 40.0f);
                if (row + 1 < n) join(i, i + n, 1.0f, 40.0f);
                if (column + 1 < n && row + 1 < n) join(i, i + n + 1, 1.4f, 10.0f);
            }
    }
};

// df_a/dx_b of a Hooke spring from a to b, written out from f_a = k (l - L) (x_b - x_a) / l.
glm::dmat3 exactSpringJacobian(const glm::dvec3& xa, const glm::dvec3& xb, double rest, double k) {
    const glm::dvec3 d = xb - xa;
    const double l = glm::length(d);
    glm::dmat3 jacobian;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            jacobian[c][r] = k * ((1.0 - rest / l) * (r == c ? 1.0 : 0.0) + rest / l * d[r] * d[c] / (l * l));
    return jacobian;
}

TEST(ImplicitEuler, ConjugateGradientsReachTheirToleranceOnTheSystemTheTestAssembles) {
    StretchedNet net;
    const MassSpringSystem system(net.masses, net.springs, net.pinned);
    const std::size_t n = system.size();
    const float h = 0.05f, damping = 0.5f;
    const glm::vec3 gravity(0.0f, -9.81f, 0.0f);

    // The dense Jacobian J (3n x 3n), column-major blocks, from the closed form.
    std::vector<double> jacobian(9 * n * n, 0.0);
    auto entry = [&](std::size_t row, std::size_t column) -> double& { return jacobian[row * 3 * n + column]; };
    for (const Spring& spring : net.springs) {
        const glm::dvec3 xa(net.positions[spring.a]), xb(net.positions[spring.b]);
        ASSERT_GT(glm::length(xb - xa), 1.15 * spring.restLength) << "the clamp of compressed springs must not act here";
        const glm::dmat3 k = exactSpringJacobian(xa, xb, spring.restLength, spring.stiffness);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                entry(3 * spring.a + r, 3 * spring.b + c) += k[c][r];
                entry(3 * spring.b + r, 3 * spring.a + c) += k[c][r];
                entry(3 * spring.a + r, 3 * spring.a + c) -= k[c][r];
                entry(3 * spring.b + r, 3 * spring.b + c) -= k[c][r];
            }
    }
    // The closed form against central differences of the force code itself.
    const engine::StepContext context = oneThread();
    for (std::size_t column = 0; column < 3 * n; ++column) {
        const float eps = 1e-3f;
        std::vector<glm::vec3> plus = net.positions, minus = net.positions, fPlus, fMinus;
        plus[column / 3][int(column % 3)] += eps;
        minus[column / 3][int(column % 3)] -= eps;
        system.springForces(plus, fPlus, context);
        system.springForces(minus, fMinus, context);
        for (std::size_t row = 0; row < 3 * n; ++row) {
            const double difference = (double(fPlus[row / 3][int(row % 3)]) - double(fMinus[row / 3][int(row % 3)])) / (2.0 * eps);
            ASSERT_NEAR(difference, entry(row, column), 0.02 + 1e-3 * std::abs(entry(row, column))) << row << ", " << column;
        }
    }

    std::vector<glm::vec3> forces;
    system.springForces(net.positions, forces, context);
    for (std::size_t i = 0; i < n; ++i) forces[i] += system.mass(i) * gravity;
    // b = h (f0 - c M v0 + h J v0) and A = (1 + h c) M - h^2 J over the free components.
    std::vector<double> b(3 * n, 0.0);
    for (std::size_t row = 0; row < 3 * n; ++row) {
        double jv = 0.0;
        for (std::size_t column = 0; column < 3 * n; ++column) jv += entry(row, column) * net.velocities[column / 3][int(column % 3)];
        const double v = net.velocities[row / 3][int(row % 3)];
        b[row] = h * (forces[row / 3][int(row % 3)] - damping * system.mass(row / 3) * v + h * jv);
    }

    for (double tolerance : {1e-2, 1e-8}) {
        ImplicitEulerSolver solver;
        std::vector<glm::vec3> positions = net.positions, velocities = net.velocities;
        const physics::ConjugateGradientReport report =
            solver.step(system, positions, velocities, forces, damping, h, ConjugateGradientSettings{tolerance, 1000}, context);
        const std::vector<glm::dvec3>& dv = solver.velocityChange();
        double residual2 = 0.0, rhs2 = 0.0;
        for (std::size_t row = 0; row < 3 * n; ++row) {
            if (system.pinned(row / 3)) continue;
            double av = (1.0 + h * damping) * system.mass(row / 3) * dv[row / 3][int(row % 3)];
            for (std::size_t column = 0; column < 3 * n; ++column)
                if (!system.pinned(column / 3)) av -= double(h) * h * entry(row, column) * dv[column / 3][int(column % 3)];
            residual2 += (av - b[row]) * (av - b[row]);
            rhs2 += b[row] * b[row];
        }
        const double relative = std::sqrt(residual2 / rhs2);
        EXPECT_LE(relative, tolerance * 1.001 + 1e-12) << "iterations " << report.iterations;
        EXPECT_LE(report.relativeResidual, tolerance);
        EXPECT_NEAR(report.relativeResidual, relative, 1e-3 * tolerance + 1e-12) << "its own residual is the true one";
        EXPECT_GT(report.iterations, 0);
        EXPECT_LT(report.iterations, 1000);
        // The pinned vertex stays, the others move by h (v0 + dv).
        EXPECT_EQ(positions[0], net.positions[0]);
        EXPECT_EQ(velocities[0], glm::vec3(0.0f));
        EXPECT_EQ(dv[0], glm::dvec3(0.0));
        for (std::size_t i = 1; i < n; ++i) {
            EXPECT_NEAR(velocities[i].x, net.velocities[i].x + dv[i].x, 1e-5);
            EXPECT_NEAR(positions[i].y, net.positions[i].y + h * velocities[i].y, 1e-5);
        }
        if (tolerance == 1e-2) {
            EXPECT_LT(report.iterations, 40) << "a loose tolerance should stop early";
        }
    }
}

// A vertical chain of `count` masses below a pinned top vertex, spaced at its rest length.
struct Chain {
    static constexpr int kCount = 10;  // free masses
    static constexpr float kRest = 0.1f, kStiffness = 500.0f, kMass = 0.01f, kGravity = 9.81f;
    MassSpringSystem system;
    std::vector<glm::vec3> positions, velocities;

    Chain() : system(masses(), springs(), pins()) {
        for (int i = 0; i <= kCount; ++i) positions.emplace_back(0.0f, -kRest * float(i), 0.0f);
        velocities.assign(positions.size(), glm::vec3(0.0f));
    }
    static std::vector<float> masses() { return std::vector<float>(kCount + 1, kMass); }
    static std::vector<Spring> springs() {
        std::vector<Spring> springs;
        for (int i = 0; i < kCount; ++i) springs.push_back({std::uint32_t(i), std::uint32_t(i + 1), kRest, kStiffness});
        return springs;
    }
    static std::vector<bool> pins() {
        std::vector<bool> pinned(kCount + 1, false);
        pinned[0] = true;
        return pinned;
    }
    std::vector<glm::vec3> forces(const engine::StepContext& context) const {
        std::vector<glm::vec3> f;
        system.springForces(positions, f, context);
        for (glm::vec3& force : f) force.y -= kMass * kGravity;
        return f;
    }
};

TEST(ImplicitEuler, AHangingChainSettlesToTheClosedFormStaticsAtAStepFarPastTheExplicitBound) {
    const engine::StepContext context = oneThread();
    const float h = 1.0f / 30.0f, damping = 1.0f;
    Chain chain;
    const double bound = chain.system.stableStep(Integrator::SymplecticEuler, damping);
    ASSERT_GT(h, 5.0 * bound) << "the step must be far past symplectic Euler's bound";

    // Symplectic Euler at that step: the energy explodes.
    Chain explicitChain;
    for (int i = 0; i < 200; ++i)
        explicitChain.system.advance(Integrator::SymplecticEuler, explicitChain.positions, explicitChain.velocities,
                                     explicitChain.forces(context), damping, h, context);
    const double blownUp = explicitChain.system.kineticEnergy(explicitChain.velocities);
    EXPECT_TRUE(!std::isfinite(blownUp) || blownUp > 1e6) << "kinetic energy " << blownUp;

    // Implicit Euler: 20 seconds.
    ImplicitEulerSolver solver;
    const ConjugateGradientSettings cg{1e-7, 500};
    for (int i = 0; i < 600; ++i) {
        const auto report = solver.step(chain.system, chain.positions, chain.velocities, chain.forces(context), damping, h, cg, context);
        ASSERT_LE(report.relativeResidual, cg.tolerance);
    }
    // Spring s (joining masses s - 1 and s) carries the weight of the kCount - s + 1 masses below
    // it, so it is longer than its rest length by that weight over the stiffness.
    double y = 0.0;
    for (int s = 1; s <= Chain::kCount; ++s) {
        y -= Chain::kRest + (Chain::kCount - s + 1) * double(Chain::kMass) * Chain::kGravity / Chain::kStiffness;
        EXPECT_NEAR(chain.positions[std::size_t(s)].y, y, 2e-6) << "mass " << s;
        EXPECT_LT(glm::length(chain.velocities[std::size_t(s)]), 1e-4f);
    }
    EXPECT_EQ(chain.positions[0], glm::vec3(0.0f));
}

// A 24 x 24 sheet of the plugin's default springs and mass hanging from two corners.
physics::ClothSettings hangingSheet(Integrator integrator) {
    physics::ClothSettings s;
    s.resolution = {24, 24};
    s.plane = physics::ClothSettings::Plane::XY;
    s.pinned = {{0, 23}, {23, 23}};
    s.integrator = integrator;
    s.substeps = 1;
    s.strainIterations = 0;  // the integrator alone
    return s;
}

TEST(ImplicitEuler, AClothSteppedOncePerFrameStaysBoundedAndSettlesWhereSymplecticEulerIsRefused) {
    try {
        physics::ClothSimulation refused(hangingSheet(Integrator::SymplecticEuler));
        ADD_FAILURE() << "symplectic Euler at one substep per frame should be refused";
    } catch (const physics::InvalidSetting& e) {
        EXPECT_EQ(e.key(), "substeps");
    }
    const physics::ClothSimulation cloth(hangingSheet(Integrator::ImplicitEuler));
    const double bound = cloth.system().stableStep(Integrator::SymplecticEuler, cloth.settings().damping);
    ASSERT_GT(cloth.timeStep(), 10.0 * bound);

    std::unique_ptr<engine::SimulationState> state = cloth.initialState();
    auto& cs = static_cast<physics::ClothState&>(*state);
    double largestEnergy = 0.0, energy = 0.0;
    for (int step = 0; step < 300; ++step) {  // 5 seconds
        cloth.step(*state, physics_test::contextFor(cloth, step));
        energy = cloth.system().kineticEnergy(cs.velocities);
        largestEnergy = std::max(largestEnergy, energy);
        for (const glm::vec3& p : cs.positions) ASSERT_LT(glm::length(p), 2.0f) << "step " << step;
    }
    EXPECT_GT(largestEnergy, 1e-3) << "the sheet should fall and swing";
    EXPECT_LT(energy, 1e-3 * largestEnergy) << "and settle";
    // It hangs: the free bottom corners sag below their rest height, the pins stay.
    EXPECT_LT(cs.positions[0].y, -0.505f);
    EXPECT_EQ(cs.positions[cloth.vertexIndex(0, 23)], glm::vec3(-0.5f, 0.5f, 0.0f));
}

TEST(ImplicitEuler, StatesAreTheSameBitsOnOneAndTwoThreads) {
    physics::ClothSettings s = hangingSheet(Integrator::ImplicitEuler);
    s.resolution = {66, 66};  // 4356 vertices: two chunks of the solver's loops and dot products
    s.pinned = {{0, 65}, {65, 65}};
    s.wind = {0.0f, 0.0f, 3.0f};
    s.gust = 0.5f;
    const physics::ClothSimulation cloth(s);
    const auto one = physics_test::simulate<physics::ClothState>(cloth, 3, 1);
    const auto two = physics_test::simulate<physics::ClothState>(cloth, 3, 2);
    ASSERT_EQ(one->positions.size(), two->positions.size());
    EXPECT_EQ(0, std::memcmp(one->positions.data(), two->positions.data(), one->positions.size() * sizeof(glm::vec3)));
    EXPECT_EQ(0, std::memcmp(one->velocities.data(), two->velocities.data(), one->velocities.size() * sizeof(glm::vec3)));
}

}  // namespace

#pragma once

// Implicit (backward) Euler for a mass-spring system, linearised as in Baraff and Witkin 1998
// ("Large steps in cloth simulation") and solved by their modified preconditioned conjugate
// gradients. One step of length h solves
//
//     ((1 + h c) M - h^2 J) dv = h (f0 - c M v0 + h J v0),     x1 = x0 + h (v0 + dv)
//
// for the velocity change dv, with M the masses, c the mass-proportional damping rate (its
// force -c M v has the damping Jacobian -c M), f0 every force at the step's start and J the
// springs' force Jacobian df/dx. Spring s from i to j, of stiffness k, rest length L, length l
// and direction n, adds the block
//
//     K = k (n n^T + max(0, 1 - L / l) (I - n n^T))
//
// as df_i/dx_j (and -K as df_i/dx_i). The exact Jacobian has 1 - L / l there, which is negative
// for a compressed spring and can make the system indefinite; clamping it at 0 (Choi and Ko
// 2002) keeps the matrix symmetric positive definite, so conjugate gradients converge, and
// changes only how a step gets to the equilibrium, not where it is (f = 0 there either way).
//
// Pinned vertices are constraints in the solve, not rows removed from it: Baraff and Witkin's
// filter zeroes their components of the residual and of every search direction, so dv is 0 on
// them. The preconditioner is the inverse of the matrix's diagonal.

#include "mass_spring.h"

#include <engine/math.h>
#include <engine/simulation.h>

#include <vector>

namespace physics {

struct ConjugateGradientSettings {
    // The iterations stop when the residual's length |A dv - b| (filtered: free vertices
    // only) is at most `tolerance` times |b|, or after `maxIterations`; a solve that reaches
    // the cap keeps its last iterate.
    double tolerance = 1e-3;
    int maxIterations = 200;
};

struct ConjugateGradientReport {
    int iterations = 0;
    double relativeResidual = 0.0;  // |A dv - b| / |b| at the end (0 when b is 0)
};

// Scratch buffers for the steps of one system, reused from step to step; the solver itself
// holds nothing between steps.
class ImplicitEulerSolver {
public:
    // One step of length h: `forces` are every force at the step's start except the damping
    // (springs, gravity, wind), `damping` the mass-proportional rate (1/s). Pinned vertices
    // keep their positions and get zero velocity. Deterministic for any thread count: every
    // vertex gathers its own springs, and the dot products are StepContext::sum's.
    ConjugateGradientReport step(const MassSpringSystem& system, std::vector<glm::vec3>& positions,
                                 std::vector<glm::vec3>& velocities, const std::vector<glm::vec3>& forces, float damping,
                                 float h, const ConjugateGradientSettings& settings, const engine::StepContext& context);

    // The spring block K of the system at the given positions (above), for a spring from a
    // point to a neighbour `offset` away: the system's own Jacobian, for checks.
    static glm::dmat3 springBlock(const glm::dvec3& offset, double restLength, double stiffness);
    // The last step's solution dv, in the precision it was solved in, for checks.
    const std::vector<glm::dvec3>& velocityChange() const { return dv_; }

private:
    // (1 + h c) M p + h^2 L p, L = -J, on the free vertices (pinned rows are 0).
    void multiply(const MassSpringSystem& system, const std::vector<glm::dvec3>& p, std::vector<glm::dvec3>& result,
                  double massScale, double h2, const engine::StepContext& context) const;

    std::vector<glm::dmat3> blocks_;  // K per spring end, in MassSpringSystem::firstNeighbour order
    std::vector<glm::dvec3> inverseDiagonal_, rhs_, dv_, residual_, direction_, product_, preconditioned_;
};

}  // namespace physics

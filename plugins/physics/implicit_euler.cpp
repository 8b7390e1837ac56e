#include "implicit_euler.h"

#include <cmath>

namespace physics {

namespace {

// Each conjugate-gradient iteration is four passes over the vertices; below a few thousand
// vertices a pass takes microseconds, less than waking the thread pool, so they run inline.
constexpr std::size_t kVerticesPerChunk = 4096;

// Every vertex's part of the filtered dot product a . b (pinned components are kept at 0).
double dot(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b, const engine::StepContext& context) {
    return context.sum(a.size(), kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
        double partial = 0.0;
        for (std::size_t i = begin; i < end; ++i) partial += glm::dot(a[i], b[i]);
        return partial;
    });
}

}  // namespace

glm::dmat3 ImplicitEulerSolver::springBlock(const glm::dvec3& offset, double restLength, double stiffness) {
    const double length = glm::length(offset);
    // Coincident ends have no direction; such a spring contributes nothing (as in springForces).
    if (!(length > 0.0)) return glm::dmat3(0.0);
    const glm::dvec3 n = offset / length;
    const glm::dmat3 along = glm::outerProduct(n, n);
    const double across = std::max(0.0, 1.0 - restLength / length);
    return stiffness * (along + across * (glm::dmat3(1.0) - along));
}

void ImplicitEulerSolver::multiply(const MassSpringSystem& system, const std::vector<glm::dvec3>& p,
                                   std::vector<glm::dvec3>& result, double massScale, double h2,
                                   const engine::StepContext& context) const {
    forChunks(context, system.size(), kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            if (system.pinned(i)) {
                result[i] = glm::dvec3(0.0);
                continue;
            }
            glm::dvec3 sum = massScale * double(system.mass(i)) * p[i];
            std::size_t block = system.firstNeighbour(i);
            for (const MassSpringSystem::Neighbour& neighbour : system.neighbours(i))
                sum += h2 * (blocks_[block++] * (p[i] - p[neighbour.vertex]));
            result[i] = sum;
        }
    });
}

ConjugateGradientReport ImplicitEulerSolver::step(const MassSpringSystem& system, std::vector<glm::vec3>& positions,
                                                  std::vector<glm::vec3>& velocities, const std::vector<glm::vec3>& forces,
                                                  float damping, float h, const ConjugateGradientSettings& settings,
                                                  const engine::StepContext& context) {
    const std::size_t count = system.size();
    const double step = h, h2 = double(h) * double(h), massScale = 1.0 + step * double(damping);
    blocks_.resize(system.firstNeighbour(count));
    for (auto* buffer : {&inverseDiagonal_, &rhs_, &dv_, &residual_, &direction_, &product_, &preconditioned_})
        buffer->assign(count, glm::dvec3(0.0));

    // The spring blocks at the step's start, the preconditioner and the right-hand side
    // h (f0 - c M v0 + h J v0), all gathered per vertex.
    forChunks(context, count, kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const glm::dvec3 x(positions[i]), v(velocities[i]);
            const double mass = system.mass(i);
            glm::dvec3 diagonal(massScale * mass), stiffnessTimesVelocity(0.0);
            std::size_t block = system.firstNeighbour(i);
            for (const MassSpringSystem::Neighbour& neighbour : system.neighbours(i)) {
                const glm::dmat3 k = springBlock(glm::dvec3(positions[neighbour.vertex]) - x, neighbour.restLength, neighbour.stiffness);
                blocks_[block++] = k;
                diagonal += h2 * glm::dvec3(k[0][0], k[1][1], k[2][2]);
                stiffnessTimesVelocity += k * (v - glm::dvec3(velocities[neighbour.vertex]));
            }
            if (system.pinned(i)) continue;  // filtered: rhs, residual and directions stay 0
            inverseDiagonal_[i] = 1.0 / diagonal;
            rhs_[i] = step * (glm::dvec3(forces[i]) - double(damping) * mass * v - step * stiffnessTimesVelocity);
        }
    });

    // Modified preconditioned conjugate gradients from dv = 0, so the first residual is b.
    ConjugateGradientReport report;
    const double rhsNorm2 = dot(rhs_, rhs_, context);
    residual_ = rhs_;
    double residualNorm2 = rhsNorm2;
    const double stopNorm2 = settings.tolerance * settings.tolerance * rhsNorm2;
    auto precondition = [&] {
        return context.sum(count, kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
            double partial = 0.0;
            for (std::size_t i = begin; i < end; ++i) {
                preconditioned_[i] = inverseDiagonal_[i] * residual_[i];
                partial += glm::dot(residual_[i], preconditioned_[i]);
            }
            return partial;
        });
    };
    double delta = precondition();
    direction_ = preconditioned_;
    while (residualNorm2 > stopNorm2 && report.iterations < settings.maxIterations) {
        multiply(system, direction_, product_, massScale, h2, context);
        const double curvature = dot(direction_, product_, context);
        if (!(curvature > 0.0)) break;  // the direction vanished (the residual is below rounding)
        const double alpha = delta / curvature;
        residualNorm2 = context.sum(count, kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
            double partial = 0.0;
            for (std::size_t i = begin; i < end; ++i) {
                dv_[i] += alpha * direction_[i];
                residual_[i] -= alpha * product_[i];
                partial += glm::dot(residual_[i], residual_[i]);
            }
            return partial;
        });
        const double previous = delta;
        delta = precondition();
        const double beta = delta / previous;
        forChunks(context, count, kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) direction_[i] = preconditioned_[i] + beta * direction_[i];
        });
        ++report.iterations;
    }
    report.relativeResidual = rhsNorm2 > 0.0 ? std::sqrt(residualNorm2 / rhsNorm2) : 0.0;

    forChunks(context, count, kVerticesPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            if (system.pinned(i)) {
                velocities[i] = glm::vec3(0.0f);
                continue;
            }
            velocities[i] = glm::vec3(glm::dvec3(velocities[i]) + dv_[i]);
            positions[i] += h * velocities[i];
        }
    });
    return report;
}

}  // namespace physics

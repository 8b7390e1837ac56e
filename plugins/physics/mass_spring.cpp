#include "mass_spring.h"

#include "invalid_setting.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace physics {

namespace {
constexpr std::size_t kMassesPerChunk = 1024;
}

void forChunks(const engine::StepContext& context, std::size_t count, std::size_t grain,
               const std::function<void(std::size_t, std::size_t)>& body) {
    if (count <= grain) {
        if (count > 0) body(0, count);
        return;
    }
    context.parallelFor(count, grain, body);
}

MassSpringSystem::MassSpringSystem(std::vector<float> masses, std::vector<Spring> springs, std::vector<bool> pinned)
    : masses_(std::move(masses)), springs_(std::move(springs)), pinned_(std::move(pinned)) {
    pinned_.resize(masses_.size(), false);
    for (std::size_t i = 0; i < masses_.size(); ++i)
        if (!(masses_[i] > 0.0f) || !std::isfinite(masses_[i]))
            throw InvalidSetting("mass", "vertex " + std::to_string(i) + " has mass " + std::to_string(masses_[i]) +
                                             " kg; masses must be positive");
    std::vector<std::uint32_t> degree(masses_.size() + 1, 0);
    for (std::size_t s = 0; s < springs_.size(); ++s) {
        const Spring& spring = springs_[s];
        const std::string name = "spring " + std::to_string(s) + " (" + std::to_string(spring.a) + "-" + std::to_string(spring.b) + ")";
        if (spring.a >= masses_.size() || spring.b >= masses_.size() || spring.a == spring.b)
            throw InvalidSetting("springs", name + " does not join two different vertices of the " +
                                                std::to_string(masses_.size()));
        if (!(spring.restLength > 0.0f) || !std::isfinite(spring.restLength))
            throw InvalidSetting("springs", name + " has rest length " + std::to_string(spring.restLength) +
                                                " m; springs must have a positive length");
        if (!(spring.stiffness >= 0.0f) || !std::isfinite(spring.stiffness))
            throw InvalidSetting("springs", name + " has stiffness " + std::to_string(spring.stiffness) + " N/m");
        ++degree[spring.a + 1];
        ++degree[spring.b + 1];
    }
    first_.resize(masses_.size() + 1, 0);
    for (std::size_t i = 0; i < masses_.size(); ++i) first_[i + 1] = first_[i] + degree[i + 1];
    neighbours_.resize(first_.back());
    std::vector<std::uint32_t> filled(first_.begin(), first_.end() - 1);
    for (const Spring& spring : springs_) {
        neighbours_[filled[spring.a]++] = {spring.b, spring.restLength, spring.stiffness};
        neighbours_[filled[spring.b]++] = {spring.a, spring.restLength, spring.stiffness};
    }
}

void MassSpringSystem::springForces(const std::vector<glm::vec3>& positions, std::vector<glm::vec3>& forces,
                                    const engine::StepContext& context) const {
    forces.resize(masses_.size());
    forChunks(context, masses_.size(), kMassesPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            glm::vec3 force(0.0f);
            const glm::vec3 p = positions[i];
            for (std::uint32_t n = first_[i]; n < first_[i + 1]; ++n) {
                const Neighbour& neighbour = neighbours_[n];
                const glm::vec3 d = positions[neighbour.vertex] - p;
                const float length = glm::length(d);
                // Coincident ends have no direction: such a spring pushes nowhere this step.
                if (length > 0.0f) force += (neighbour.stiffness * (length - neighbour.restLength) / length) * d;
            }
            forces[i] = force;
        }
    });
}

void MassSpringSystem::advance(Integrator integrator, std::vector<glm::vec3>& positions, std::vector<glm::vec3>& velocities,
                               const std::vector<glm::vec3>& forces, float damping, float h,
                               const engine::StepContext& context) const {
    if (integrator == Integrator::ImplicitEuler)
        throw engine::Error("MassSpringSystem::advance steps the explicit integrators; implicit Euler is ImplicitEulerSolver's");
    const float dampingFactor = 1.0f / (1.0f + h * damping);
    forChunks(context, masses_.size(), kMassesPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            if (pinned_[i]) {
                velocities[i] = glm::vec3(0.0f);
                continue;
            }
            const glm::vec3 newVelocity = (velocities[i] + (h / masses_[i]) * forces[i]) * dampingFactor;
            positions[i] += h * (integrator == Integrator::SymplecticEuler ? newVelocity : velocities[i]);
            velocities[i] = newVelocity;
        }
    });
}

double MassSpringSystem::maxAngularFrequency() const {
    double largest = 0.0;
    for (std::size_t i = 0; i < masses_.size(); ++i) {
        if (pinned_[i]) continue;
        double stiffness = 0.0;
        for (std::uint32_t n = first_[i]; n < first_[i + 1]; ++n) stiffness += neighbours_[n].stiffness;
        largest = std::max(largest, 2.0 * stiffness / masses_[i]);
    }
    return std::sqrt(largest);
}

double MassSpringSystem::stableStep(Integrator integrator, double damping) const {
    const double omega = maxAngularFrequency();
    if (integrator == Integrator::ImplicitEuler || omega == 0.0) return std::numeric_limits<double>::infinity();
    return integrator == Integrator::SymplecticEuler ? 2.0 / omega : damping / (omega * omega);
}

double MassSpringSystem::kineticEnergy(const std::vector<glm::vec3>& velocities) const {
    double energy = 0.0;
    for (std::size_t i = 0; i < masses_.size(); ++i)
        energy += 0.5 * double(masses_[i]) * double(glm::dot(velocities[i], velocities[i]));
    return energy;
}

double MassSpringSystem::potentialEnergy(const std::vector<glm::vec3>& positions) const {
    double energy = 0.0;
    for (const Spring& spring : springs_) {
        const double stretch = double(glm::length(positions[spring.b] - positions[spring.a])) - double(spring.restLength);
        energy += 0.5 * double(spring.stiffness) * stretch * stretch;
    }
    return energy;
}

}  // namespace physics

#pragma once

// A particle system: an emitter (a point, a disk, a mesh's surface or a CSG solid's inside)
// that releases particles at a steady rate with seeded random directions in a cone, speeds and
// lifetimes; gravity, drag towards the air's velocity (wind, a vortex, curl-noise turbulence)
// and a point attractor; collisions with planes, spheres and CSG solids with restitution and
// friction. Particles are drawn as spheres (spheres::SphereSetShape) whose radius and colour
// run from a start to an end value over each particle's life. docs/physics.md has every setting.

#include "air_flow.h"
#include "colliders.h"
#include "emitter_shapes.h"

#include <engine/simulation.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace physics {

struct ParticleSettings {
    enum class Emitter : std::uint8_t { Point, Disk, Mesh, Solid };
    Emitter emitter = Emitter::Point;
    glm::vec3 position{0.0f};           // m, the emitter's centre
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  // the cone's axis and the disk's normal (a mesh's cones are about its normals)
    float emitterRadius = 0.5f;         // m, the disk's
    std::shared_ptr<const SurfaceSampler> surface;  // Emitter::Mesh: where on the mesh
    std::shared_ptr<const VolumeSampler> volume;    // Emitter::Solid: where inside the solid
    float rate = 100.0f;                // particles per second
    float speed = 2.0f;                 // m/s
    float speedJitter = 0.0f;           // speeds uniform in speed (1 +- speedJitter)
    float spread = 15.0f;               // degrees: directions uniform in the cone of this half-angle
    float lifetime = 2.0f;              // s
    float lifetimeJitter = 0.0f;        // lifetimes uniform in lifetime (1 +- lifetimeJitter)
    std::uint64_t seed = 1;
    int maxParticles = 10000;           // alive at once; emission stops while there are as many

    glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // m/s^2
    glm::vec3 wind{0.0f};                // m/s
    Vortex vortex;                       // the air's swirl, added to the wind
    CurlNoise turbulence;                // the air's turbulence, added to the wind
    float drag = 0.0f;                   // 1/s: acceleration drag (air velocity - v)
    glm::vec3 attractor{0.0f};           // m
    float attraction = 0.0f;             // m^3/s^2: acceleration attraction / r^2 towards the attractor
    Colliders colliders;
    ContactResponse response{0.5f, 0.2f};
    float radius = 0.02f;                // m: the drawn sphere at birth, and the distance kept from colliders
    std::optional<float> endRadius;      // m: the same at the end of the particle's life (linear in between); none: radius
    glm::vec3 color{1.0f};               // linear RGB at birth: tints the material
    std::optional<glm::vec3> endColor;   // at the end of the life (linear in between); none: color

    double timeStep = 1.0 / 60.0;        // s
    double startTime = 0.0;
};

struct ParticleState final : engine::SimulationState {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> velocities;
    std::vector<float> ages;       // s since birth
    std::vector<float> lifetimes;  // s

    std::unique_ptr<engine::SimulationState> clone() const override { return std::make_unique<ParticleState>(*this); }
    void write(engine::StateWriter& writer) const override;
    std::size_t byteSize() const override { return sizeof *this + positions.size() * (2 * sizeof(glm::vec3) + 2 * sizeof(float)); }
};

class ParticleSimulation final : public engine::Simulation {
public:
    static constexpr int kMaxParticles = 1000000;

    // Throws InvalidSetting naming the key of a setting it cannot simulate.
    explicit ParticleSimulation(ParticleSettings settings);

    std::string stateFormat() const override { return "physics.particles/1"; }
    double timeStep() const override { return settings_.timeStep; }
    double startTime() const override { return settings_.startTime; }
    std::unique_ptr<engine::SimulationState> initialState() const override;
    // Emits the particles born in this step (at its start), moves every particle by symplectic
    // Euler, resolves collisions, then removes those whose age passed their lifetime.
    void step(engine::SimulationState& state, const engine::StepContext& context) const override;
    std::unique_ptr<engine::SimulationState> readState(engine::StateReader& reader) const override;
    std::shared_ptr<const engine::Shape> shape(const engine::SimulationState& state) const override;

    const ParticleSettings& settings() const { return settings_; }
    // Particles born in steps [0, step): floor(rate * step * timeStep), the same whatever the
    // step length rounds to.
    std::uint64_t bornBefore(std::int64_t step) const;
    // The share of its life a particle has lived, in [0, 1].
    static float lifeFraction(float age, float lifetime) { return std::clamp(age / lifetime, 0.0f, 1.0f); }
    float radiusAt(float lifeFraction) const {
        return settings_.radius + lifeFraction * (settings_.endRadius.value_or(settings_.radius) - settings_.radius);
    }
    glm::vec3 colorAt(float lifeFraction) const {
        return settings_.color + lifeFraction * (settings_.endColor.value_or(settings_.color) - settings_.color);
    }
    // The velocity of the air at a point: wind, vortex and turbulence.
    glm::vec3 airVelocity(const glm::vec3& position) const {
        return settings_.wind + settings_.vortex.velocity(position) + settings_.turbulence.velocity(position);
    }

private:
    void emit(ParticleState& state, const engine::StepContext& context) const;
    ParticleSettings settings_;
    glm::vec3 axis_, tangent_, bitangent_;  // the emitter's frame
};

}  // namespace physics

#include "particles.h"

#include "invalid_setting.h"

#include <engine/math.h>
#include "mass_spring.h"

#include <spheres/sphere_set.h>

#include <cmath>
#include <string>

namespace physics {

namespace {

constexpr std::size_t kParticlesPerChunk = 4096;
// Direction (2), speed, lifetime, a point on the disk or in a mesh's triangle (2), the mesh's
// triangle, then the tries of a point in a solid (3 each).
constexpr std::uint64_t kFirstVolumeDraw = 7;
constexpr std::uint64_t kDrawsPerParticle = kFirstVolumeDraw + 3 * VolumeSampler::kTries;

// Two unit vectors across `axis` (unit), making a right-handed frame with it.
void frameAbout(const glm::vec3& axis, glm::vec3& tangent, glm::vec3& bitangent) {
    const glm::vec3 helper = std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    tangent = glm::normalize(glm::cross(helper, axis));
    bitangent = glm::cross(axis, tangent);
}

}  // namespace

void ParticleState::write(engine::StateWriter& writer) const {
    writer.writeArray(positions);
    writer.writeArray(velocities);
    writer.writeArray(ages);
    writer.writeArray(lifetimes);
}

ParticleSimulation::ParticleSimulation(ParticleSettings settings) : settings_(std::move(settings)) {
    if (settings_.maxParticles < 0 || settings_.maxParticles > kMaxParticles)
        throw InvalidSetting("max_particles", "at most " + std::to_string(kMaxParticles) + " particles");
    if (!(glm::length(settings_.direction) > 0.0f)) throw InvalidSetting("direction", "the emitter's direction must not be zero");
    if (!(settings_.spread >= 0.0f && settings_.spread <= 180.0f)) throw InvalidSetting("spread", "the cone's half-angle is in [0, 180] degrees");
    if (!(settings_.speedJitter >= 0.0f && settings_.speedJitter <= 1.0f)) throw InvalidSetting("speed_jitter", "in [0, 1]");
    if (!(settings_.lifetimeJitter >= 0.0f && settings_.lifetimeJitter <= 1.0f)) throw InvalidSetting("lifetime_jitter", "in [0, 1]");
    if (settings_.timeStep * settings_.drag > 1.0)
        throw InvalidSetting("drag", "drag * time_step = " + std::to_string(settings_.timeStep * settings_.drag) +
                                         " is above 1: the drag would reverse a particle's motion within a step; take a smaller time_step");
    if (settings_.emitter == ParticleSettings::Emitter::Mesh && !settings_.surface)
        throw InvalidSetting("mesh", "a mesh emitter needs the mesh to emit from");
    if (settings_.emitter == ParticleSettings::Emitter::Solid && !settings_.volume)
        throw InvalidSetting("solid", "a solid emitter needs the solid to emit from");
    if (!(settings_.vortex.coreRadius > 0.0f)) throw InvalidSetting("vortex_radius", "the vortex's core radius must be > 0");
    if (!(glm::length(settings_.vortex.axis) > 0.0f)) throw InvalidSetting("vortex_axis", "the vortex's axis must not be zero");
    settings_.vortex.axis = glm::normalize(settings_.vortex.axis);
    axis_ = glm::normalize(settings_.direction);
    frameAbout(axis_, tangent_, bitangent_);
}

std::unique_ptr<engine::SimulationState> ParticleSimulation::initialState() const { return std::make_unique<ParticleState>(); }

std::uint64_t ParticleSimulation::bornBefore(std::int64_t step) const {
    // A millionth of a particle of slack, so that a rate that is a whole number of particles
    // per step gives that number in every step despite the rounding of rate * step * timeStep.
    const double born = std::floor(double(settings_.rate) * double(step) * settings_.timeStep + 1e-6);
    // Beyond 2^63 births (absurd rates over absurd times) the count saturates: the cast stays defined.
    return born < 9.2e18 ? std::uint64_t(born) : std::uint64_t(9.2e18);
}

void ParticleSimulation::emit(ParticleState& state, const engine::StepContext& context) const {
    const std::uint64_t born = bornBefore(context.stepIndex + 1) - bornBefore(context.stepIndex);
    const std::size_t room = std::size_t(settings_.maxParticles) - std::min(state.positions.size(), std::size_t(settings_.maxParticles));
    const std::size_t count = std::size_t(std::min<std::uint64_t>(born, room));
    const float cosSpread = std::cos(glm::radians(settings_.spread));
    for (std::size_t k = 0; k < count; ++k) {
        // Draws depend on (seed, step, particle of the step, which draw) only.
        auto draw = [&](std::uint64_t which) { return context.random(settings_.seed, k * kDrawsPerParticle + which); };
        glm::vec3 position = settings_.position;
        glm::vec3 axis = axis_, tangent = tangent_, bitangent = bitangent_;
        switch (settings_.emitter) {
            case ParticleSettings::Emitter::Point: break;
            case ParticleSettings::Emitter::Disk: {
                // Uniform over the disk: radius from the square root of a uniform number.
                const float r = settings_.emitterRadius * std::sqrt(draw(4)), angle = engine::kTwoPi * draw(5);
                position += r * (std::cos(angle) * tangent_ + std::sin(angle) * bitangent_);
                break;
            }
            case ParticleSettings::Emitter::Mesh: {
                // The cone is about the surface's normal there.
                const SurfaceSampler::Point point = settings_.surface->sample(draw(6), draw(4), draw(5));
                position = point.position;
                axis = point.normal;
                frameAbout(axis, tangent, bitangent);
                break;
            }
            case ParticleSettings::Emitter::Solid:
                if (!settings_.volume->sample([&](std::uint64_t i) { return draw(kFirstVolumeDraw + i); }, position)) continue;
                break;
        }
        // A direction uniform in the cone: cos(theta) uniform in [cos(spread), 1].
        const float cosTheta = 1.0f - draw(0) * (1.0f - cosSpread);
        const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
        const float phi = engine::kTwoPi * draw(1);
        const glm::vec3 direction = cosTheta * axis + sinTheta * (std::cos(phi) * tangent + std::sin(phi) * bitangent);
        const float speed = settings_.speed * (1.0f + settings_.speedJitter * (2.0f * draw(2) - 1.0f));
        const float lifetime = settings_.lifetime * (1.0f + settings_.lifetimeJitter * (2.0f * draw(3) - 1.0f));
        state.positions.push_back(position);
        state.velocities.push_back(speed * direction);
        state.ages.push_back(0.0f);
        state.lifetimes.push_back(lifetime);
    }
}

void ParticleSimulation::step(engine::SimulationState& base, const engine::StepContext& context) const {
    auto& state = static_cast<ParticleState&>(base);
    emit(state, context);
    const float h = float(context.timeStep);
    forChunks(context, state.positions.size(), kParticlesPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            glm::vec3& x = state.positions[i];
            glm::vec3& v = state.velocities[i];
            glm::vec3 acceleration = settings_.gravity;
            if (settings_.drag != 0.0f) acceleration += settings_.drag * (airVelocity(x) - v);
            if (settings_.attraction != 0.0f) {
                // Softened by the particle's radius, so a particle at the attractor feels no infinite pull.
                const glm::vec3 d = settings_.attractor - x;
                const float r2 = glm::dot(d, d) + settings_.radius * settings_.radius;
                acceleration += (settings_.attraction / (r2 * std::sqrt(r2))) * d;
            }
            const glm::vec3 previous = x;
            v += h * acceleration;
            x += h * v;
            state.ages[i] += h;
            const float radius = radiusAt(lifeFraction(state.ages[i], state.lifetimes[i]));
            settings_.colliders.resolve(x, v, previous, radius, settings_.response);
        }
    });
    // Remove the expired particles, keeping the others in order.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < state.positions.size(); ++i) {
        if (state.ages[i] >= state.lifetimes[i]) continue;
        state.positions[kept] = state.positions[i];
        state.velocities[kept] = state.velocities[i];
        state.ages[kept] = state.ages[i];
        state.lifetimes[kept] = state.lifetimes[i];
        ++kept;
    }
    state.positions.resize(kept);
    state.velocities.resize(kept);
    state.ages.resize(kept);
    state.lifetimes.resize(kept);
}

std::unique_ptr<engine::SimulationState> ParticleSimulation::readState(engine::StateReader& reader) const {
    auto state = std::make_unique<ParticleState>();
    state->positions = reader.readArray<glm::vec3>();
    state->velocities = reader.readArray<glm::vec3>();
    state->ages = reader.readArray<float>();
    state->lifetimes = reader.readArray<float>();
    const std::size_t count = state->positions.size();
    if (state->velocities.size() != count || state->ages.size() != count || state->lifetimes.size() != count ||
        count > std::size_t(settings_.maxParticles))
        throw engine::Error("the state's arrays hold " + std::to_string(count) + ", " + std::to_string(state->velocities.size()) +
                            ", " + std::to_string(state->ages.size()) + " and " + std::to_string(state->lifetimes.size()) +
                            " particles; they must agree and be at most max_particles (" +
                            std::to_string(settings_.maxParticles) + ")");
    return state;
}

std::shared_ptr<const engine::Shape> ParticleSimulation::shape(const engine::SimulationState& base) const {
    const auto& state = static_cast<const ParticleState&>(base);
    const bool white = settings_.color == glm::vec3(1.0f) && settings_.endColor.value_or(settings_.color) == glm::vec3(1.0f);
    std::vector<float> radii(state.positions.size());
    std::vector<glm::vec3> colors(white ? 0 : state.positions.size());
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const float life = lifeFraction(state.ages[i], state.lifetimes[i]);
        radii[i] = radiusAt(life);
        if (!white) colors[i] = colorAt(life);
    }
    return std::make_shared<spheres::SphereSetShape>(state.positions, std::move(radii), std::move(colors));
}

}  // namespace physics

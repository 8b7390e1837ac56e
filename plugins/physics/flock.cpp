#include "flock.h"

#include "invalid_setting.h"
#include "mass_spring.h"

#include <engine/geometry.h>
#include <engine/integrator.h>

#include <cmath>
#include <string>

namespace physics {

namespace {

constexpr std::size_t kBoidsPerChunk = 1024;
constexpr float kGravity = 9.81f;  // m/s^2: a banked turn balances lift against it

glm::vec3 limitLength(const glm::vec3& v, float limit) {
    const float length = glm::length(v);
    return length > limit ? v * (limit / length) : v;
}

}  // namespace

// ---- NeighbourGrid ---------------------------------------------------------------------

std::uint64_t NeighbourGrid::keyOf(const glm::ivec3& cell) {
    const auto bits = [](int c) { return std::uint64_t(std::uint32_t(c)) & 0x1fffffu; };
    return (bits(cell.x) << 42) | (bits(cell.y) << 21) | bits(cell.z);
}

glm::ivec3 NeighbourGrid::cellOf(const glm::vec3& p) const {
    // Clamped before the cast, so that points far away (or not finite) stay defined.
    const auto cell = [&](float c) {
        const float scaled = std::floor(c / cellSize_);
        return int(std::isfinite(scaled) ? std::clamp(scaled, -1.0e9f, 1.0e9f) : 0.0f);
    };
    return {cell(p.x), cell(p.y), cell(p.z)};
}

void NeighbourGrid::build(std::span<const glm::vec3> points, float cellSize) {
    if (!(cellSize > 0.0f) || !std::isfinite(cellSize)) throw engine::Error("NeighbourGrid: the cell size must be positive and finite");
    cellSize_ = cellSize;
    points_ = points;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> entries(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) entries[i] = {keyOf(cellOf(points[i])), std::uint32_t(i)};
    std::sort(entries.begin(), entries.end());
    keys_.resize(entries.size());
    indices_.resize(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
        keys_[i] = entries[i].first;
        indices_[i] = entries[i].second;
    }
}

// ---- FlockSimulation -------------------------------------------------------------------

void FlockState::write(engine::StateWriter& writer) const {
    writer.writeArray(positions);
    writer.writeArray(velocities);
    writer.writeArray(accelerations);
    writer.writeArray(waypoints);
}

FlockSimulation::FlockSimulation(FlockSettings settings) : settings_(std::move(settings)), topologyId_(engine::newTopologyId()) {
    const FlockSettings& s = settings_;
    if (s.count < 1 || s.count > kMaxBoids) throw InvalidSetting("count", "from 1 to " + std::to_string(kMaxBoids) + " boids");
    if (!(glm::all(glm::greaterThanEqual(s.extent, glm::vec3(0.0f))))) throw InvalidSetting("extent", "the half-sizes must not be negative");
    if (!(s.maxSpeed > 0.0f)) throw InvalidSetting("max_speed", "must be positive");
    if (!(s.minSpeed >= 0.0f && s.minSpeed <= s.maxSpeed))
        throw InvalidSetting("min_speed", "must be in [0, max_speed] (max_speed is " + std::to_string(s.maxSpeed) + ")");
    if (!(s.neighbourRadius > 0.0f)) throw InvalidSetting("neighbour_radius", "must be positive");
    if (!(s.separationRadius >= 0.0f)) throw InvalidSetting("separation_radius", "must not be negative");
    if (!(s.pathRadius > 0.0f)) throw InvalidSetting("path_radius", "must be positive");
    if (!(s.bankLimit >= 0.0f && s.bankLimit <= 89.0f)) throw InvalidSetting("bank_limit", "in [0, 89] degrees");
    if (!(s.size > 0.0f)) throw InvalidSetting("size", "must be positive");
    if (s.model && (s.model->triangleCount() == 0 || s.model->triangleCount() > kMaxTriangles / std::size_t(s.count)))
        throw InvalidSetting("model", "the model has " + std::to_string(s.model->triangleCount()) + " triangles; " +
                                          std::to_string(s.count) + " boids may draw from 1 to " +
                                          std::to_string(kMaxTriangles / std::size_t(s.count)) + " each");
}

std::unique_ptr<engine::SimulationState> FlockSimulation::initialState() const {
    auto state = std::make_unique<FlockState>();
    const auto count = std::size_t(settings_.count);
    state->positions.resize(count);
    state->velocities.resize(count);
    state->accelerations.assign(count, glm::vec3(0.0f));
    state->waypoints.assign(count, 0u);
    engine::Rng random(settings_.seed);
    for (std::size_t i = 0; i < count; ++i) {
        const glm::vec3 u(random.next1D(), random.next1D(), random.next1D());
        state->positions[i] = settings_.center + settings_.extent * (2.0f * u - 1.0f);
        // A direction uniform on the sphere.
        const float z = 2.0f * random.next1D() - 1.0f, phi = engine::kTwoPi * random.next1D();
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        state->velocities[i] = settings_.speed * glm::vec3(r * std::cos(phi), z, r * std::sin(phi));
    }
    return state;
}

glm::vec3 FlockSimulation::steering(const FlockState& state, const NeighbourGrid& grid, std::size_t boid) const {
    const FlockSettings& s = settings_;
    const glm::vec3 x = state.positions[boid], v = state.velocities[boid];
    // Reynolds' steering: the change from the velocity to the desired one, at full speed.
    const auto steer = [&](const glm::vec3& direction) {
        const float length = glm::length(direction);
        if (!(length > 0.0f)) return glm::vec3(0.0f);
        return limitLength(direction * (s.maxSpeed / length) - v, s.maxAcceleration);
    };

    glm::vec3 away(0.0f), velocitySum(0.0f), positionSum(0.0f);
    int neighbours = 0;
    const float separation2 = s.separationRadius * s.separationRadius, neighbour2 = s.neighbourRadius * s.neighbourRadius;
    grid.forEachWithin(x, std::max(s.neighbourRadius, s.separationRadius), [&](std::uint32_t other) {
        if (other == boid) return;
        const glm::vec3 d = x - state.positions[other];
        const float distance2 = glm::dot(d, d);
        // Inversely to the distance: the nearest push hardest. Coincident boids have no direction.
        if (distance2 <= separation2 && distance2 > 0.0f) away += d / distance2;
        if (distance2 <= neighbour2) {
            velocitySum += state.velocities[other];
            positionSum += state.positions[other];
            ++neighbours;
        }
    });
    glm::vec3 acceleration = s.separation * steer(away);
    if (neighbours > 0) {
        acceleration += s.alignment * steer(velocitySum);
        acceleration += s.cohesion * steer(positionSum / float(neighbours) - x);
    }
    if (!s.path.empty()) acceleration += s.goal * steer(s.path[state.waypoints[boid]] - x);

    // An obstacle ahead: steer towards where the point ahead would be pushed out to, with the
    // obstacles grown by the look-ahead distance, so that boids pass them that far off.
    const float speed = glm::length(v);
    if (!s.colliders.empty() && speed > 0.0f) {
        const glm::vec3 ahead = x + v * (s.lookAhead / speed);
        glm::vec3 clear = ahead, unused(0.0f);
        s.colliders.resolve(clear, unused, x, s.size + s.lookAhead, {});
        if (clear != ahead) {
            const glm::vec3 around = clear - x;
            // Pushed back all the way (a solid still held the point): turn back.
            acceleration += s.avoidance * steer(glm::dot(around, around) > 1e-12f ? around : -v);
        }
    }
    return limitLength(acceleration, s.maxAcceleration);
}

void FlockSimulation::step(engine::SimulationState& base, const engine::StepContext& context) const {
    auto& state = static_cast<FlockState&>(base);
    const FlockSettings& s = settings_;
    NeighbourGrid grid;
    grid.build(state.positions, std::max(s.neighbourRadius, s.separationRadius));
    const float h = float(context.timeStep);
    FlockState next = state;
    forChunks(context, state.positions.size(), kBoidsPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const glm::vec3 a = steering(state, grid, i);
            glm::vec3 v = state.velocities[i] + h * a;
            const float speed = glm::length(v);
            if (speed > s.maxSpeed) v *= s.maxSpeed / speed;
            else if (speed < s.minSpeed) v = (speed > 0.0f ? v / speed : glm::vec3(0.0f, 0.0f, 1.0f)) * s.minSpeed;
            const glm::vec3 previous = state.positions[i];
            glm::vec3 x = previous + h * v;
            // Avoidance is a preference; this is the guarantee: no boid ends inside an obstacle.
            s.colliders.resolve(x, v, previous, 0.5f * s.size, {});
            next.positions[i] = x;
            next.velocities[i] = v;
            next.accelerations[i] = a;
            if (!s.path.empty() && glm::length(s.path[state.waypoints[i]] - x) <= s.pathRadius) {
                const auto last = std::uint32_t(s.path.size() - 1);
                const std::uint32_t w = state.waypoints[i];
                next.waypoints[i] = w < last ? w + 1 : s.loopPath ? 0u : last;
            }
        }
    });
    state = std::move(next);
}

std::unique_ptr<engine::SimulationState> FlockSimulation::readState(engine::StateReader& reader) const {
    auto state = std::make_unique<FlockState>();
    state->positions = reader.readArray<glm::vec3>();
    state->velocities = reader.readArray<glm::vec3>();
    state->accelerations = reader.readArray<glm::vec3>();
    state->waypoints = reader.readArray<std::uint32_t>();
    const auto count = std::size_t(settings_.count);
    if (state->positions.size() != count || state->velocities.size() != count || state->accelerations.size() != count ||
        state->waypoints.size() != count)
        throw engine::Error("the state's arrays hold " + std::to_string(state->positions.size()) + ", " +
                            std::to_string(state->velocities.size()) + ", " + std::to_string(state->accelerations.size()) + " and " +
                            std::to_string(state->waypoints.size()) + " boids; the flock has " + std::to_string(count));
    const std::size_t waypointCount = std::max<std::size_t>(settings_.path.size(), 1);
    for (const std::uint32_t w : state->waypoints)
        if (w >= waypointCount) throw engine::Error("the state names waypoint " + std::to_string(w) + " of " + std::to_string(settings_.path.size()));
    return state;
}

namespace {

// Appends `model` turned by `frame` (a rotation) and moved to `origin`.
void appendPlaced(engine::TriangleMesh& mesh, const engine::TriangleMesh& model, const glm::mat3& frame, const glm::vec3& origin) {
    const auto first = std::uint32_t(mesh.positions.size());
    for (const glm::vec3& p : model.positions) mesh.positions.push_back(origin + frame * p);
    for (const glm::vec3& n : model.normals) mesh.normals.push_back(frame * n);
    mesh.uvs.insert(mesh.uvs.end(), model.uvs.begin(), model.uvs.end());
    for (const std::uint32_t index : model.indices) mesh.indices.push_back(first + index);
}

}  // namespace

std::shared_ptr<const engine::Shape> FlockSimulation::shape(const engine::SimulationState& base) const {
    const auto& state = static_cast<const FlockState&>(base);
    const float length = settings_.size, maxBank = glm::radians(settings_.bankLimit);
    engine::TriangleMesh mesh;
    const std::size_t count = state.positions.size();
    const std::size_t vertices = settings_.model ? settings_.model->positions.size() : 12;
    const std::size_t indices = settings_.model ? settings_.model->indices.size() : 12;
    mesh.positions.reserve(vertices * count);
    mesh.normals.reserve(vertices * count);
    mesh.uvs.reserve(vertices * count);
    mesh.indices.reserve(indices * count);
    for (std::size_t i = 0; i < count; ++i) {
        const glm::vec3 v = state.velocities[i];
        const glm::vec3 forward = glm::length(v) > 0.0f ? glm::normalize(v) : glm::vec3(0.0f, 0.0f, 1.0f);
        glm::vec3 level = glm::vec3(0.0f, 1.0f, 0.0f) - forward.y * forward;  // up, across the heading
        if (glm::length(level) < 1e-3f) level = glm::vec3(1.0f, 0.0f, 0.0f) - forward.x * forward;  // flying straight up or down
        level = glm::normalize(level);
        const glm::vec3 side = glm::cross(forward, level);
        // Roll into the turn: the up vector leans towards the sideways acceleration, by the
        // angle at which lift would balance it against gravity.
        const glm::vec3 a = state.accelerations[i];
        const float bank = std::clamp(std::atan2(glm::dot(a, side), kGravity), -maxBank, maxBank);
        const glm::vec3 up = std::cos(bank) * level + std::sin(bank) * side;
        const glm::vec3 right = glm::cross(forward, up);
        const glm::vec3 x = state.positions[i];
        if (settings_.model) {
            // The model's x, y and z along the boid's left, up and forward (right-handed).
            const glm::mat3 frame(-right, up, forward);
            appendPlaced(mesh, *settings_.model, frame, x);
            continue;
        }
        // A dart: a nose, two wing tips and a raised back, as a closed tetrahedron.
        const glm::vec3 nose = x + 0.6f * length * forward, leftWing = x - 0.4f * length * forward - 0.5f * length * right,
                        rightWing = x - 0.4f * length * forward + 0.5f * length * right, back = x - 0.3f * length * forward + 0.15f * length * up;
        const glm::vec3 middle = 0.25f * (nose + leftWing + rightWing + back);
        const glm::vec3 faces[4][3] = {{nose, leftWing, back}, {nose, back, rightWing}, {nose, rightWing, leftWing}, {leftWing, rightWing, back}};
        for (const auto& face : faces) {
            glm::vec3 p0 = face[0], p1 = face[1], p2 = face[2];
            glm::vec3 normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
            if (glm::dot(normal, (p0 + p1 + p2) / 3.0f - middle) < 0.0f) {  // outwards, anticlockwise seen from outside
                std::swap(p1, p2);
                normal = -normal;
            }
            const auto first = std::uint32_t(mesh.positions.size());
            for (const glm::vec3& p : {p0, p1, p2}) {
                mesh.positions.push_back(p);
                mesh.normals.push_back(normal);
            }
            mesh.uvs.insert(mesh.uvs.end(), {glm::vec2(0.0f, 0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)});
            mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2});
        }
    }
    return std::make_shared<engine::MeshShape>(std::move(mesh), topologyId_);
}

}  // namespace physics

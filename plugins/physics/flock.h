#pragma once

// A flock (Reynolds 1987, "Flocks, herds and schools"): boids steered by separation from
// their nearest neighbours, alignment with and cohesion towards the neighbours they perceive,
// the avoidance of obstacles ahead (planes, spheres, CSG solids), and a goal or a path of
// waypoints to follow. Neighbours come from a uniform grid rebuilt every step. Each boid is
// drawn as a small dart that points along its velocity and banks into its turns.
// docs/physics.md has every setting.

#include "colliders.h"

#include <engine/simulation.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace physics {

struct FlockSettings {
    int count = 200;
    glm::vec3 center{0.0f};             // m: boids start uniformly in the box center +- extent
    glm::vec3 extent{4.0f, 1.0f, 4.0f}; // m, half-sizes
    std::uint64_t seed = 1;
    float speed = 2.0f;                 // m/s, in random directions at the start
    float minSpeed = 1.0f;              // m/s
    float maxSpeed = 4.0f;              // m/s
    float maxAcceleration = 8.0f;       // m/s^2: the steering limit

    float neighbourRadius = 1.5f;       // m: alignment and cohesion count boids this close
    float separationRadius = 0.6f;      // m: separation pushes away from boids this close
    float separation = 3.0f;            // weights of the steering behaviours
    float alignment = 1.0f;
    float cohesion = 1.0f;

    std::vector<glm::vec3> path;        // m: waypoints followed in order (one: a goal); none: free flight
    float pathRadius = 1.0f;            // m: a waypoint this close counts as reached
    bool loopPath = true;               // after the last waypoint, the first again
    float goal = 1.0f;                  // weight of seeking the current waypoint

    Colliders colliders;
    float lookAhead = 1.0f;             // m: how far ahead a boid looks for obstacles
    float avoidance = 4.0f;             // weight of steering around them
    float size = 0.15f;                 // m: a boid's length, and the distance it keeps from obstacles
    float bankLimit = 60.0f;            // degrees of roll into a turn, at most
    // What each boid is drawn as, instead of a dart: a mesh in the boid's frame (+z forward,
    // +y up, metres, its origin at the boid), turned and banked with the boid. Null: the dart.
    std::shared_ptr<const engine::TriangleMesh> model;

    double timeStep = 1.0 / 60.0;       // s
    double startTime = 0.0;
};

struct FlockState final : engine::SimulationState {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> velocities;
    std::vector<glm::vec3> accelerations;  // the last step's steering, for banking
    std::vector<std::uint32_t> waypoints;  // each boid's current waypoint

    std::unique_ptr<engine::SimulationState> clone() const override { return std::make_unique<FlockState>(*this); }
    void write(engine::StateWriter& writer) const override;
    std::size_t byteSize() const override { return sizeof *this + positions.size() * (3 * sizeof(glm::vec3) + sizeof(std::uint32_t)); }
};

// Points binned into cubic cells of one size, for "which points are within r of p" with r at
// most the cell size: a search looks at the 27 cells around p, in a fixed order (cell by cell,
// by index within a cell), so sums over neighbours are the same bits however the work is shared.
class NeighbourGrid {
public:
    // Throws engine::Error unless cellSize > 0 and finite.
    void build(std::span<const glm::vec3> points, float cellSize);
    // Calls visit(index) for every point within `radius` (at most the cell size) of `p`, a
    // point at p itself included.
    template <class Visit>
    void forEachWithin(const glm::vec3& p, float radius, Visit&& visit) const;

private:
    // Cells' integer coordinates packed 21 bits each: the 27 cells around any cell have
    // distinct keys, and far cells that share one are only extra candidates.
    static std::uint64_t keyOf(const glm::ivec3& cell);
    glm::ivec3 cellOf(const glm::vec3& p) const;

    float cellSize_ = 1.0f;
    std::span<const glm::vec3> points_;
    std::vector<std::uint64_t> keys_;      // sorted
    std::vector<std::uint32_t> indices_;   // the points in key order, by index within a key
};

template <class Visit>
void NeighbourGrid::forEachWithin(const glm::vec3& p, float radius, Visit&& visit) const {
    const glm::ivec3 centre = cellOf(p);
    const float r2 = radius * radius;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const std::uint64_t key = keyOf(centre + glm::ivec3(dx, dy, dz));
                const auto first = std::lower_bound(keys_.begin(), keys_.end(), key);
                for (auto at = first; at != keys_.end() && *at == key; ++at) {
                    const std::uint32_t i = indices_[std::size_t(at - keys_.begin())];
                    const glm::vec3 d = points_[i] - p;
                    if (glm::dot(d, d) <= r2) visit(i);
                }
            }
}

class FlockSimulation final : public engine::Simulation {
public:
    static constexpr int kMaxBoids = 100000;
    // The flock's mesh holds at most this many triangles (count times the model's), checked
    // before anything is allocated: about 1.4 GB of vertices.
    static constexpr std::size_t kMaxTriangles = std::size_t(1) << 24;

    // Throws InvalidSetting naming the key of a setting it cannot simulate.
    explicit FlockSimulation(FlockSettings settings);

    std::string stateFormat() const override { return "physics.flock/1"; }
    double timeStep() const override { return settings_.timeStep; }
    double startTime() const override { return settings_.startTime; }
    std::unique_ptr<engine::SimulationState> initialState() const override;
    // Steers every boid from the state at the step's start (so the order boids are handled in
    // does not matter), then moves each by symplectic Euler with its speed kept within
    // [min_speed, max_speed], and finally pushes it out of any obstacle.
    void step(engine::SimulationState& state, const engine::StepContext& context) const override;
    std::unique_ptr<engine::SimulationState> readState(engine::StateReader& reader) const override;
    std::shared_ptr<const engine::Shape> shape(const engine::SimulationState& state) const override;

    const FlockSettings& settings() const { return settings_; }

private:
    glm::vec3 steering(const FlockState& state, const NeighbourGrid& grid, std::size_t boid) const;
    FlockSettings settings_;
    std::uint64_t topologyId_;
};

}  // namespace physics

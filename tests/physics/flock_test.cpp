// The flock on the plugin's own code: the neighbour grid finds what a scan of every boid finds;
// each steering behaviour does what it is for, measured against the same flock without it;
// no boid ever ends inside an obstacle; boids follow their path; states are the same bits on
// one and two threads and round-trip through their bytes; bad settings name their key.

#include "flock.h"
#include "invalid_setting.h"
#include "stepping.h"

#include <engine/simulation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using physics::FlockSettings;
using physics::FlockSimulation;
using physics::FlockState;
using physics_test::simulate;

// A flock with every behaviour off: the tests turn on the one they check.
FlockSettings quietFlock(int count = 300) {
    FlockSettings s;
    s.count = count;
    s.extent = {3.0f, 3.0f, 3.0f};
    s.separation = s.alignment = s.cohesion = 0.0f;
    s.minSpeed = 1.0f;
    s.maxSpeed = 2.0f;
    s.speed = 1.5f;
    return s;
}

// |mean of the unit velocities|: 1 when every boid flies the same way, near 0 at random.
float polarisation(const FlockState& state) {
    glm::vec3 sum(0.0f);
    for (const glm::vec3& v : state.velocities) sum += glm::normalize(v);
    return glm::length(sum) / float(state.velocities.size());
}

float meanDistanceToCentroid(const FlockState& state) {
    glm::vec3 centroid(0.0f);
    for (const glm::vec3& p : state.positions) centroid += p;
    centroid /= float(state.positions.size());
    float sum = 0.0f;
    for (const glm::vec3& p : state.positions) sum += glm::length(p - centroid);
    return sum / float(state.positions.size());
}

// The share of boids with another boid closer than `distance`.
float crowdedShare(const FlockState& state, float distance) {
    int crowded = 0;
    for (std::size_t i = 0; i < state.positions.size(); ++i)
        for (std::size_t j = 0; j < state.positions.size(); ++j)
            if (i != j && glm::length(state.positions[i] - state.positions[j]) < distance) {
                ++crowded;
                break;
            }
    return float(crowded) / float(state.positions.size());
}

TEST(NeighbourGrid, FindsExactlyThePointsAScanFinds) {
    std::mt19937 random(3);
    std::uniform_real_distribution<float> coordinate(-4.0f, 4.0f);
    std::vector<glm::vec3> points;
    for (int i = 0; i < 2000; ++i) points.push_back({coordinate(random), 0.25f * coordinate(random), coordinate(random)});
    points.push_back(points[10]);  // a duplicate
    physics::NeighbourGrid grid;
    grid.build(points, 0.7f);
    std::size_t found = 0;
    for (int q = 0; q < 200; ++q) {
        const glm::vec3 p = q % 5 == 0 ? points[std::size_t(q)] : glm::vec3(coordinate(random), 0.25f * coordinate(random), coordinate(random));
        const float radius = q % 2 ? 0.7f : 0.3f;
        std::vector<std::uint32_t> expected, got;
        for (std::uint32_t i = 0; i < points.size(); ++i)
            if (glm::dot(points[i] - p, points[i] - p) <= radius * radius) expected.push_back(i);
        grid.forEachWithin(p, radius, [&](std::uint32_t i) { got.push_back(i); });
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got, expected) << "query " << q;
        found += got.size();
    }
    EXPECT_GT(found, 400u);
    EXPECT_THROW(grid.build(points, 0.0f), engine::Error);
}

TEST(Flock, AlignmentTurnsARandomFlockOneWay) {
    // Boids that all perceive each other (the box's diagonal is 10.4 m), so that the flock
    // aligns as one instead of in groups.
    FlockSettings aligned = quietFlock();
    aligned.alignment = 1.0f;
    aligned.neighbourRadius = 11.0f;
    const float before = polarisation(*simulate<FlockState>(FlockSimulation(quietFlock()), 0));
    const float without = polarisation(*simulate<FlockState>(FlockSimulation(quietFlock()), 120));
    const float with = polarisation(*simulate<FlockState>(FlockSimulation(aligned), 120));
    EXPECT_LT(before, 0.15f);
    EXPECT_NEAR(without, before, 1e-5f);  // nothing steers: every heading stays as it was
    EXPECT_GT(with, 0.95f);
}

TEST(Flock, CohesionDrawsTheFlockTogether) {
    FlockSettings cohesive = quietFlock();
    cohesive.cohesion = 1.0f;
    cohesive.neighbourRadius = 3.0f;
    const float start = meanDistanceToCentroid(*simulate<FlockState>(FlockSimulation(quietFlock()), 0));
    const float without = meanDistanceToCentroid(*simulate<FlockState>(FlockSimulation(quietFlock()), 120));
    const float with = meanDistanceToCentroid(*simulate<FlockState>(FlockSimulation(cohesive), 120));
    EXPECT_GT(without, start);  // free flight spreads it
    EXPECT_LT(with, 0.75f * start);
}

TEST(Flock, SeparationKeepsNeighboursApart) {
    // A cohesive flock crowds; separation keeps boids off each other.
    FlockSettings crowding = quietFlock();
    crowding.cohesion = 2.0f;
    crowding.neighbourRadius = 3.0f;
    FlockSettings separated = crowding;
    separated.separation = 3.0f;
    separated.separationRadius = 0.5f;
    const float without = crowdedShare(*simulate<FlockState>(FlockSimulation(crowding), 240), 0.2f);
    const float with = crowdedShare(*simulate<FlockState>(FlockSimulation(separated), 240), 0.2f);
    EXPECT_GT(without, 0.3f);
    EXPECT_LT(with, 0.5f * without);
}

TEST(Flock, BoidsFollowThePathInOrderAndReachTheGoal) {
    FlockSettings s = quietFlock(50);
    s.extent = glm::vec3(0.5f);
    s.path = {{6.0f, 0.0f, 0.0f}, {6.0f, 0.0f, 6.0f}, {0.0f, 0.0f, 6.0f}};
    s.loopPath = false;
    s.goal = 1.0f;
    s.separation = 1.0f;
    const FlockSimulation flock(s);
    std::unique_ptr<engine::SimulationState> state = flock.initialState();
    std::vector<std::uint32_t> lastWaypoint(50, 0);
    for (int i = 0; i < 1200; ++i) {
        flock.step(*state, physics_test::contextFor(flock, i));
        const auto& f = static_cast<const FlockState&>(*state);
        for (std::size_t b = 0; b < 50; ++b) {
            ASSERT_GE(f.waypoints[b], lastWaypoint[b]) << "boid " << b << " went back along a path that does not loop";
            ASSERT_LE(f.waypoints[b], lastWaypoint[b] + 1) << "boid " << b << " skipped a waypoint";
            lastWaypoint[b] = f.waypoints[b];
        }
    }
    const auto& f = static_cast<const FlockState&>(*state);
    for (std::size_t b = 0; b < 50; ++b) {
        EXPECT_EQ(f.waypoints[b], 2u) << "boid " << b;
        EXPECT_LT(glm::length(f.positions[b] - s.path.back()), 3.0f) << "boid " << b << " is not near the goal";
    }
}

TEST(Flock, NoBoidEndsInsideAnObstacleAndAvoidanceKeepsThemClear) {
    // A flock sent straight through a sphere towards a goal beyond it.
    FlockSettings s = quietFlock(200);
    s.center = {-6.0f, 0.0f, 0.0f};
    s.extent = glm::vec3(1.0f);
    s.path = {{6.0f, 0.0f, 0.0f}};
    s.separation = 1.0f;
    const physics::SphereCollider sphere{glm::vec3(0.0f), 2.0f};
    s.colliders.add(sphere);
    FlockSettings blind = s;
    blind.avoidance = 0.0f;
    // Boid-steps within a body length of the sphere, with and without avoidance.
    int contactsWith = 0, contactsBlind = 0;
    int reached = 0;
    for (const bool avoiding : {true, false}) {
        const FlockSimulation flock(avoiding ? s : blind);
        std::unique_ptr<engine::SimulationState> state = flock.initialState();
        for (int i = 0; i < 600; ++i) {
            flock.step(*state, physics_test::contextFor(flock, i));
            const auto& f = static_cast<const FlockState&>(*state);
            for (const glm::vec3& p : f.positions) {
                const float clearance = glm::length(p - sphere.center) - sphere.radius;
                ASSERT_GE(clearance, 0.0f) << "a boid is inside the sphere at step " << i;
                if (clearance < s.size) ++(avoiding ? contactsWith : contactsBlind);
            }
            if (avoiding && i == 599)
                for (const glm::vec3& p : f.positions) reached += p.x > 3.0f;
        }
    }
    EXPECT_GT(contactsBlind, 200 * 30);          // without avoidance boids scrape along the sphere...
    EXPECT_LT(contactsWith, contactsBlind / 5);  // ... with it few come that close
    EXPECT_GT(reached, 150);                     // and they get round to the far side
}

TEST(Flock, StatesAreTheSameBitsOnOneAndTwoThreadsAndRoundTrip) {
    FlockSettings s;  // every behaviour on, more boids than one chunk
    s.count = 3000;
    s.path = {{5.0f, 0.0f, 0.0f}, {-5.0f, 0.0f, 0.0f}};
    s.colliders.add(physics::PlaneCollider{glm::vec3(0.0f, -1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)});
    const FlockSimulation flock(s);
    const auto one = simulate<FlockState>(flock, 20, 1);
    const auto two = simulate<FlockState>(flock, 20, 2);
    engine::StateWriter a, b;
    one->write(a);
    two->write(b);
    ASSERT_EQ(a.bytes(), b.bytes());

    engine::StateReader reader(a.bytes().data(), a.bytes().size());
    const auto back = flock.readState(reader);
    engine::StateWriter c;
    back->write(c);
    EXPECT_EQ(c.bytes(), a.bytes());

    FlockSettings fewer = s;
    fewer.count = 10;
    engine::StateReader wrong(a.bytes().data(), a.bytes().size());
    EXPECT_THROW(FlockSimulation(fewer).readState(wrong), engine::Error);
}

TEST(Flock, TheShapeIsOneDartPerBoidAlongItsVelocity) {
    FlockSettings s = quietFlock(5);
    const FlockSimulation flock(s);
    const auto state = simulate<FlockState>(flock, 1);
    const auto shape = flock.shape(*state);
    const engine::TriangleMesh* mesh = shape->triangles();
    ASSERT_NE(mesh, nullptr);
    ASSERT_EQ(mesh->triangleCount(), 4u * 5u);
    EXPECT_NE(shape->topologyId(), 0u);
    EXPECT_EQ(flock.shape(*simulate<FlockState>(flock, 3))->topologyId(), shape->topologyId());
    for (std::size_t b = 0; b < 5; ++b) {
        // The nose (the vertex farthest along the velocity) leads the boid's position.
        const glm::vec3 forward = glm::normalize(state->velocities[b]);
        float lead = -1e9f;
        for (std::size_t v = 12 * b; v < 12 * (b + 1); ++v) lead = std::max(lead, glm::dot(mesh->positions[v] - state->positions[b], forward));
        EXPECT_NEAR(lead, 0.6f * s.size, 1e-5f);
    }
}

TEST(Flock, SettingsItCannotSimulateAreErrorsNamingTheKey) {
    const auto key = [](FlockSettings s) {
        try {
            FlockSimulation flock(std::move(s));
        } catch (const physics::InvalidSetting& e) {
            return e.key();
        }
        return std::string("none");
    };
    FlockSettings s;
    s.count = 0;
    EXPECT_EQ(key(s), "count");
    s = {};
    s.minSpeed = 5.0f;
    EXPECT_EQ(key(s), "min_speed");
    s = {};
    s.neighbourRadius = 0.0f;
    EXPECT_EQ(key(s), "neighbour_radius");
    s = {};
    s.bankLimit = 90.0f;
    EXPECT_EQ(key(s), "bank_limit");
    EXPECT_EQ(key(FlockSettings{}), "none");
}

TEST(Flock, EachBoidDrawsTheModelTurnedAndBankedWithIt) {
    // One triangle: a nose 1 m ahead (+z), a point 0.5 m to the left (+x) and one 0.2 m up (+y).
    auto model = std::make_shared<engine::TriangleMesh>();
    model->positions = {{0, 0, 1}, {0.5f, 0, 0}, {0, 0.2f, 0}};
    model->indices = {0, 1, 2};
    FlockSettings s = quietFlock(40);
    s.cohesion = 1.0f;  // turning boids, so that they bank
    s.model = model;
    const FlockSimulation flock(s);
    const auto state = simulate<FlockState>(flock, 30);
    const auto shape = flock.shape(*state);
    const engine::TriangleMesh& mesh = *shape->triangles();
    ASSERT_EQ(mesh.positions.size(), 3u * 40u);
    ASSERT_EQ(mesh.triangleCount(), 40u);
    float largestBank = 0.0f;
    for (std::size_t i = 0; i < 40; ++i) {
        const glm::vec3 x = state->positions[i], forward = glm::normalize(state->velocities[i]);
        const glm::vec3 nose = mesh.positions[3 * i] - x, left = mesh.positions[3 * i + 1] - x, up = mesh.positions[3 * i + 2] - x;
        // Rigid: lengths kept, the nose along the velocity, the three at right angles and right-handed.
        EXPECT_NEAR(glm::distance(nose, forward), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::length(left), 0.5f, 1e-5f);
        EXPECT_NEAR(glm::length(up), 0.2f, 1e-5f);
        EXPECT_NEAR(glm::dot(left, up), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(left, forward), 0.0f, 1e-5f);
        EXPECT_GT(glm::dot(glm::cross(left, up), forward), 0.0f);
        // Banked: the up point leaves the vertical plane of the heading by the bank angle.
        const glm::vec3 level = glm::normalize(glm::vec3(0, 1, 0) - forward.y * forward);
        largestBank = std::max(largestBank, std::acos(std::clamp(glm::dot(up / 0.2f, level), -1.0f, 1.0f)));
    }
    EXPECT_GT(largestBank, glm::radians(2.0f));
    EXPECT_EQ(shape->topologyId(), flock.shape(*simulate<FlockState>(flock, 31))->topologyId());

    // A flock of too many triangles is refused before it is drawn.
    s.count = 100000;
    model->positions.resize(3 * 200, glm::vec3(0.0f));
    model->indices.resize(3 * 200, 0);
    s.model = model;
    EXPECT_THROW(FlockSimulation{s}, physics::InvalidSetting);
}

}  // namespace

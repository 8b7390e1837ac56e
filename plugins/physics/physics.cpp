// The physics plugin: simulated geometry on the engine's simulation contract
// (docs/simulation.md). "cloth" is a mass-spring sheet, "particles" a particle system, "flock"
// a flock of boids; docs/physics.md has every key. This file only turns scene keys into
// settings; the physics and its checks are in the library (cloth.h, particles.h, flock.h,
// mass_spring.h, colliders.h), whose
// InvalidSetting errors are reported here at the key they name.

#include "cloth.h"
#include "flock.h"
#include "invalid_setting.h"
#include "particles.h"
#include "surface_colliders.h"

#include <csg/parse.h>
#include <terrain/terrain_params.h>

#include <engine/plugin.h>
#include <engine/properties.h>
#include <engine/raster.h>

#include <cmath>

namespace {

using engine::Properties;
using engine::Range;

// A list of lists of N finite numbers at `key` (whole numbers if `whole`), at most `limit` of
// them, checked before anything is allocated for them.
template <int N>
std::vector<glm::vec<N, double>> readTuples(const Properties& properties, std::string_view key, const char* expected,
                                            bool whole, std::size_t limit) {
    const engine::Value* value = properties.getValue(key);
    if (!value) throw properties.error(key, std::string("expected ") + expected);
    if (!value->isArray()) throw properties.error(key, std::string("expected ") + expected);
    if (value->items().size() > limit)
        throw properties.error(key, std::to_string(value->items().size()) + " items; at most " + std::to_string(limit));
    std::vector<glm::vec<N, double>> tuples;
    tuples.reserve(value->items().size());
    for (const engine::Value& item : value->items()) {
        bool valid = item.isArray() && item.items().size() == std::size_t(N);
        glm::vec<N, double> tuple(0.0);
        for (int k = 0; valid && k < N; ++k) {
            valid = item.items()[std::size_t(k)].isNumber();
            if (valid) tuple[k] = item.items()[std::size_t(k)].asNumber();
            valid = valid && std::abs(tuple[k]) < 1e30 && (!whole || (tuple[k] == std::floor(tuple[k]) && tuple[k] >= 0.0));
        }
        if (!valid)
            throw properties.error(key, "item " + std::to_string(tuples.size()) + ": expected " + expected);
        tuples.push_back(tuple);
    }
    return tuples;
}

// {"type": "terrain", the terrain.fractal geometry's generator keys, "extent", "center"}.
std::shared_ptr<const physics::HeightFieldCollider> readTerrainCollider(const Properties& collider) {
    const float extent = collider.get<float>("extent", 64.0f, Range::positive());
    const glm::vec3 center = collider.get<glm::vec3>("center", glm::vec3(0.0f));
    const terrain::HeightFieldConfig config = terrain::readHeightFieldConfig(collider);
    terrain::HeightGrid grid = terrain::buildHeightGrid(config, collider);  // with its sea level
    return std::make_shared<physics::HeightFieldCollider>(std::move(grid), extent, center);
}

// {"type": "mesh", "positions": [[x, y, z], ...], "triangles": [[i, j, k], ...]}, closed.
std::shared_ptr<const physics::MeshCollider> readMeshCollider(const Properties& collider) {
    constexpr std::size_t limit = 1u << 22;
    std::vector<glm::vec3> positions;
    for (const glm::dvec3& p : readTuples<3>(collider, "positions", "a list of points [x, y, z] (m)", false, limit))
        positions.emplace_back(p);
    std::vector<std::uint32_t> indices;
    for (const glm::dvec3& t : readTuples<3>(collider, "triangles", "a list of vertex indices [i, j, k]", true, limit))
        for (int k = 0; k < 3; ++k) indices.push_back(std::uint32_t(std::min(t[k], double(limit))));
    try {
        return std::make_shared<physics::MeshCollider>(std::move(positions), std::move(indices));
    } catch (const engine::Error& e) {
        throw collider.error("triangles", e.what());
    }
}

physics::Colliders readColliders(const Properties& properties, engine::HostServices& services) {
    physics::Colliders colliders;
    for (const Properties& collider : properties.getObjectArray("colliders")) {
        const std::string type = collider.getEnum("type", "plane", {"plane", "sphere", "csg", "terrain", "mesh"});
        if (type == "plane") {
            const glm::vec3 normal = collider.get<glm::vec3>("normal", glm::vec3(0.0f, 1.0f, 0.0f));
            if (!(glm::length(normal) > 0.0f)) throw collider.error("normal", "a plane's normal must not be zero");
            colliders.add(physics::PlaneCollider{collider.get<glm::vec3>("point", glm::vec3(0.0f)), normal});
        } else if (type == "sphere") {
            colliders.add(physics::SphereCollider{collider.get<glm::vec3>("center", glm::vec3(0.0f)),
                                                  collider.get<float>("radius", 1.0f, Range::positive())});
        } else if (type == "terrain") {
            colliders.add(readTerrainCollider(collider));
        } else if (type == "mesh") {
            colliders.add(readMeshCollider(collider));
        } else {
            colliders.add(csg::readSolid(collider, services).solid);
        }
    }
    return colliders;
}

std::vector<glm::ivec2> readPinned(const Properties& properties) {
    std::vector<glm::ivec2> pinned;
    const engine::Value* value = properties.getValue("pinned");
    if (!value) return pinned;
    const char* expected = "a list of grid coordinates [column, row] of whole numbers";
    if (!value->isArray()) throw properties.error("pinned", std::string("expected ") + expected);
    for (const engine::Value& item : value->items()) {
        const bool pair = item.isArray() && item.items().size() == 2 && item.items()[0].isNumber() && item.items()[1].isNumber();
        if (!pair) throw properties.error("pinned", std::string("expected ") + expected);
        const double column = item.items()[0].asNumber(), row = item.items()[1].asNumber();
        // Beyond the grid's limit, so that the cast is defined; the range is checked with the grid.
        const double limit = 2.0 * physics::ClothSimulation::kMaxResolution;
        if (column != std::floor(column) || row != std::floor(row) || std::abs(column) > limit || std::abs(row) > limit)
            throw properties.error("pinned", "[" + std::to_string(column) + ", " + std::to_string(row) +
                                                 "] is not a vertex of the grid (" + expected + ")");
        pinned.emplace_back(int(column), int(row));
    }
    return pinned;
}

// "mesh": {"positions": [[x, y, z], ...], "triangles": [[i, j, k], ...], "uvs": [[u, v], ...]}.
std::shared_ptr<const physics::ClothMesh> readClothMesh(const Properties& cloth) {
    const Properties p = cloth.getObject("mesh");
    constexpr std::size_t vertexLimit = physics::ClothSimulation::kMaxMeshVertices;
    auto mesh = std::make_shared<physics::ClothMesh>();
    for (const glm::dvec3& position : readTuples<3>(p, "positions", "a list of points [x, y, z] (m)", false, vertexLimit))
        mesh->positions.emplace_back(position);
    for (const glm::dvec3& triangle : readTuples<3>(p, "triangles", "a list of vertex indices [i, j, k]", true, 2 * vertexLimit)) {
        // Beyond any vertex index, so that the cast is defined; the range is checked with the mesh.
        const glm::dvec3 index = glm::min(triangle, glm::dvec3(double(vertexLimit)));
        mesh->triangles.emplace_back(index);
    }
    if (p.has("uvs"))
        for (const glm::dvec2& uv : readTuples<2>(p, "uvs", "a list of texture coordinates [u, v]", false, vertexLimit))
            mesh->uvs.emplace_back(uv);
    return mesh;
}

// A mesh cloth's "pinned": vertex indices.
std::vector<std::uint32_t> readPinnedVertices(const Properties& properties) {
    std::vector<std::uint32_t> pinned;
    const engine::Value* value = properties.getValue("pinned");
    if (!value) return pinned;
    const char* expected = "a list of the mesh's vertex indices (whole numbers from 0)";
    if (!value->isArray()) throw properties.error("pinned", std::string("expected ") + expected);
    for (const engine::Value& item : value->items()) {
        const double index = item.isNumber() ? item.asNumber() : -1.0;
        if (!(index >= 0.0) || index != std::floor(index)) throw properties.error("pinned", std::string("expected ") + expected);
        // Beyond any vertex index, so that the cast is defined; the range is checked with the mesh.
        pinned.push_back(std::uint32_t(std::min(index, double(physics::ClothSimulation::kMaxMeshVertices))));
    }
    return pinned;
}

physics::ClothSettings readClothSettings(const Properties& p, engine::HostServices& services) {
    physics::ClothSettings s;
    if (p.has("mesh")) {
        for (const char* key : {"resolution", "size", "plane", "center", "shear_stiffness"})
            if (p.has(key)) throw p.error(key, std::string(key) + " is not used with a mesh (the mesh is the cloth at rest)");
        s.mesh = readClothMesh(p);
        s.pinnedVertices = readPinnedVertices(p);
    } else {
        s.resolution = p.get<glm::ivec2>("resolution", s.resolution, Range{2, physics::ClothSimulation::kMaxResolution});
        s.size = p.get<glm::vec2>("size", s.size, Range::positive());
        s.plane = p.getEnum("plane", "xz", {"xz", "xy"}) == "xz" ? physics::ClothSettings::Plane::XZ : physics::ClothSettings::Plane::XY;
        s.center = p.get<glm::vec3>("center", s.center);
        s.pinned = readPinned(p);
        s.shearStiffness = p.get<float>("shear_stiffness", s.shearStiffness, Range::nonNegative());
    }
    s.mass = p.get<float>("mass", s.mass, Range::positive());
    s.stretchStiffness = p.get<float>("stretch_stiffness", s.stretchStiffness, Range::nonNegative());
    s.bendStiffness = p.get<float>("bend_stiffness", s.bendStiffness, Range::nonNegative());
    s.damping = p.get<float>("damping", s.damping, Range::nonNegative());
    s.gravity = p.get<glm::vec3>("gravity", s.gravity);
    s.wind = p.get<glm::vec3>("wind", s.wind);
    s.gust = p.get<float>("gust", s.gust, Range::nonNegative());
    s.gustPeriod = p.get<float>("gust_period", s.gustPeriod, Range::positive());
    s.drag = p.get<float>("drag", s.drag, Range::nonNegative());
    s.lift = p.get<float>("lift", s.lift, Range::nonNegative());
    s.timeStep = p.get<double>("time_step", s.timeStep, Range::positive());
    s.substeps = p.get<int>("substeps", s.substeps, Range{1, 10000});
    const std::string integrator = p.getEnum("integrator", "symplectic_euler", {"symplectic_euler", "explicit_euler", "implicit_euler"});
    s.integrator = integrator == "symplectic_euler" ? physics::Integrator::SymplecticEuler
                   : integrator == "explicit_euler" ? physics::Integrator::ExplicitEuler
                                                    : physics::Integrator::ImplicitEuler;
    s.conjugateGradient.tolerance = p.get<double>("cg_tolerance", s.conjugateGradient.tolerance, Range{0.0, 1.0, true});
    s.conjugateGradient.maxIterations =
        p.get<int>("cg_iterations", s.conjugateGradient.maxIterations, Range{1, physics::ClothSimulation::kMaxConjugateGradientIterations});
    s.strainLimit = p.get<float>("strain_limit", s.strainLimit, Range::nonNegative());
    s.strainIterations = p.get<int>("strain_iterations", s.strainIterations, Range{0, 1000});
    s.colliders = readColliders(p, services);
    s.thickness = p.get<float>("thickness", s.thickness, Range::nonNegative());
    s.friction = p.get<float>("friction", s.friction, Range::nonNegative());
    s.selfCollision = p.get<bool>("self_collision", s.selfCollision);
    s.startTime = p.get<double>("start_time", s.startTime);
    return s;
}

std::shared_ptr<engine::Geometry> createCloth(const Properties& properties, engine::HostServices& services) {
    try {
        return std::make_shared<engine::SimulatedGeometry>(
            std::make_shared<physics::ClothSimulation>(readClothSettings(properties, services)));
    } catch (const physics::InvalidSetting& e) {
        throw properties.error(e.key(), e.what());
    }
}

// The triangles of a geometry given inline at `key` ({"type": "mesh", "file": ...}), made by
// whichever plugin serves its type, at time 0; a procedural shape gives its rasterizer's mesh.
engine::TriangleMesh readInlineMesh(const Properties& p, const std::string& key, engine::HostServices& services) {
    const Properties object = p.getObject(key);
    const std::string type = object.getRequired<std::string>("type");
    const auto geometry = services.create<engine::Geometry>(type, object);
    const auto shape = geometry ? geometry->evaluate(0.0) : nullptr;
    if (shape && shape->triangles()) return *shape->triangles();
    if (const engine::RasterShape* raster = shape ? engine::rasterShape(*shape) : nullptr) return raster->tessellate(1e-3f);
    throw p.error(key, "the " + type + " geometry gives no triangles");
}

physics::ParticleSettings readParticleSettings(const Properties& p, engine::HostServices& services) {
    using Emitter = physics::ParticleSettings::Emitter;
    physics::ParticleSettings s;
    const std::string emitter = p.getEnum("emitter", "point", {"point", "disk", "mesh", "solid"});
    s.emitter = emitter == "point" ? Emitter::Point : emitter == "disk" ? Emitter::Disk : emitter == "mesh" ? Emitter::Mesh : Emitter::Solid;
    if (s.emitter == Emitter::Mesh) s.surface = std::make_shared<physics::SurfaceSampler>(readInlineMesh(p, "mesh", services));
    if (s.emitter == Emitter::Solid) s.volume = std::make_shared<physics::VolumeSampler>(csg::readSolid(p, services).solid);
    s.position = p.get<glm::vec3>("position", s.position);
    s.direction = p.get<glm::vec3>("direction", s.direction);
    s.emitterRadius = p.get<float>("emitter_radius", s.emitterRadius, Range::nonNegative());
    s.rate = p.get<float>("rate", s.rate, Range::nonNegative());
    s.speed = p.get<float>("speed", s.speed, Range::nonNegative());
    s.speedJitter = p.get<float>("speed_jitter", s.speedJitter, Range::unit());
    s.spread = p.get<float>("spread", s.spread, Range{0.0, 180.0});
    s.lifetime = p.get<float>("lifetime", s.lifetime, Range::positive());
    s.lifetimeJitter = p.get<float>("lifetime_jitter", s.lifetimeJitter, Range::unit());
    s.seed = std::uint64_t(p.get<int>("seed", int(s.seed), Range::nonNegative()));
    s.maxParticles = p.get<int>("max_particles", s.maxParticles, Range{0, physics::ParticleSimulation::kMaxParticles});
    s.gravity = p.get<glm::vec3>("gravity", s.gravity);
    s.wind = p.get<glm::vec3>("wind", s.wind);
    s.vortex.speed = p.get<float>("vortex", s.vortex.speed);
    s.vortex.center = p.get<glm::vec3>("vortex_center", s.vortex.center);
    s.vortex.axis = p.get<glm::vec3>("vortex_axis", s.vortex.axis);
    s.vortex.coreRadius = p.get<float>("vortex_radius", s.vortex.coreRadius, Range::positive());
    const float turbulence = p.get<float>("turbulence", 0.0f, Range::nonNegative());
    const float turbulenceScale = p.get<float>("turbulence_scale", 1.0f, Range::positive());
    s.turbulence = physics::CurlNoise(turbulence, turbulenceScale, s.seed);
    s.drag = p.get<float>("drag", s.drag, Range::nonNegative());
    s.attractor = p.get<glm::vec3>("attractor", s.attractor);
    s.attraction = p.get<float>("attraction", s.attraction);
    s.colliders = readColliders(p, services);
    s.response.restitution = p.get<float>("restitution", s.response.restitution, Range::unit());
    s.response.friction = p.get<float>("friction", s.response.friction, Range::nonNegative());
    s.radius = p.get<float>("radius", s.radius, Range::positive());
    s.endRadius = p.getOptional<float>("end_radius", Range::positive());
    s.color = p.getColor("color", s.color);
    if (p.has("end_color")) s.endColor = p.getColor("end_color", s.color);
    s.timeStep = p.get<double>("time_step", s.timeStep, Range::positive());
    s.startTime = p.get<double>("start_time", s.startTime);
    return s;
}

std::shared_ptr<engine::Geometry> createParticles(const Properties& properties, engine::HostServices& services) {
    try {
        return std::make_shared<engine::SimulatedGeometry>(
            std::make_shared<physics::ParticleSimulation>(readParticleSettings(properties, services)));
    } catch (const physics::InvalidSetting& e) {
        throw properties.error(e.key(), e.what());
    }
}

// "path": a list of points [x, y, z]; "goal": one point, a path of one waypoint.
std::vector<glm::vec3> readPath(const Properties& properties) {
    if (properties.has("goal") && properties.has("path")) throw properties.error("goal", "give one of goal and path");
    if (properties.has("goal")) return {properties.getRequired<glm::vec3>("goal")};
    std::vector<glm::vec3> path;
    const engine::Value* value = properties.getValue("path");
    if (!value) return path;
    const char* expected = "a non-empty list of points [x, y, z]";
    if (!value->isArray() || value->items().empty()) throw properties.error("path", std::string("expected ") + expected);
    for (const engine::Value& item : value->items()) {
        const bool point = item.isArray() && item.items().size() == 3 && item.items()[0].isNumber() && item.items()[1].isNumber() &&
                           item.items()[2].isNumber();
        if (!point) throw properties.error("path", std::string("expected ") + expected);
        const glm::dvec3 p(item.items()[0].asNumber(), item.items()[1].asNumber(), item.items()[2].asNumber());
        if (!glm::all(glm::lessThan(glm::abs(p), glm::dvec3(1e30))))
            throw properties.error("path", "a waypoint's coordinates must be finite numbers");
        path.emplace_back(p);
    }
    return path;
}

physics::FlockSettings readFlockSettings(const Properties& p, engine::HostServices& services) {
    physics::FlockSettings s;
    s.count = p.get<int>("count", s.count, Range{1, physics::FlockSimulation::kMaxBoids});
    s.center = p.get<glm::vec3>("center", s.center);
    s.extent = p.get<glm::vec3>("extent", s.extent, Range::nonNegative());
    s.seed = std::uint64_t(p.get<int>("seed", int(s.seed), Range::nonNegative()));
    s.speed = p.get<float>("speed", s.speed, Range::nonNegative());
    s.minSpeed = p.get<float>("min_speed", s.minSpeed, Range::nonNegative());
    s.maxSpeed = p.get<float>("max_speed", s.maxSpeed, Range::positive());
    s.maxAcceleration = p.get<float>("max_acceleration", s.maxAcceleration, Range::nonNegative());
    s.neighbourRadius = p.get<float>("neighbour_radius", s.neighbourRadius, Range::positive());
    s.separationRadius = p.get<float>("separation_radius", s.separationRadius, Range::nonNegative());
    s.separation = p.get<float>("separation", s.separation, Range::nonNegative());
    s.alignment = p.get<float>("alignment", s.alignment, Range::nonNegative());
    s.cohesion = p.get<float>("cohesion", s.cohesion, Range::nonNegative());
    s.path = readPath(p);
    s.pathRadius = p.get<float>("path_radius", s.pathRadius, Range::positive());
    s.loopPath = p.get<bool>("loop_path", s.loopPath);
    s.goal = p.get<float>("goal_weight", s.goal, Range::nonNegative());
    s.colliders = readColliders(p, services);
    s.lookAhead = p.get<float>("look_ahead", s.lookAhead, Range::nonNegative());
    s.avoidance = p.get<float>("avoidance", s.avoidance, Range::nonNegative());
    s.size = p.get<float>("size", s.size, Range::positive());
    s.bankLimit = p.get<float>("bank_limit", s.bankLimit, Range{0.0, 89.0});
    if (p.has("model")) s.model = std::make_shared<const engine::TriangleMesh>(readInlineMesh(p, "model", services));
    s.timeStep = p.get<double>("time_step", s.timeStep, Range::positive());
    s.startTime = p.get<double>("start_time", s.startTime);
    return s;
}

std::shared_ptr<engine::Geometry> createFlock(const Properties& properties, engine::HostServices& services) {
    try {
        return std::make_shared<engine::SimulatedGeometry>(std::make_shared<physics::FlockSimulation>(readFlockSettings(properties, services)));
    } catch (const physics::InvalidSetting& e) {
        throw properties.error(e.key(), e.what());
    }
}

void registerTypes(engine::Registrar& registrar) {
    registrar.uses<engine::Simulation>();
    registrar.uses<engine::RasterShape>();
    registrar.add<engine::Geometry>("particles", "a simulated particle system {emitter, rate, lifetime, speed, spread, colliders, ...}",
                                    &createParticles);
    registrar.add<engine::Geometry>("cloth", "a simulated mass-spring sheet {resolution, size, pinned, wind, colliders, ...}",
                                    &createCloth);
    registrar.add<engine::Geometry>("flock", "a simulated flock of boids {count, separation, alignment, cohesion, path, colliders, ...}",
                                    &createFlock);
}

}  // namespace

ENGINE_PLUGIN("physics", "Simulated cloth (mass-spring sheets), particle systems and flocks", registerTypes)

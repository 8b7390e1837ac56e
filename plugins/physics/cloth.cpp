#include "cloth.h"

#include "cloth_sheet.h"
#include "invalid_setting.h"
#include "self_collision.h"

#include <engine/math.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

namespace physics {

namespace {

constexpr std::size_t kElementsPerChunk = 1024;  // vertices or triangles

const char* integratorName(Integrator integrator) {
    switch (integrator) {
    case Integrator::SymplecticEuler: return "symplectic_euler";
    case Integrator::ExplicitEuler: return "explicit_euler";
    case Integrator::ImplicitEuler: return "implicit_euler";
    }
    return "?";
}

}  // namespace

void ClothState::write(engine::StateWriter& writer) const {
    writer.writeArray(positions);
    writer.writeArray(velocities);
}

ClothSimulation::ClothSimulation(ClothSettings settings)
    : ClothSimulation(settings, settings.mesh ? meshSheet(settings) : gridSheet(settings)) {}

ClothSimulation::ClothSimulation(const ClothSettings& settings, ClothSheet sheet)
    : settings_(settings),
      system_(std::move(sheet.masses), std::move(sheet.springs), std::move(sheet.pinned)),
      structuralCount_(sheet.structuralCount),
      restPositions_(std::move(sheet.positions)),
      uvs_(std::move(sheet.uvs)),
      indices_(std::move(sheet.indices)),
      topologyId_(engine::newTopologyId()) {
    if (settings_.substeps < 1) throw InvalidSetting("substeps", "at least 1 substep per step");
    const ConjugateGradientSettings& cg = settings_.conjugateGradient;
    if (!(cg.tolerance > 0.0 && cg.tolerance < 1.0))
        throw InvalidSetting("cg_tolerance", "the conjugate gradients' relative tolerance must be in (0, 1); got " +
                                                 std::to_string(cg.tolerance));
    if (cg.maxIterations < 1 || cg.maxIterations > kMaxConjugateGradientIterations)
        throw InvalidSetting("cg_iterations", "the conjugate gradients take 1 to " +
                                                  std::to_string(kMaxConjugateGradientIterations) + " iterations; got " +
                                                  std::to_string(cg.maxIterations));
    const double h = settings_.timeStep / settings_.substeps;
    const double bound = system_.stableStep(settings_.integrator, settings_.damping);
    if (h > bound) {
        const double needed = std::ceil(settings_.timeStep / bound);
        throw InvalidSetting("substeps", "time_step / substeps = " + std::to_string(h) + " s is above the stability bound " +
                                             std::to_string(bound) + " s of " + integratorName(settings_.integrator) +
                                             " for these springs and masses (docs/physics.md)" +
                                             (std::isfinite(needed) && needed < 1e9
                                                  ? "; use at least " + std::to_string(std::int64_t(needed)) + " substeps"
                                                  : std::string("; add damping")));
    }
    const float density = settings_.mass / sheet.area;
    // How fast the air's force on a triangle changes with its velocity, per area: drag along
    // the normal at most drag; lift, of size |u| sin(a) cos(a), at most sqrt(5) / 2 lift (its
    // derivative along u is at most 1/2, across u at most 1, at right angles). A relative
    // velocity change beyond 1 per substep would reverse the motion within it.
    const float airRate = float(h) * (settings_.drag + 1.1180340f * settings_.lift) / density;
    if (airRate > 1.0f)
        throw InvalidSetting(float(h) * settings_.drag / density > 1.0f ? "drag" : "lift",
                             "(drag + 1.118 lift) / (mass per area) * time_step / substeps = " + std::to_string(airRate) +
                                 " is above 1: the air would reverse the sheet's motion within a substep; use more substeps");

    orderLimitedSprings(structuralCount_ + sheet.shearCount, sheet.flat);
    firstTriangle_.assign(restPositions_.size() + 1, 0);
    for (std::uint32_t v : indices_) ++firstTriangle_[v + 1];
    for (std::size_t i = 0; i < restPositions_.size(); ++i) firstTriangle_[i + 1] += firstTriangle_[i];
    vertexTriangles_.resize(indices_.size());
    std::vector<std::uint32_t> filled(firstTriangle_.begin(), firstTriangle_.end() - 1);
    for (std::size_t corner = 0; corner < indices_.size(); ++corner)
        vertexTriangles_[filled[indices_[corner]]++] = std::uint32_t(corner / 3);
    restNormals_ = vertexNormals(restPositions_, glm::vec3(0.0f, 1.0f, 0.0f));
    if (settings_.selfCollision) checkSelfCollisionAtRest(indices_, restPositions_, settings_.thickness);
}

std::vector<glm::vec3> ClothSimulation::vertexNormals(const std::vector<glm::vec3>& positions, const glm::vec3& fallback) const {
    // Smooth normals: each vertex's area-weighted sum of its triangles' normals.
    std::vector<glm::vec3> areaNormals(indices_.size() / 3);
    for (std::size_t t = 0; t < areaNormals.size(); ++t) {
        const glm::vec3 a = positions[indices_[3 * t]], b = positions[indices_[3 * t + 1]], c = positions[indices_[3 * t + 2]];
        areaNormals[t] = glm::cross(b - a, c - a);
    }
    std::vector<glm::vec3> normals(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        glm::vec3 sum(0.0f);
        for (std::uint32_t n = firstTriangle_[i]; n < firstTriangle_[i + 1]; ++n) sum += areaNormals[vertexTriangles_[n]];
        const float length = glm::length(sum);
        // A vertex whose triangles have collapsed keeps the rest normal.
        normals[i] = length > 0.0f ? sum / length : (restNormals_.empty() ? fallback : restNormals_[i]);
    }
    return normals;
}

void ClothSimulation::orderLimitedSprings(std::size_t count, bool flat) {
    // Breadth-first hops from the pinned vertices over the limited springs.
    const std::vector<Spring>& springs = system_.springs();
    const std::size_t vertices = system_.size();
    std::vector<std::vector<std::uint32_t>> neighbours(vertices);
    for (std::size_t s = 0; s < count; ++s) {
        neighbours[springs[s].a].push_back(springs[s].b);
        neighbours[springs[s].b].push_back(springs[s].a);
    }
    constexpr std::uint32_t kUnreached = 0xFFFFFFFFu;  // no pin: hops equal, ends share corrections
    std::vector<std::uint32_t> hops(vertices, kUnreached), queue;
    for (std::size_t i = 0; i < vertices; ++i)
        if (system_.pinned(i)) {
            hops[i] = 0;
            queue.push_back(std::uint32_t(i));
        }
    for (std::size_t next = 0; next < queue.size(); ++next)
        for (std::uint32_t n : neighbours[queue[next]])
            if (hops[n] == kUnreached) {
                hops[n] = hops[queue[next]] + 1;
                queue.push_back(n);
            }
    for (std::size_t s = 0; s < count; ++s) {
        const bool pinnedA = system_.pinned(springs[s].a), pinnedB = system_.pinned(springs[s].b);
        if (pinnedA && pinnedB) continue;
        limited_.push_back({std::uint32_t(s), pinnedA ? 0.0f : (pinnedB ? 1.0f : 0.5f)});
    }
    std::stable_sort(limited_.begin(), limited_.end(), [&](const LimitedSpring& x, const LimitedSpring& y) {
        return std::min(hops[springs[x.spring].a], hops[springs[x.spring].b]) <
               std::min(hops[springs[y.spring].a], hops[springs[y.spring].b]);
    });
    // Each free vertex is tethered to its nearest pin, at its rest distance along the sheet.
    if (settings_.strainIterations == 0) return;
    std::vector<std::uint32_t> pins;
    for (std::size_t i = 0; i < vertices; ++i)
        if (system_.pinned(i)) pins.push_back(std::uint32_t(i));
    if (pins.empty()) return;
    if (flat) {
        // A straight line between two vertices of a flat sheet lies in it: their distance is
        // the shortest way along the sheet.
        for (std::size_t i = 0; i < vertices; ++i) {
            if (system_.pinned(i)) continue;
            std::uint32_t nearest = pins.front();
            for (std::uint32_t pin : pins)
                if (glm::distance(restPositions_[i], restPositions_[pin]) < glm::distance(restPositions_[i], restPositions_[nearest]))
                    nearest = pin;
            tethers_.push_back({std::uint32_t(i), nearest,
                                (1.0f + settings_.strainLimit) * glm::distance(restPositions_[i], restPositions_[nearest])});
        }
        return;
    }
    // A curved sheet: the shortest path along the limited springs (Dijkstra from every pin at
    // once), which is never shorter than the way along the surface, so the tether never pulls
    // a vertex that the springs' limits allow. Ties go to the lower vertex index.
    std::vector<float> distance(vertices, std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> nearestPin(vertices, 0);
    using Entry = std::pair<float, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    for (std::uint32_t pin : pins) {
        distance[pin] = 0.0f;
        nearestPin[pin] = pin;
        open.push({0.0f, pin});
    }
    while (!open.empty()) {
        const auto [reached, vertex] = open.top();
        open.pop();
        if (reached > distance[vertex]) continue;
        for (std::uint32_t n : neighbours[vertex]) {
            const float through = reached + glm::distance(restPositions_[vertex], restPositions_[n]);
            if (through < distance[n]) {
                distance[n] = through;
                nearestPin[n] = nearestPin[vertex];
                open.push({through, n});
            }
        }
    }
    for (std::size_t i = 0; i < vertices; ++i)
        if (!system_.pinned(i) && std::isfinite(distance[i]))
            tethers_.push_back({std::uint32_t(i), nearestPin[i], (1.0f + settings_.strainLimit) * distance[i]});
}

std::unique_ptr<engine::SimulationState> ClothSimulation::initialState() const {
    auto state = std::make_unique<ClothState>();
    state->positions = restPositions_;
    state->velocities.assign(restPositions_.size(), glm::vec3(0.0f));
    return state;
}

void ClothSimulation::step(engine::SimulationState& base, const engine::StepContext& context) const {
    auto& state = static_cast<ClothState&>(base);
    Scratch scratch;
    const double h = context.timeStep / settings_.substeps;
    for (int s = 0; s < settings_.substeps; ++s) substep(state, context.time + s * h, scratch, context);
}

void ClothSimulation::substep(ClothState& state, double time, Scratch& scratch, const engine::StepContext& context) const {
    const float h = float(settings_.timeStep / settings_.substeps);
    system_.springForces(state.positions, scratch.forces, context);
    const float gust = 1.0f + settings_.gust * std::sin(engine::kTwoPi * float(time / settings_.gustPeriod));
    addWindDrag(state, settings_.wind * gust, scratch, context);
    scratch.startPositions = state.positions;
    if (settings_.integrator == Integrator::ImplicitEuler)
        scratch.implicitEuler.step(system_, state.positions, state.velocities, scratch.forces, settings_.damping, h,
                                   settings_.conjugateGradient, context);
    else
        system_.advance(settings_.integrator, state.positions, state.velocities, scratch.forces, settings_.damping, h, context);
    limitStrain(state, h);
    if (settings_.selfCollision)
        repelSelfCollisions(system_, indices_, state.positions, state.velocities, scratch.startPositions, settings_.thickness, h);
    if (settings_.colliders.empty()) return;
    const ContactResponse response{0.0f, settings_.friction};
    forChunks(context, state.positions.size(), kElementsPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
            if (!system_.pinned(i))
                settings_.colliders.resolve(state.positions[i], state.velocities[i], scratch.startPositions[i],
                                            settings_.thickness, response);
    });
}

void ClothSimulation::addWindDrag(const ClothState& state, glm::vec3 wind, Scratch& scratch,
                                  const engine::StepContext& context) const {
    // Gravity, then each triangle's drag spread over its corners: triangles first (each
    // writes its own slot), then every vertex gathers from its triangles, so that the sums
    // do not depend on the threads.
    const std::size_t triangles = indices_.size() / 3;
    scratch.triangleForces.resize(triangles);
    const bool windy = settings_.drag > 0.0f || settings_.lift > 0.0f;
    if (windy)
        forChunks(context, triangles, kElementsPerChunk, [&](std::size_t begin, std::size_t end) {
            for (std::size_t t = begin; t < end; ++t) {
                const std::uint32_t a = indices_[3 * t], b = indices_[3 * t + 1], c = indices_[3 * t + 2];
                // Half the cross product: the triangle's area times its unit normal.
                const glm::vec3 areaNormal = 0.5f * glm::cross(state.positions[b] - state.positions[a],
                                                               state.positions[c] - state.positions[a]);
                const float area = glm::length(areaNormal);
                const glm::vec3 velocity = (state.velocities[a] + state.velocities[b] + state.velocities[c]) / 3.0f;
                scratch.triangleForces[t] = area > 0.0f ? airForce(wind - velocity, areaNormal / area, area) / 3.0f : glm::vec3(0.0f);
            }
        });
    forChunks(context, state.positions.size(), kElementsPerChunk, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            glm::vec3 force = scratch.forces[i] + system_.mass(i) * settings_.gravity;
            if (windy)
                for (std::uint32_t n = firstTriangle_[i]; n < firstTriangle_[i + 1]; ++n)
                    force += scratch.triangleForces[vertexTriangles_[n]];
            scratch.forces[i] = force;
        }
    });
}

glm::vec3 ClothSimulation::airForce(const glm::vec3& air, const glm::vec3& normal, float area) const {
    // Drag along the normal, from the air's normal component; lift across the air, in the
    // plane of the air and the normal: (u . n) n_perp with n_perp = n - (n . u) u / |u|^2,
    // of size |u| sin(a) cos(a) for the angle of attack a (a flat plate's), pointing to the side
    // the air pushes the sheet to. Both are the same for either side's normal.
    const float normalAir = glm::dot(air, normal);
    glm::vec3 force = (settings_.drag * area * normalAir) * normal;
    const float speedSquared = glm::dot(air, air);
    if (settings_.lift > 0.0f && speedSquared > 0.0f)
        force += (settings_.lift * area * normalAir) * (normal - (normalAir / speedSquared) * air);
    return force;
}

void ClothSimulation::limitStrain(ClothState& state, float h) const {
    // Provot's deformation constraint, as Gauss-Seidel passes in a fixed order (outwards from
    // the pins): each over-stretched spring is shortened below its limit by moving its ends
    // towards each other by their shares, and the moved ends' velocities take the displacement
    // over the substep, as if they had moved there. Sequential, so the same on any thread count.
    if (settings_.strainIterations == 0) return;
    // A spring longer than its limit is shortened a little further, to 95% of the stretch the
    // limit allows: the slack lets the passes end (no spring over its limit, exactly) after a
    // few passes instead of creeping towards the limit.
    const float longest = 1.0f + settings_.strainLimit;
    const float target = 1.0f + 0.95f * settings_.strainLimit;
    for (const Tether& tether : tethers_) {
        const glm::vec3 d = state.positions[tether.vertex] - state.positions[tether.pin];
        const float lengthSquared = glm::dot(d, d);
        if (lengthSquared <= tether.longest * tether.longest) continue;
        const glm::vec3 move = (tether.longest / std::sqrt(lengthSquared) - 1.0f) * d;
        state.positions[tether.vertex] += move;
        state.velocities[tether.vertex] += move / h;
    }
    const std::vector<Spring>& springs = system_.springs();
    for (int pass = 0; pass < settings_.strainIterations; ++pass) {
        bool corrected = false;
        for (const LimitedSpring& entry : limited_) {
            const Spring& spring = springs[entry.spring];
            const glm::vec3 d = state.positions[spring.b] - state.positions[spring.a];
            const float lengthSquared = glm::dot(d, d);
            const float limit = longest * spring.restLength;
            if (lengthSquared <= limit * limit) continue;
            corrected = true;
            const float length = std::sqrt(lengthSquared);
            const glm::vec3 excess = ((length - target * spring.restLength) / length) * d;
            const glm::vec3 moveA = entry.shareA * excess, moveB = (entry.shareA - 1.0f) * excess;
            state.positions[spring.a] += moveA;
            state.velocities[spring.a] += moveA / h;
            state.positions[spring.b] += moveB;
            state.velocities[spring.b] += moveB / h;
        }
        if (!corrected) break;
    }
}

float ClothSimulation::maxStructuralStrain(const ClothState& state) const {
    float largest = 0.0f;
    for (std::size_t s = 0; s < structuralCount_; ++s) {
        const Spring& spring = system_.springs()[s];
        largest = std::max(largest, glm::length(state.positions[spring.b] - state.positions[spring.a]) / spring.restLength - 1.0f);
    }
    return largest;
}

std::unique_ptr<engine::SimulationState> ClothSimulation::readState(engine::StateReader& reader) const {
    auto state = std::make_unique<ClothState>();
    state->positions = reader.readArray<glm::vec3>();
    state->velocities = reader.readArray<glm::vec3>();
    if (state->positions.size() != restPositions_.size() || state->velocities.size() != restPositions_.size())
        throw engine::Error("the state holds " + std::to_string(state->positions.size()) + " positions and " +
                            std::to_string(state->velocities.size()) + " velocities; the cloth has " +
                            std::to_string(restPositions_.size()) + " vertices");
    return state;
}

std::shared_ptr<const engine::Shape> ClothSimulation::shape(const engine::SimulationState& base) const {
    const auto& state = static_cast<const ClothState&>(base);
    engine::TriangleMesh mesh;
    mesh.positions = state.positions;
    mesh.uvs = uvs_;
    mesh.indices = indices_;
    mesh.normals = vertexNormals(mesh.positions, glm::vec3(0.0f, 1.0f, 0.0f));
    return std::make_shared<engine::MeshShape>(std::move(mesh), topologyId_);
}

}  // namespace physics

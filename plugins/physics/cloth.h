#pragma once

// Cloth as a mass-spring sheet (Provot 1995): a grid of point masses joined by structural
// springs (to the next vertex along each grid line), shear springs (along both diagonals of
// each cell) and bend springs (to the vertex after next along each grid line), with pinned
// vertices, gravity, damping and aerodynamic drag in a wind, stepped with substeps of
// symplectic (or explicit) Euler, Provot's deformation constraint to limit stretching, and
// collisions with planes, spheres and CSG solids. docs/physics.md has every setting.

#include "colliders.h"
#include "implicit_euler.h"
#include "mass_spring.h"

#include <engine/geometry.h>
#include <engine/simulation.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace physics {

struct ClothSheet;

// A triangle mesh to make a cloth from, in metres: structural springs on its edges, bend
// springs across the edges two triangles share (cloth_sheet.h).
struct ClothMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;  // vertex indices
    std::vector<glm::vec2> uvs;         // one per vertex, or none
};

// What a "cloth" geometry's keys say, in SI units; the defaults are the scene's.
struct ClothSettings {
    // The sheet at rest: resolution.x by resolution.y vertices spread over size (metres),
    // centred on `center`. In the "xz" plane u runs along +x and v along -z and the sheet faces
    // +y; in the "xy" plane u runs along +x, v along +y and it faces +z.
    enum class Plane : std::uint8_t { XZ, XY };
    glm::ivec2 resolution{16, 16};
    glm::vec2 size{1.0f, 1.0f};
    Plane plane = Plane::XZ;
    glm::vec3 center{0.0f};
    std::vector<glm::ivec2> pinned;  // grid coordinates (column, row) of vertices held still
    // A mesh instead of the grid (resolution, size, plane and center are then not used, nor
    // the shear springs: the mesh's triangles resist shear through their edges), and the
    // indices of its vertices held still.
    std::shared_ptr<const ClothMesh> mesh;
    std::vector<std::uint32_t> pinnedVertices;

    float mass = 0.2f;                // kg, the whole sheet, spread evenly over its vertices
    float stretchStiffness = 200.0f;  // N/m, each structural spring
    float shearStiffness = 50.0f;     // N/m, each shear spring
    float bendStiffness = 2.0f;       // N/m, each bend spring
    float damping = 0.1f;             // 1/s, mass-proportional
    glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // m/s^2
    // Wind (m/s) that gusts: wind (1 + gust sin(2 pi t / gustPeriod)).
    glm::vec3 wind{0.0f};
    float gust = 0.0f;
    float gustPeriod = 2.0f;  // s
    // Each triangle feels drag * area * ((wind - v) . n) n (N), spread over its corners: the
    // linear drag of air blowing against the sheet (v the triangle's mean velocity, n its normal).
    float drag = 1.0f;  // N s / m^3
    // And lift * area * ((w - v) . n) n_perp across the relative air w - v, in the plane of it
    // and n (n_perp = n - (n . (w - v)) (w - v) / |w - v|^2): a flat plate's lift, of size
    // lift * area * |w - v| sin(a) cos(a) at the angle of attack a.
    float lift = 0.0f;  // N s / m^3

    double timeStep = 1.0 / 60.0;  // s, one simulation step
    int substeps = 20;             // integrator steps per simulation step
    Integrator integrator = Integrator::SymplecticEuler;
    // The conjugate gradients of implicit Euler (implicit_euler.h): a relative residual
    // tolerance and an iteration cap per substep.
    ConjugateGradientSettings conjugateGradient;
    // Provot's deformation constraint: after each substep, structural and shear springs
    // longer than (1 + strainLimit) times their rest length are shortened to it, in passes
    // (to 95% of the allowed stretch, so that the passes end), in passes over the springs
    // until none is longer or strainIterations passes are done (0: no limiting).
    // The passes go outwards from the pinned vertices. Before them, every free vertex is kept
    // within (1 + strainLimit) times its rest distance of its nearest pinned vertex
    // (long-range attachments, Kim, Chentanez and Mueller 2012): a sheet hanging from its
    // corners would otherwise need a pass per spring between the corner and the far edge.
    float strainLimit = 0.1f;
    int strainIterations = 50;

    Colliders colliders;
    float thickness = 0.01f;  // m, the distance kept from obstacles
    float friction = 0.3f;    // Coulomb coefficient against obstacles
    // Proximity repulsion between the cloth's vertices and its triangles, to `thickness`
    // (self_collision.h), after the strain limit and before the obstacles in every substep.
    bool selfCollision = false;
    double startTime = 0.0;
};

struct ClothState final : engine::SimulationState {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> velocities;

    std::unique_ptr<engine::SimulationState> clone() const override { return std::make_unique<ClothState>(*this); }
    void write(engine::StateWriter& writer) const override;
    std::size_t byteSize() const override { return sizeof *this + 2 * positions.size() * sizeof(glm::vec3); }
};

class ClothSimulation final : public engine::Simulation {
public:
    static constexpr int kMaxResolution = 512;  // vertices per side
    static constexpr std::size_t kMaxMeshVertices = std::size_t(kMaxResolution) * kMaxResolution;
    static constexpr int kMaxConjugateGradientIterations = 10000;  // per substep

    // Throws InvalidSetting naming the key of a setting that cannot be simulated: a
    // resolution outside [2, kMaxResolution], a pinned vertex off the grid or the mesh, a
    // mesh with more than kMaxMeshVertices vertices, a triangle without area or naming a
    // vertex it does not have, a vertex in no triangle, a mass or spring
    // the MassSpringSystem refuses, a substep above the integrator's stability bound, or a
    // conjugate-gradient tolerance outside (0, 1) or iteration cap outside [1, 10000].
    explicit ClothSimulation(ClothSettings settings);

    std::string stateFormat() const override { return "physics.cloth/1"; }
    double timeStep() const override { return settings_.timeStep; }
    double startTime() const override { return settings_.startTime; }
    std::unique_ptr<engine::SimulationState> initialState() const override;
    void step(engine::SimulationState& state, const engine::StepContext& context) const override;
    std::unique_ptr<engine::SimulationState> readState(engine::StateReader& reader) const override;
    std::shared_ptr<const engine::Shape> shape(const engine::SimulationState& state) const override;

    const ClothSettings& settings() const { return settings_; }
    const MassSpringSystem& system() const { return system_; }
    std::size_t vertexIndex(int column, int row) const { return std::size_t(row) * std::size_t(settings_.resolution.x) + std::size_t(column); }
    // The largest stretch (length / rest length - 1) of the structural springs.
    float maxStructuralStrain(const ClothState& state) const;

private:
    ClothSimulation(const ClothSettings& settings, ClothSheet sheet);

    // Buffers a step reuses across its substeps (allocated per step: the simulation itself
    // stays immutable).
    struct Scratch {
        std::vector<glm::vec3> forces;
        std::vector<glm::vec3> triangleForces;
        std::vector<glm::vec3> startPositions;
        ImplicitEulerSolver implicitEuler;
    };
    void substep(ClothState& state, double time, Scratch& scratch, const engine::StepContext& context) const;
    void addWindDrag(const ClothState& state, glm::vec3 wind, Scratch& scratch, const engine::StepContext& context) const;
    // The drag and lift on a triangle of unit normal `normal` in the air `air` (the wind less
    // the triangle's velocity), newtons.
    glm::vec3 airForce(const glm::vec3& air, const glm::vec3& normal, float area) const;
    void limitStrain(ClothState& state, float h) const;
    // The first `count` springs in the order strain limiting visits them, and the tethers;
    // `flat`: the sheet is flat at rest (ClothSheet::flat).
    void orderLimitedSprings(std::size_t count, bool flat);
    // Smooth normals: each vertex's area-weighted sum of its triangles' normals (where that
    // sum is zero, the rest normal, or `fallback` while the rest normals are being made).
    std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3>& positions, const glm::vec3& fallback) const;

    ClothSettings settings_;
    MassSpringSystem system_;
    std::size_t structuralCount_ = 0;  // system_.springs() starts with the structural springs,
                                       // then the shear springs, then the bend springs
    // The structural and shear springs in the order strain limiting visits them, each with
    // the share of a correction its end `a` takes (b takes the rest).
    struct LimitedSpring {
        std::uint32_t spring;
        float shareA;
    };
    std::vector<LimitedSpring> limited_;
    struct Tether {
        std::uint32_t vertex, pin;
        float longest;  // metres
    };
    std::vector<Tether> tethers_;
    std::vector<glm::vec3> restPositions_;
    std::vector<glm::vec3> restNormals_;  // a vertex whose triangles collapse keeps its rest normal
    std::vector<glm::vec2> uvs_;
    std::vector<std::uint32_t> indices_;
    // Each vertex's triangles in compressed rows: vertexTriangles_[firstTriangle_[i] .. firstTriangle_[i + 1]).
    std::vector<std::uint32_t> firstTriangle_;
    std::vector<std::uint32_t> vertexTriangles_;
    std::uint64_t topologyId_;
};

}  // namespace physics

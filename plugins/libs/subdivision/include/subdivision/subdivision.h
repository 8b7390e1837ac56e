#pragma once

// Catmull-Clark subdivision surfaces through OpenSubdiv's Far layer (docs/subdivision.md).
//
// A polygon cage (any face sizes, with creases and corner sharpness) is refined uniformly once,
// when the Subdivider is made: the refined topology, its uvs (face-varying data) and a stencil
// table that gives every refined vertex as a weighted sum of cage vertices (on the limit
// surface: tables of limit positions and tangents). Each frame, evaluate() moves a deformed
// cage's positions through the stencils into a triangle mesh of the same topology, and
// recomputes its normals, without allocating: a skinned character subdivided after skinning
// keeps its topology id, so the Embree backend refits.
//
// Without OpenSubdiv (the library built with subdivision_unavailable.cpp) kAvailable is false
// and making a Subdivider throws, so scenes asking for subdivision are errors at the key.

#include <engine/geometry.h>
#include <engine/properties.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace subdivision {

extern const bool kAvailable;  // built with OpenSubdiv

// OpenSubdiv's sharpness of an infinitely sharp crease or corner (Sdc::Crease::SHARPNESS_INFINITE):
// sharpness s in (0, 10) is semi-sharp, the edge sharp for the first s levels and smooth after.
constexpr float kInfinitelySharp = 10.0f;

struct Crease {
    std::uint32_t a, b;  // cage vertices joined by an edge of the cage
    float sharpness;
};

struct Corner {
    std::uint32_t vertex;
    float sharpness;
};

// A polygon cage: faces of 3 or more vertices, counter-clockwise seen from outside.
struct Cage {
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> faceSizes;
    std::vector<std::uint32_t> faceVertices;  // faceSizes[f] per face, in order
    // Texture coordinates as face-varying data: uvs[faceUvs[k]] is the uv of corner k. Both
    // empty without uvs.
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> faceUvs;
    std::vector<std::uint32_t> faceMaterials;  // empty, or a material slot per face
    std::vector<Crease> creases;
    std::vector<Corner> corners;
    // Where each cage vertex is in the positions evaluate() is given: empty when it is the same
    // index, or one index per cage vertex (a triangle mesh welded into a cage, cageFromTriangles).
    std::vector<std::uint32_t> sourceVertex;

    std::size_t faceCount() const { return faceSizes.size(); }
};

// A triangle mesh as a cage: vertices at the same position (split by the mesh at uv or normal
// seams) welded into one cage vertex, so the surface stays closed across the seams; the mesh's
// uvs become face-varying data and its face materials carry over. Triangles that weld to fewer
// than three vertices are left out. sourceVertex maps each cage vertex to one of its mesh
// vertices, so evaluate() takes the mesh's own positions.
Cage cageFromTriangles(const engine::TriangleMesh& mesh);

// Where the refined vertices are put: at the refined control points (which approach the surface
// as the level rises, normals from the refined quads), or projected onto the limit surface (exact
// positions and normals from its tangents, through wider stencils: three tables instead of one).
enum class Surface { Refined, Limit };

// The "subdivision" key of a geometry: {"scheme": "catmull_clark", "level": 2, "surface": "refined"}.
struct Settings {
    int level = 2;
    Surface surface = Surface::Refined;
};
constexpr int kMaxLevel = 6;
// Refined triangles a subdivision may make: a cage is refused past it before anything is
// refined, since the refinement and its stencil tables grow with them. The stencils take about
// 110 bytes a refined vertex (there are half as many as triangles) at levels 3 and more, 370 on
// the limit surface
// (bench/subdivision_bench), so the limit surface is allowed a quarter as many.
constexpr std::size_t kMaxRefinedTriangles = std::size_t(1) << 22;
constexpr std::size_t maxRefinedTriangles(Surface surface) {
    return surface == Surface::Limit ? kMaxRefinedTriangles / 4 : kMaxRefinedTriangles;
}

// Reads geometry's "subdivision" object (nothing if the key is absent).
std::optional<Settings> readSettings(const engine::Properties& geometry);

// The triangles a uniform Catmull-Clark refinement of `cage` to `level` makes: every n-gon
// gives n quads at level 1, and every quad four at each further level; two triangles a quad.
std::size_t refinedTriangleCount(const Cage& cage, int level);

// Throws the scene error at "subdivision.level" when the refinement would pass
// maxRefinedTriangles(settings.surface).
void checkRefinedSize(const engine::Properties& geometry, const Settings& settings, const Cage& cage);

class Subdivider {
public:
    // Validates the cage (indices, face sizes, creases on edges, finite sharpness >= 0) and
    // refines it; throws engine::Error naming the problem. level in [1, kMaxLevel].
    Subdivider(const Cage& cage, int level, Surface surface = Surface::Refined);

    // The refined mesh at the cage's own positions: its indices, uvs and face materials are
    // those of every evaluate(); its positions and normals have the sizes evaluate() fills.
    const engine::TriangleMesh& mesh() const { return rest_; }

    // How many positions evaluate() reads at least (the cage's, or up to its last sourceVertex).
    std::size_t inputSize() const { return inputSize_; }
    std::size_t refinedVertexCount() const { return positions_.rows(); }
    // The memory of the stencil tables, in bytes.
    std::size_t stencilBytes() const { return positions_.bytes() + tangentsU_.bytes() + tangentsV_.bytes(); }

    // Writes mesh.positions (the refined vertices of the cage at `input`, or their limit
    // positions) and mesh.normals (the area-weighted normals of the refined quads, or the limit
    // surface's). mesh must have the sizes of mesh(), and input at least inputSize() positions.
    // Allocates nothing; safe to call from several threads on different meshes.
    void evaluate(std::span<const glm::vec3> input, engine::TriangleMesh& mesh) const;

private:
    // A stencil table: row v is the sum over k in [offsets[v], offsets[v + 1]) of
    // weights[k] * input[sources[k]].
    struct Stencils {
        std::vector<std::uint32_t> offsets{0};
        std::vector<std::uint32_t> sources;
        std::vector<float> weights;

        std::size_t rows() const { return offsets.size() - 1; }
        std::size_t bytes() const { return (offsets.size() + sources.size()) * sizeof(std::uint32_t) + weights.size() * sizeof(float); }
        glm::vec3 apply(std::size_t row, std::span<const glm::vec3> input) const {
            glm::vec3 sum(0.0f);
            for (std::uint32_t k = offsets[row]; k < offsets[row + 1]; ++k) sum += weights[k] * input[sources[k]];
            return sum;
        }
    };

    std::size_t inputSize_ = 0;
    Stencils positions_;              // of each refined vertex, or of its limit position
    Stencils tangentsU_, tangentsV_;  // Surface::Limit: of the limit surface's two tangents; else empty
    // The refined quads by refined vertex (4 a quad), for the normals.
    std::vector<std::uint32_t> quads_;
    // Output vertices [0, refinedVertexCount()) are the refined vertices; those after are copies
    // of seamCopies_[i - refinedVertexCount()] with other uvs (face-varying seams).
    std::vector<std::uint32_t> seamCopies_;
    engine::TriangleMesh rest_;
};

}  // namespace subdivision

#pragma once

// Inside or outside a closed triangle mesh, answered by an octree (docs/acceleration.md,
// "Inside a closed mesh"): the notes' use of an octree as a point-inside test for a shape.
//
// Every cell keeps a reference point whose side of the surface is known, and every cell that
// the surface passes through lists the triangles that may touch it. A query point inside a
// cell the surface misses has its cell's answer; otherwise the segment from the point to the
// cell's reference point lies in the cell (cells are convex), so only the cell's triangles can
// cross it, and each crossing flips the answer. Reference points are classified the same way
// at build time, each against its parent cell's reference, and the root's against a point
// outside the mesh by scanning every triangle once. So the answer is ray parity, exact up to
// the orientation predicates' floating point filter, at the cost of a few triangles per query.
//
// "Closed" means that every edge is shared by an even number of triangles, so that parity is
// defined everywhere (self-intersecting or nested shells are fine: a point inside an odd number
// of shells is inside). Orientation does not matter.

#include <engine/math.h>

#include <cstdint>
#include <span>
#include <vector>

namespace spatial {

struct ClosedMeshOctreeParameters {
    static constexpr int kMaxDepthLimit = 16;
    int leafTriangles = 8;  // a cell crossed by at most this many triangles is not split
    int maxDepth = 10;      // 0 .. kMaxDepthLimit
};

class ClosedMeshOctree {
public:
    // `indices` holds three vertex indices per triangle. Throws engine::Error for parameters out
    // of range, an index past `positions`, a non-finite position, or an open mesh (naming an
    // edge that an odd number of triangles share).
    void build(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
               const ClosedMeshOctreeParameters& parameters = {});

    // Whether `point` lies inside the surface. Points on the surface (within the predicates'
    // filter, about 1e-14 of the mesh's size) count as inside.
    bool contains(const glm::vec3& point) const;

    std::size_t triangleCount() const { return triangles_.size(); }
    std::size_t nodeCount() const { return nodes_.size(); }
    int depth() const { return depth_; }
    std::size_t memoryBytes() const;

private:
    struct Triangle {
        glm::dvec3 a, b, c;
    };
    struct Node {
        engine::Bounds3 cell;
        glm::dvec3 reference;           // a point in the cell whose side is known
        std::uint32_t firstChild = 0;   // 0: a leaf
        std::uint32_t firstTriangle = 0;
        std::uint32_t triangleCount = 0;  // leaves only: the triangles that may touch the cell
        bool referenceInside = false;
    };
    enum class Crossings { Even, Odd, Ambiguous };

    Crossings crossings(const glm::dvec3& from, const glm::dvec3& to, std::span<const std::uint32_t> triangles) const;
    // A point of `cell` near its centre whose segment from `from` the triangles cross
    // unambiguously, and whether it is inside given that `from` is `fromInside`.
    void placeReference(Node& node, const glm::dvec3& from, bool fromInside, std::span<const std::uint32_t> triangles) const;
    void buildNode(std::uint32_t node, std::vector<std::uint32_t> triangles, int depth, const ClosedMeshOctreeParameters& parameters);

    std::vector<Triangle> triangles_;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> leafTriangles_;  // each leaf's triangles, leaf after leaf
    int depth_ = 0;
};

}  // namespace spatial

#pragma once

// An octree for "what is near here" queries over points or boxes (docs/acceleration.md,
// "Query library"): point location, radius, k-nearest, box and frustum queries, for plugins
// such as physics (neighbour search, broad-phase collisions) and for culling.
//
// Not loose: each item sits in the smallest cell that holds its whole box, so an item that
// crosses a cell's centre plane stays in that cell, and a point always reaches a leaf (or the
// depth limit). A cell splits into eight at its centre when it holds more than leafSize items
// and some of them fit a child. Items are never copied, so memory is linear in their number;
// queries prune whole cells by the cell's box, which holds all that lies below it.
//
// Answers are deterministic: set queries return indices in increasing order, k-nearest
// returns items by increasing distance, ties by increasing index.

#include <engine/math.h>

#include <cstdint>
#include <span>
#include <vector>

namespace spatial {

struct OctreeParameters {
    static constexpr int kMaxDepthLimit = 24;  // cells of 2^-24 of the root: float precision's end
    int leafSize = 8;   // a cell with at most this many items is not split
    int maxDepth = 16;  // 0 .. kMaxDepthLimit
};

// The squared distance from a point to a box (0 inside it).
inline float squaredDistance(const glm::vec3& point, const engine::Bounds3& box) {
    const glm::vec3 outside = glm::max(glm::max(box.lower - point, point - box.upper), glm::vec3(0.0f));
    return glm::dot(outside, outside);
}

inline bool overlaps(const engine::Bounds3& a, const engine::Bounds3& b) {
    return glm::all(glm::lessThanEqual(a.lower, b.upper)) && glm::all(glm::lessThanEqual(b.lower, a.upper));
}

struct Neighbour {
    std::uint32_t index;
    float squaredDistance;
};

class Octree {
public:
    // Throws engine::Error for parameters out of range or an empty box among the items.
    void build(std::span<const engine::Bounds3> boxes, const OctreeParameters& parameters = {});
    void build(std::span<const glm::vec3> points, const OctreeParameters& parameters = {});

    std::size_t size() const { return boxes_.size(); }
    int depth() const { return depth_; }
    std::size_t memoryBytes() const;

    // Items whose box contains the point (boundary included): point location.
    std::vector<std::uint32_t> containing(const glm::vec3& point) const;
    // Items whose box overlaps `box` (touching counts).
    std::vector<std::uint32_t> overlapping(const engine::Bounds3& box) const;
    // Items whose box comes within `radius` of `centre`.
    std::vector<std::uint32_t> withinRadius(const glm::vec3& centre, float radius) const;
    // The k items nearest to `point` (distance to their boxes), nearest first; fewer if the
    // tree holds fewer.
    std::vector<Neighbour> nearest(const glm::vec3& point, std::size_t k) const;
    // Items whose box is not wholly outside the clip volume of `clipFromWorld` (a camera's
    // projection times its view): engine::outsideClipVolume's conservative test, so an item
    // near a corner of the frustum may be listed although it lies just outside.
    std::vector<std::uint32_t> inFrustum(const glm::mat4& clipFromWorld) const;

private:
    struct Node {
        engine::Bounds3 cell;
        std::uint32_t firstChild = 0;  // 0: a leaf (the root is never a child)
        std::uint32_t firstItem = 0;   // into items_
        std::uint32_t itemCount = 0;
    };
    // Calls visit(node) for the nodes whose cell `keep` accepts, depth first.
    template <class Keep, class Visit>
    void walk(Keep&& keep, Visit&& visit) const;
    void buildNode(std::uint32_t node, std::vector<std::uint32_t> items, int depth, const OctreeParameters& parameters);

    std::vector<engine::Bounds3> boxes_;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> items_;  // each node's items, node after node
    int depth_ = 0;
};

}  // namespace spatial

#pragma once

// Octrees and quadtrees for "what is near here" queries over points or boxes
// (docs/acceleration.md, "Query library"): point location, radius, k-nearest, box and (in 3D)
// frustum queries, for plugins such as physics (neighbour search, broad-phase collisions), for
// culling, and in 2D for images, maps and sprites. One implementation serves both: a cell
// splits into 2^D children.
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

struct RegionTreeParameters {
    static constexpr int kMaxDepthLimit = 24;  // cells of 2^-24 of the root: float precision's end
    int leafSize = 8;   // a cell with at most this many items is not split
    int maxDepth = 16;  // 0 .. kMaxDepthLimit
};

// A rectangle, as engine::Bounds3 is a box (empty until extended).
struct Bounds2 {
    glm::vec2 lower{engine::kInfinity};
    glm::vec2 upper{-engine::kInfinity};

    bool empty() const { return lower.x > upper.x || lower.y > upper.y; }
    void extend(const glm::vec2& p) {
        lower = glm::min(lower, p);
        upper = glm::max(upper, p);
    }
    void extend(const Bounds2& b) {
        lower = glm::min(lower, b.lower);
        upper = glm::max(upper, b.upper);
    }
    glm::vec2 center() const { return 0.5f * (lower + upper); }
    glm::vec2 extent() const { return upper - lower; }
};

template <int D>
struct Space;
template <>
struct Space<2> {
    using Vector = glm::vec2;
    using Box = Bounds2;
};
template <>
struct Space<3> {
    using Vector = glm::vec3;
    using Box = engine::Bounds3;
};

// The squared distance from a point to a box (0 inside it).
template <class Vector, class Box>
float squaredDistance(const Vector& point, const Box& box) {
    const Vector outside = glm::max(glm::max(box.lower - point, point - box.upper), Vector(0.0f));
    return glm::dot(outside, outside);
}

template <class Box>
bool overlaps(const Box& a, const Box& b) {
    return glm::all(glm::lessThanEqual(a.lower, b.upper)) && glm::all(glm::lessThanEqual(b.lower, a.upper));
}

struct Neighbour {
    std::uint32_t index;
    float squaredDistance;
};

template <int D>
class RegionTree {
public:
    using Vector = typename Space<D>::Vector;
    using Box = typename Space<D>::Box;
    static constexpr int kChildren = 1 << D;

    // Throws engine::Error for parameters out of range or an empty box among the items.
    void build(std::span<const Box> boxes, const RegionTreeParameters& parameters = {});
    void build(std::span<const Vector> points, const RegionTreeParameters& parameters = {});

    std::size_t size() const { return boxes_.size(); }
    int depth() const { return depth_; }
    std::size_t memoryBytes() const;

    // Items whose box contains the point (boundary included): point location.
    std::vector<std::uint32_t> containing(const Vector& point) const;
    // Items whose box overlaps `box` (touching counts).
    std::vector<std::uint32_t> overlapping(const Box& box) const;
    // Items whose box comes within `radius` of `centre`.
    std::vector<std::uint32_t> withinRadius(const Vector& centre, float radius) const;
    // The k items nearest to `point` (distance to their boxes), nearest first; fewer if the
    // tree holds fewer.
    std::vector<Neighbour> nearest(const Vector& point, std::size_t k) const;
    // Items whose box is not wholly outside the clip volume of `clipFromWorld` (a camera's
    // projection times its view): engine::outsideClipVolume's conservative test, so an item
    // near a corner of the frustum may be listed although it lies just outside.
    std::vector<std::uint32_t> inFrustum(const glm::mat4& clipFromWorld) const
        requires(D == 3);

private:
    struct Node {
        Box cell;
        std::uint32_t firstChild = 0;  // 0: a leaf (the root is never a child)
        std::uint32_t firstItem = 0;   // into items_
        std::uint32_t itemCount = 0;
    };
    // Calls visit(node) for the nodes whose cell `keep` accepts, depth first.
    template <class Keep, class Visit>
    void walk(Keep&& keep, Visit&& visit) const;
    void buildNode(std::uint32_t node, std::vector<std::uint32_t> items, int depth, const RegionTreeParameters& parameters);

    std::vector<Box> boxes_;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> items_;  // each node's items, node after node
    int depth_ = 0;
};

using Quadtree = RegionTree<2>;
using Octree = RegionTree<3>;

extern template class RegionTree<2>;
extern template class RegionTree<3>;

}  // namespace spatial

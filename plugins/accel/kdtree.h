#pragma once

// A kd-tree (an axis-aligned BSP tree) over primitives known by their bounding boxes, built
// by the surface area heuristic from sorted event lists in O(n log n) (Wald and Havran 2006,
// "On building fast kd-trees for ray tracing, and on doing that in O(N log N)"), and traversed
// front to back (pbrt's kd-tree traversal). The tree knows only boxes: what a primitive is and
// how a ray meets it is the caller's business (the leaf visitor of traverse()).
//
// Unlike Wald and Havran, a primitive straddling a split plane is not clipped to the two cells
// ("perfect splits"): its box, and so its events, stay whole in both children. Each event list
// is then split by one stable pass and stays sorted, which keeps the build O(n log n); the price
// is a looser fit for large triangles crossing many cells (docs/acceleration.md).

#include "clip.h"

#include <engine/math.h>

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace accel {

// The SAH's cost model (docs/acceleration.md): a node costs traversalCost to step through, a
// primitive intersectionCost to test, and a split that leaves one side empty is discounted by
// (1 - emptyBonus), which favours cutting off empty space.
struct KdTreeParameters {
    static constexpr int kMaxDepthLimit = 64;  // the traversal stack's size
    static constexpr int kMaxLeafSize = 1024;

    float traversalCost = 1.0f;
    float intersectionCost = 1.5f;
    float emptyBonus = 0.2f;
    int leafSize = 2;   // nodes with at most this many primitives are leaves
    int maxDepth = 0;   // 0: 8 + 1.3 log2(n), at most kMaxDepthLimit
};

class KdTree {
public:
    using Parameters = KdTreeParameters;

    // Builds over the boxes (the primitives' indices are positions in the span). Empty boxes
    // are left out; the boxes need not outlive the call.
    void build(std::span<const engine::Bounds3> boxes, const KdTreeParameters& parameters);

    const engine::Bounds3& bounds() const { return bounds_; }
    std::size_t memoryBytes() const {
        return nodes_.capacity() * sizeof(Node) + primitives_.capacity() * sizeof(std::uint32_t);
    }
    std::size_t nodeCount() const { return nodes_.size(); }
    int depth() const { return depth_; }

    // Visits the leaves the ray crosses within (tMin, tMax), front to back. leaf(primitives)
    // tests them and returns the distance beyond which nothing is wanted any more: the nearest
    // hit so far, or -infinity to stop (any-hit queries). A primitive lies in every leaf its box
    // overlaps, so it may be visited more than once.
    template <class Leaf>
    void traverse(const engine::Ray& ray, float tMin, float tMax, Leaf&& leaf) const;

private:
    // 8 bytes: an inner node's split position (as bits) or a leaf's first primitive, and the
    // axis (0-2, 3 for a leaf) with the above child's index or the leaf's primitive count.
    struct Node {
        std::uint32_t payload;
        std::uint32_t bits;

        bool isLeaf() const { return (bits & 3u) == 3u; }
        int axis() const { return int(bits & 3u); }
        float split() const { return std::bit_cast<float>(payload); }
        std::uint32_t aboveChild() const { return bits >> 2; }
        std::uint32_t firstPrimitive() const { return payload; }
        std::uint32_t primitiveCount() const { return bits >> 2; }
    };
    class Builder;

    std::vector<Node> nodes_;  // depth first: an inner node's below child follows it
    std::vector<std::uint32_t> primitives_;
    engine::Bounds3 bounds_;
    int depth_ = 0;
};

template <class Leaf>
void KdTree::traverse(const engine::Ray& ray, float tMin, float tMax, Leaf&& leaf) const {
    if (nodes_.empty() || !clipToBox(ray, bounds_, tMin, tMax)) return;
    const glm::vec3 inverseDirection = 1.0f / ray.direction;
    struct Pending {
        std::uint32_t node;
        float tMin, tMax;
    };
    Pending stack[KdTreeParameters::kMaxDepthLimit + 1];
    int pending = 0;
    std::uint32_t index = 0;
    float wantedUpTo = tMax;
    for (;;) {
        if (wantedUpTo < tMin) return;  // everything from here on is farther than a hit
        const Node& node = nodes_[index];
        if (!node.isLeaf()) {
            const int axis = node.axis();
            const float split = node.split(), o = ray.origin[axis];
            float tPlane = (split - o) * inverseDirection[axis];
            if (tPlane != tPlane) tPlane = engine::kInfinity;  // lies in the plane, parallel to it
            const bool belowFirst = o < split || (o == split && ray.direction[axis] <= 0.0f);
            const std::uint32_t first = belowFirst ? index + 1 : node.aboveChild();
            const std::uint32_t second = belowFirst ? node.aboveChild() : index + 1;
            if (tPlane > tMax || tPlane <= 0.0f) {
                index = first;
            } else if (tPlane < tMin) {
                index = second;
            } else {
                stack[pending++] = {second, tPlane, tMax};
                index = first;
                tMax = tPlane;
            }
            continue;
        }
        wantedUpTo = leaf(std::span<const std::uint32_t>(primitives_.data() + node.firstPrimitive(), node.primitiveCount()));
        if (pending == 0) return;
        --pending;
        index = stack[pending].node;
        tMin = stack[pending].tMin;
        tMax = stack[pending].tMax;
    }
}

}  // namespace accel

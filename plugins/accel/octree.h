#pragma once

// An octree over primitives known by their bounding boxes, for ray queries: the root is a cube
// around them, and each cell splits at its centre into eight, and a primitive is referenced by every leaf its box overlaps (not
// loose: cells never grow, so a primitive crossing a centre plane goes into several children).
// Rays visit the children they cross front to back: the child holding the start of the ray's
// interval first, then the next one across each centre plane in the order the ray meets the
// planes. Like the kd-tree (kdtree.h), it knows only boxes; the leaf visitor tests primitives.

#include "clip.h"

#include <engine/math.h>

#include <cstdint>
#include <span>
#include <vector>

namespace accel {

struct OctreeParameters {
    static constexpr int kMaxDepthLimit = 16;  // 8^16 cells: far beyond memory; bounds the traversal's stack
    static constexpr int kMaxLeafSize = 1024;

    // A cell whose primitives its eight children would reference more than this many times
    // over stays a leaf: splitting large overlapping boxes only copies them.
    static constexpr float kMaxDuplication = 4.0f;
    // The leaves reference at most this many times the primitives in all; the allowance is
    // shared out down the tree in proportion to the primitives of each cell.
    static constexpr std::size_t kReferenceBudget = 32;

    int leafSize = 4;  // cells with at most this many primitives are leaves
    int maxDepth = 10;
};

class Octree {
public:
    using Parameters = OctreeParameters;

    void build(std::span<const engine::Bounds3> boxes, const OctreeParameters& parameters);

    const engine::Bounds3& bounds() const { return bounds_; }
    std::size_t memoryBytes() const {
        return nodes_.capacity() * sizeof(Node) + primitives_.capacity() * sizeof(std::uint32_t);
    }
    std::size_t nodeCount() const { return nodes_.size(); }
    int depth() const { return depth_; }

    // As KdTree::traverse: leaves front to back; leaf(primitives) returns the distance beyond
    // which nothing is wanted (-infinity: stop).
    template <class Leaf>
    void traverse(const engine::Ray& ray, float tMin, float tMax, Leaf&& leaf) const;

private:
    // An inner node's first child (its eight children are consecutive, child c at first + c,
    // bit a of c set for the upper half on axis a), or a leaf's primitives.
    struct Node {
        std::uint32_t first;
        std::uint32_t count;  // kInner for inner nodes

        static constexpr std::uint32_t kInner = ~0u;
        bool isLeaf() const { return count != kInner; }
    };
    class Builder;

    std::vector<Node> nodes_;
    std::vector<std::uint32_t> primitives_;
    engine::Bounds3 bounds_;
    int depth_ = 0;
};

template <class Leaf>
void Octree::traverse(const engine::Ray& ray, float tMin, float tMax, Leaf&& leaf) const {
    if (nodes_.empty() || !clipToBox(ray, bounds_, tMin, tMax)) return;
    const glm::vec3 inverseDirection = 1.0f / ray.direction;
    struct Pending {
        std::uint32_t node;
        glm::vec3 lower, upper;
        float tMin, tMax;
    };
    // Each level leaves at most three siblings waiting.
    Pending stack[3 * OctreeParameters::kMaxDepthLimit + 1];
    int pending = 0;
    stack[pending++] = {0, bounds_.lower, bounds_.upper, tMin, tMax};
    float wantedUpTo = tMax;
    while (pending > 0) {
        const Pending cell = stack[--pending];
        if (wantedUpTo < cell.tMin) return;  // this and every cell after it lie beyond a hit
        const Node& node = nodes_[cell.node];
        if (node.isLeaf()) {
            wantedUpTo = leaf(std::span<const std::uint32_t>(primitives_.data() + node.first, node.count));
            continue;
        }
        const glm::vec3 centre = 0.5f * (cell.lower + cell.upper);
        // Where the ray crosses each centre plane, and on which side of it the interval starts.
        float crossing[3];
        int child = 0;
        for (int axis = 0; axis < 3; ++axis) {
            float t = (centre[axis] - ray.origin[axis]) * inverseDirection[axis];
            if (t != t) t = engine::kInfinity;  // in the plane, parallel to it
            const bool crosses = t > cell.tMin && t < cell.tMax;
            crossing[axis] = crosses ? t : engine::kInfinity;
            const bool upperAtStart = crosses ? ray.direction[axis] < 0.0f
                                              : ray.origin[axis] + ray.direction[axis] * (0.5f * (cell.tMin + cell.tMax)) >= centre[axis];
            child |= int(upperAtStart) << axis;
        }
        // The planes in the order the ray meets them (a three-element sorting network).
        int order[3] = {0, 1, 2};
        if (crossing[order[0]] > crossing[order[1]]) std::swap(order[0], order[1]);
        if (crossing[order[1]] > crossing[order[2]]) std::swap(order[1], order[2]);
        if (crossing[order[0]] > crossing[order[1]]) std::swap(order[0], order[1]);
        // The children along the ray, pushed farthest first so that the nearest comes off first.
        Pending sequence[4];
        int count = 0;
        float start = cell.tMin;
        for (int step = 0;; ++step) {
            const float end = step < 3 ? std::min(crossing[order[step]], cell.tMax) : cell.tMax;
            Pending& next = sequence[count++];
            next.node = node.first + std::uint32_t(child);
            for (int axis = 0; axis < 3; ++axis) {
                const bool upper = (child >> axis) & 1;
                next.lower[axis] = upper ? centre[axis] : cell.lower[axis];
                next.upper[axis] = upper ? cell.upper[axis] : centre[axis];
            }
            next.tMin = start;
            next.tMax = end;
            if (step == 3 || crossing[order[step]] == engine::kInfinity) break;
            child ^= 1 << order[step];
            start = end;
        }
        for (int i = count - 1; i >= 0; --i) stack[pending++] = sequence[i];
    }
}

}  // namespace accel

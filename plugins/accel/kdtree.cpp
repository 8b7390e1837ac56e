#include "kdtree.h"

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace accel {

namespace {

// Where a primitive's box starts or ends on one axis, or the one position of a box that is
// flat on that axis. At equal positions the sweep counts the kinds together, so their order
// within a position does not matter; it is fixed only to make the sort deterministic.
enum class EventKind : std::uint8_t { End = 0, Planar = 1, Start = 2 };

struct Event {
    float position;
    std::uint32_t primitive;
    EventKind kind;

    bool operator<(const Event& other) const {
        if (position != other.position) return position < other.position;
        if (kind != other.kind) return kind < other.kind;
        return primitive < other.primitive;
    }
};

using EventList = std::vector<Event>;

enum class Side : std::uint8_t { Both, BelowOnly, AboveOnly };

float surfaceArea(const engine::Bounds3& box) {
    const glm::vec3 e = box.extent();
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
}

struct Split {
    int axis = -1;
    float position = 0.0f;
    bool planarBelow = false;  // primitives lying in the plane go below (else above)
    float cost = engine::kInfinity;
};

}  // namespace

class KdTree::Builder {
public:
    Builder(KdTree& tree, const KdTreeParameters& parameters, std::size_t primitiveCount)
        : tree_(tree), parameters_(parameters), side_(primitiveCount, Side::Both) {}

    void buildNode(EventList (&events)[3], std::size_t primitiveCount, const engine::Bounds3& cell, int depth) {
        tree_.depth_ = std::max(tree_.depth_, depth);
        const std::uint32_t index = std::uint32_t(tree_.nodes_.size());
        tree_.nodes_.push_back({});
        const Split split = primitiveCount > std::size_t(parameters_.leafSize) && depth < maxDepth_
                                ? bestSplit(events, primitiveCount, cell)
                                : Split{};
        if (split.axis < 0 || !(split.cost < parameters_.intersectionCost * float(primitiveCount))) {
            makeLeaf(index, events[0]);
            return;
        }
        std::size_t belowCount = 0, aboveCount = 0;
        classify(events[split.axis], split, belowCount, aboveCount);
        EventList below[3], above[3];
        for (int axis = 0; axis < 3; ++axis) {
            below[axis].reserve(events[axis].size() * belowCount / primitiveCount + 1);
            above[axis].reserve(events[axis].size() * aboveCount / primitiveCount + 1);
            for (const Event& event : events[axis]) {
                const Side side = side_[event.primitive];
                if (side != Side::AboveOnly) below[axis].push_back(event);
                if (side != Side::BelowOnly) above[axis].push_back(event);
            }
            EventList().swap(events[axis]);  // the parent's lists are not needed any more
        }
        engine::Bounds3 belowCell = cell, aboveCell = cell;
        belowCell.upper[split.axis] = aboveCell.lower[split.axis] = split.position;
        buildNode(below, belowCount, belowCell, depth + 1);
        const std::uint32_t aboveIndex = std::uint32_t(tree_.nodes_.size());
        if (aboveIndex >= (1u << 30)) throw engine::Error("kd-tree: more than 2^30 nodes");
        buildNode(above, aboveCount, aboveCell, depth + 1);
        tree_.nodes_[index] = {std::bit_cast<std::uint32_t>(split.position), (aboveIndex << 2) | std::uint32_t(split.axis)};
    }

    void setMaxDepth(int depth) { maxDepth_ = depth; }

private:
    // The cheapest plane by the SAH over every event position strictly inside the cell, on
    // each axis: one sweep of the sorted list, counting the primitives below, in and above.
    Split bestSplit(const EventList (&events)[3], std::size_t primitiveCount, const engine::Bounds3& cell) const {
        Split best;
        const float area = surfaceArea(cell);
        if (!(area > 0.0f)) return best;
        const float inverseArea = 1.0f / area;
        const glm::vec3 extent = cell.extent();
        for (int axis = 0; axis < 3; ++axis) {
            const EventList& list = events[axis];
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const float capArea = 2.0f * extent[u] * extent[v], sideLength = 2.0f * (extent[u] + extent[v]);
            std::size_t below = 0, above = primitiveCount;
            for (std::size_t i = 0; i < list.size();) {
                const float position = list[i].position;
                std::size_t ending = 0, planar = 0, starting = 0;
                for (; i < list.size() && list[i].position == position; ++i) {
                    switch (list[i].kind) {
                        case EventKind::End: ++ending; break;
                        case EventKind::Planar: ++planar; break;
                        case EventKind::Start: ++starting; break;
                    }
                }
                above -= planar + ending;
                if (position > cell.lower[axis] && position < cell.upper[axis]) {
                    const float belowArea = capArea + sideLength * (position - cell.lower[axis]);
                    const float aboveArea = capArea + sideLength * (cell.upper[axis] - position);
                    const float pBelow = belowArea * inverseArea, pAbove = aboveArea * inverseArea;
                    const float planarBelowCost = cost(pBelow, pAbove, below + planar, above);
                    const float planarAboveCost = cost(pBelow, pAbove, below, above + planar);
                    const bool planarBelow = planarBelowCost < planarAboveCost;
                    const float splitCost = std::min(planarBelowCost, planarAboveCost);
                    if (splitCost < best.cost) best = {axis, position, planarBelow, splitCost};
                }
                below += starting + planar;
            }
        }
        return best;
    }

    float cost(float pBelow, float pAbove, std::size_t below, std::size_t above) const {
        const float bonus = below == 0 || above == 0 ? 1.0f - parameters_.emptyBonus : 1.0f;
        return bonus * (parameters_.traversalCost + parameters_.intersectionCost * (pBelow * float(below) + pAbove * float(above)));
    }

    // Marks each primitive of the node below, above or on both sides of the plane.
    void classify(const EventList& list, const Split& split, std::size_t& belowCount, std::size_t& aboveCount) {
        for (const Event& event : list)
            if (event.kind != EventKind::End) side_[event.primitive] = Side::Both;
        std::size_t both = 0;
        for (const Event& event : list) {
            Side& side = side_[event.primitive];
            if (event.kind == EventKind::End && event.position <= split.position) {
                side = Side::BelowOnly;
            } else if (event.kind == EventKind::Start && event.position >= split.position) {
                side = Side::AboveOnly;
            } else if (event.kind == EventKind::Planar) {
                const bool below = event.position < split.position || (event.position == split.position && split.planarBelow);
                side = below ? Side::BelowOnly : Side::AboveOnly;
            }
        }
        for (const Event& event : list) {
            if (event.kind == EventKind::End) continue;  // one Start or Planar event per primitive
            const Side side = side_[event.primitive];
            if (side == Side::Both) ++both;
            else if (side == Side::BelowOnly) ++belowCount;
            else ++aboveCount;
        }
        belowCount += both;
        aboveCount += both;
    }

    // The leaf's primitives, in the order of their first event on x (deterministic).
    void makeLeaf(std::uint32_t index, const EventList& list) {
        const std::uint32_t first = std::uint32_t(tree_.primitives_.size());
        for (const Event& event : list)
            if (event.kind != EventKind::End) tree_.primitives_.push_back(event.primitive);
        const std::uint32_t count = std::uint32_t(tree_.primitives_.size()) - first;
        if (count >= (1u << 30)) throw engine::Error("kd-tree: a leaf of more than 2^30 primitives");
        tree_.nodes_[index] = {first, (count << 2) | 3u};
    }

    KdTree& tree_;
    const KdTreeParameters& parameters_;
    std::vector<Side> side_;
    int maxDepth_ = 0;
};

void KdTree::build(std::span<const engine::Bounds3> boxes, const KdTreeParameters& parameters) {
    nodes_.clear();
    primitives_.clear();
    bounds_ = {};
    depth_ = 0;
    if (boxes.size() >= (std::size_t(1) << 32)) throw engine::Error("kd-tree: more than 2^32 primitives");
    EventList events[3];
    std::size_t count = 0;
    for (const engine::Bounds3& box : boxes) count += box.empty() ? 0 : 1;
    for (EventList& list : events) list.reserve(2 * count);
    for (std::uint32_t primitive = 0; primitive < boxes.size(); ++primitive) {
        const engine::Bounds3& box = boxes[primitive];
        if (box.empty()) continue;
        bounds_.extend(box);
        for (int axis = 0; axis < 3; ++axis) {
            if (box.lower[axis] == box.upper[axis]) {
                events[axis].push_back({box.lower[axis], primitive, EventKind::Planar});
            } else {
                events[axis].push_back({box.lower[axis], primitive, EventKind::Start});
                events[axis].push_back({box.upper[axis], primitive, EventKind::End});
            }
        }
    }
    for (EventList& list : events) std::sort(list.begin(), list.end());
    if (count == 0) return;
    // The traversal clips rays to this box: a little room keeps primitives lying in its faces
    // (a flat ground plane) from being missed by rounding.
    const glm::vec3 extent = bounds_.extent();
    const float pad = 1e-5f * std::max({extent.x, extent.y, extent.z, 1e-3f});
    const engine::Bounds3 cell = bounds_;
    bounds_.lower -= pad;
    bounds_.upper += pad;

    Builder builder(*this, parameters, boxes.size());
    const int automatic = int(std::lround(8.0 + 1.3 * std::log2(double(count))));
    builder.setMaxDepth(std::min(parameters.maxDepth > 0 ? parameters.maxDepth : automatic, KdTreeParameters::kMaxDepthLimit));
    builder.buildNode(events, count, cell, 0);
    nodes_.shrink_to_fit();
    primitives_.shrink_to_fit();
}

}  // namespace accel

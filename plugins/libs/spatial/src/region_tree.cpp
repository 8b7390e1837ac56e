#include <spatial/region_tree.h>

#include <engine/error.h>

#include <algorithm>
#include <queue>
#include <string>

namespace spatial {

namespace {

// The child of `cell` (bit a set: the upper half on axis a) that holds the whole box, or -1
// if the box crosses a centre plane. A box touching the plane from above goes up.
template <class Box, class Vector>
int childHolding(const Box& box, const Vector& centre) {
    int octant = 0;
    for (int axis = 0; axis < Vector::length(); ++axis) {
        if (box.lower[axis] >= centre[axis]) octant |= 1 << axis;
        else if (box.upper[axis] > centre[axis]) return -1;
    }
    return octant;
}

template <class Box>
Box childCell(const Box& cell, int octant) {
    const auto centre = cell.center();
    Box child;
    for (int axis = 0; axis < decltype(centre)::length(); ++axis) {
        const bool upper = (octant >> axis) & 1;
        child.lower[axis] = upper ? centre[axis] : cell.lower[axis];
        child.upper[axis] = upper ? cell.upper[axis] : centre[axis];
    }
    return child;
}

}  // namespace

template <int D>
void RegionTree<D>::build(std::span<const Vector> points, const RegionTreeParameters& parameters) {
    std::vector<Box> boxes(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) boxes[i] = {points[i], points[i]};
    build(boxes, parameters);
}

template <int D>
void RegionTree<D>::build(std::span<const Box> boxes, const RegionTreeParameters& parameters) {
    if (parameters.leafSize < 1) throw engine::Error("spatial::RegionTree: leafSize must be at least 1");
    if (parameters.maxDepth < 0 || parameters.maxDepth > RegionTreeParameters::kMaxDepthLimit)
        throw engine::Error("spatial::RegionTree: maxDepth must be in [0, " + std::to_string(RegionTreeParameters::kMaxDepthLimit) + "]");
    if (boxes.size() >= (std::size_t(1) << 32)) throw engine::Error("spatial::RegionTree: more than 2^32 - 1 items");
    boxes_.assign(boxes.begin(), boxes.end());
    nodes_.clear();
    items_.clear();
    depth_ = 0;
    Box root;
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
        if (boxes_[i].empty()) throw engine::Error("spatial::RegionTree: item " + std::to_string(i) + " has an empty box");
        root.extend(boxes_[i]);
    }
    if (boxes_.empty()) root = {Vector(0.0f), Vector(0.0f)};
    // A cube (a square), so that cells stay cubes however flat the items lie.
    const Vector extent = root.extent();
    float side = 1e-6f;
    for (int axis = 0; axis < D; ++axis) side = std::max(side, extent[axis]);
    root.upper = root.lower + Vector(side);
    nodes_.push_back({root});
    std::vector<std::uint32_t> all(boxes_.size());
    for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    buildNode(0, std::move(all), 0, parameters);
}

template <int D>
void RegionTree<D>::buildNode(std::uint32_t node, std::vector<std::uint32_t> items, int depth, const RegionTreeParameters& parameters) {
    depth_ = std::max(depth_, depth);
    const std::size_t count = items.size();
    std::vector<std::uint32_t> here, below[kChildren];
    if (items.size() > std::size_t(parameters.leafSize) && depth < parameters.maxDepth) {
        const Vector centre = nodes_[node].cell.center();
        for (const std::uint32_t item : items) {
            const int octant = childHolding(boxes_[item], centre);
            (octant < 0 ? here : below[octant]).push_back(item);
        }
    } else {
        here = std::move(items);
    }
    nodes_[node].firstItem = std::uint32_t(items_.size());
    nodes_[node].itemCount = std::uint32_t(here.size());
    items_.insert(items_.end(), here.begin(), here.end());
    if (here.size() == count) return;  // nothing went down: a leaf
    const std::uint32_t first = std::uint32_t(nodes_.size());
    nodes_[node].firstChild = first;
    const Box cell = nodes_[node].cell;
    for (int octant = 0; octant < kChildren; ++octant) nodes_.push_back({childCell(cell, octant)});
    for (int octant = 0; octant < kChildren; ++octant) buildNode(first + std::uint32_t(octant), std::move(below[octant]), depth + 1, parameters);
}

template <int D>
std::size_t RegionTree<D>::memoryBytes() const {
    return boxes_.capacity() * sizeof(Box) + nodes_.capacity() * sizeof(Node) + items_.capacity() * sizeof(std::uint32_t);
}

template <int D>
template <class Keep, class Visit>
void RegionTree<D>::walk(Keep&& keep, Visit&& visit) const {
    if (nodes_.empty()) return;
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
        const std::uint32_t index = stack.back();
        stack.pop_back();
        const Node& node = nodes_[index];
        if (!keep(node.cell)) continue;
        visit(node);
        if (node.firstChild != 0)
            for (std::uint32_t child = 0; child < kChildren; ++child) stack.push_back(node.firstChild + child);
    }
}

template <int D>
std::vector<std::uint32_t> RegionTree<D>::overlapping(const Box& box) const {
    std::vector<std::uint32_t> found;
    walk([&](const Box& cell) { return overlaps(cell, box); },
         [&](const Node& node) {
             for (std::uint32_t i = node.firstItem; i < node.firstItem + node.itemCount; ++i)
                 if (overlaps(boxes_[items_[i]], box)) found.push_back(items_[i]);
         });
    std::sort(found.begin(), found.end());
    return found;
}

template <int D>
std::vector<std::uint32_t> RegionTree<D>::containing(const Vector& point) const { return overlapping({point, point}); }

template <int D>
std::vector<std::uint32_t> RegionTree<D>::inFrustum(const glm::mat4& clipFromWorld) const
    requires(D == 3)
{
    std::vector<std::uint32_t> found;
    // A cell wholly outside holds nothing inside: its items lie within it.
    walk([&](const engine::Bounds3& cell) { return !engine::outsideClipVolume(cell, clipFromWorld); },
         [&](const Node& node) {
             for (std::uint32_t i = node.firstItem; i < node.firstItem + node.itemCount; ++i)
                 if (!engine::outsideClipVolume(boxes_[items_[i]], clipFromWorld)) found.push_back(items_[i]);
         });
    std::sort(found.begin(), found.end());
    return found;
}

template <int D>
std::vector<std::uint32_t> RegionTree<D>::withinRadius(const Vector& centre, float radius) const {
    std::vector<std::uint32_t> found;
    if (!(radius >= 0.0f)) return found;
    const float radiusSquared = radius * radius;
    walk([&](const Box& cell) { return squaredDistance(centre, cell) <= radiusSquared; },
         [&](const Node& node) {
             for (std::uint32_t i = node.firstItem; i < node.firstItem + node.itemCount; ++i)
                 if (squaredDistance(centre, boxes_[items_[i]]) <= radiusSquared) found.push_back(items_[i]);
         });
    std::sort(found.begin(), found.end());
    return found;
}

// Best first (Hjaltason and Samet 1999): cells come off a queue nearest first, and the search
// ends when the nearest cell left is farther than the k-th best item so far.
template <int D>
std::vector<Neighbour> RegionTree<D>::nearest(const Vector& point, std::size_t k) const {
    std::vector<Neighbour> best;  // a max-heap by (distance, index): the worst of the k on top
    if (k == 0 || nodes_.empty()) return best;
    const auto worse = [](const Neighbour& a, const Neighbour& b) {
        return a.squaredDistance != b.squaredDistance ? a.squaredDistance < b.squaredDistance : a.index < b.index;
    };
    struct Pending {
        float squaredDistance;
        std::uint32_t node;
        bool operator>(const Pending& other) const {
            return squaredDistance != other.squaredDistance ? squaredDistance > other.squaredDistance : node > other.node;
        }
    };
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> cells;
    cells.push({squaredDistance(point, nodes_[0].cell), 0});
    while (!cells.empty()) {
        const Pending next = cells.top();
        cells.pop();
        if (best.size() == k && next.squaredDistance > best.front().squaredDistance) break;
        const Node& node = nodes_[next.node];
        for (std::uint32_t i = node.firstItem; i < node.firstItem + node.itemCount; ++i) {
            const Neighbour candidate{items_[i], squaredDistance(point, boxes_[items_[i]])};
            if (best.size() < k) {
                best.push_back(candidate);
                std::push_heap(best.begin(), best.end(), worse);
            } else if (worse(candidate, best.front())) {
                std::pop_heap(best.begin(), best.end(), worse);
                best.back() = candidate;
                std::push_heap(best.begin(), best.end(), worse);
            }
        }
        if (node.firstChild != 0)
            for (std::uint32_t child = 0; child < kChildren; ++child)
                cells.push({squaredDistance(point, nodes_[node.firstChild + child].cell), node.firstChild + child});
    }
    std::sort_heap(best.begin(), best.end(), worse);
    return best;
}

template class RegionTree<2>;
template class RegionTree<3>;

}  // namespace spatial

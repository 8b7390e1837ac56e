#include "octree.h"

#include <engine/error.h>

#include <algorithm>

namespace accel {

class Octree::Builder {
public:
    Builder(Octree& tree, const OctreeParameters& parameters) : tree_(tree), parameters_(parameters) {}

    // `budget`: how many references beyond one per primitive the subtree may still add; a
    // split spends what its copies take and shares the rest among the children by their counts,
    // so that no part of the tree starves another.
    void buildNode(std::uint32_t index, const engine::Bounds3& cell, std::vector<std::uint32_t> primitives, int depth,
                   std::size_t budget, std::span<const engine::Bounds3> boxes) {
        tree_.depth_ = std::max(tree_.depth_, depth);
        if (primitives.size() <= std::size_t(parameters_.leafSize) || depth >= parameters_.maxDepth) {
            makeLeaf(index, primitives);
            return;
        }
        const glm::vec3 centre = cell.center();
        std::vector<std::uint32_t> children[8];
        engine::Bounds3 childCells[8];
        std::size_t references = 0;
        for (int child = 0; child < 8; ++child) {
            engine::Bounds3& c = childCells[child];
            for (int axis = 0; axis < 3; ++axis) {
                const bool upper = (child >> axis) & 1;
                c.lower[axis] = upper ? centre[axis] : cell.lower[axis];
                c.upper[axis] = upper ? cell.upper[axis] : centre[axis];
            }
            for (const std::uint32_t primitive : primitives) {
                const engine::Bounds3& box = boxes[primitive];
                if (glm::all(glm::lessThanEqual(box.lower, c.upper)) && glm::all(glm::greaterThanEqual(box.upper, c.lower)))
                    children[child].push_back(primitive);
            }
            references += children[child].size();
        }
        const std::size_t copies = references - primitives.size();  // each primitive is in one child at least
        if (float(references) > OctreeParameters::kMaxDuplication * float(primitives.size()) || copies > budget) {
            makeLeaf(index, primitives);
            return;
        }
        const std::size_t left = budget - copies;
        std::vector<std::uint32_t>().swap(primitives);
        const std::uint32_t first = std::uint32_t(tree_.nodes_.size());
        if (first > (1u << 31)) throw engine::Error("octree: more than 2^31 nodes");
        tree_.nodes_.resize(first + 8);
        tree_.nodes_[index] = {first, Node::kInner};
        for (int child = 0; child < 8; ++child) {
            const std::size_t share = references > 0 ? std::size_t(double(left) * double(children[child].size()) / double(references)) : 0;
            buildNode(first + std::uint32_t(child), childCells[child], std::move(children[child]), depth + 1, share, boxes);
        }
    }

private:
    void makeLeaf(std::uint32_t index, const std::vector<std::uint32_t>& primitives) {
        tree_.nodes_[index] = {std::uint32_t(tree_.primitives_.size()), std::uint32_t(primitives.size())};
        tree_.primitives_.insert(tree_.primitives_.end(), primitives.begin(), primitives.end());
    }

    Octree& tree_;
    const OctreeParameters& parameters_;
};

void Octree::build(std::span<const engine::Bounds3> boxes, const OctreeParameters& parameters) {
    nodes_.clear();
    primitives_.clear();
    bounds_ = {};
    depth_ = 0;
    if (boxes.size() >= (std::size_t(1) << 32) - 1) throw engine::Error("octree: more than 2^32 - 2 primitives");
    std::vector<std::uint32_t> primitives;
    for (std::uint32_t primitive = 0; primitive < boxes.size(); ++primitive) {
        if (boxes[primitive].empty()) continue;
        bounds_.extend(boxes[primitive]);
        primitives.push_back(primitive);
    }
    if (primitives.empty()) return;
    // A cube around the boxes, so that cells stay cubes however flat the scene (a flat root
    // would split a thin layer of objects again and again across its thickness), with room so
    // that rounding does not lose primitives lying in the root's faces.
    const glm::vec3 extent = bounds_.extent();
    const float side = std::max({extent.x, extent.y, extent.z, 1e-3f});
    const glm::vec3 centre = bounds_.center();
    bounds_.lower = centre - glm::vec3(0.5f * side * (1.0f + 1e-5f));
    bounds_.upper = centre + glm::vec3(0.5f * side * (1.0f + 1e-5f));
    Builder builder(*this, parameters);
    nodes_.resize(1);
    const std::size_t budget = (OctreeParameters::kReferenceBudget - 1) * primitives.size();
    builder.buildNode(0, bounds_, std::move(primitives), 0, budget, boxes);
    nodes_.shrink_to_fit();
    primitives_.shrink_to_fit();
}

}  // namespace accel

#include "lod.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <set>
#include <tuple>

namespace terrain {

namespace {

// Largest |h - plane| over the grid points inside (or on the border of) the triangle with
// integer grid corners (px[k], py[k]), either orientation.
float triangleError(const HeightGrid& grid, const int (&px)[3], const int (&py)[3]) {
    const long long area = (long long)(px[1] - px[0]) * (py[2] - py[0]) - (long long)(px[2] - px[0]) * (py[1] - py[0]);
    if (area == 0) return 0.0f;
    const double h0 = grid.at(px[0], py[0]), h1 = grid.at(px[1], py[1]), h2 = grid.at(px[2], py[2]);
    const int x0 = std::min({px[0], px[1], px[2]}), x1 = std::max({px[0], px[1], px[2]});
    const int y0 = std::min({py[0], py[1], py[2]}), y1 = std::max({py[0], py[1], py[2]});
    float worst = 0.0f;
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            // Barycentric weights times the doubled area, exact in integers.
            const long long w0 = (long long)(px[1] - x) * (py[2] - y) - (long long)(px[2] - x) * (py[1] - y);
            const long long w1 = (long long)(px[2] - x) * (py[0] - y) - (long long)(px[0] - x) * (py[2] - y);
            const long long w2 = area - w0 - w1;
            const bool inside = area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : (w0 <= 0 && w1 <= 0 && w2 <= 0);
            if (!inside) continue;
            const double plane = (double(w0) * h0 + double(w1) * h1 + double(w2) * h2) / double(area);
            worst = std::max(worst, float(std::fabs(double(grid.at(x, y)) - plane)));
        }
    }
    return worst;
}

}  // namespace

TerrainLod::TerrainLod(const Surface& surface) : surface_(surface) {
    const int cells = surface_.cells();
    patchCells_ = std::min(kPatchCells, cells);
    depth_ = 0;
    while ((patchCells_ << depth_) < cells) ++depth_;

    std::size_t total = 0;
    for (int level = 0; level <= depth_; ++level) {
        levelOffsets_.push_back(total);
        total += std::size_t(1) << (2 * level);
    }
    errors_.assign(total, 0.0f);
    minHeights_.assign(total, 0.0f);
    maxHeights_.assign(total, 0.0f);

    // Every triangle any stitching configuration can produce, once.
    std::set<std::tuple<int, int, int, int, int, int>> unique;
    std::vector<LocalTriangle> candidates;
    for (int mask = 0; mask < 16; ++mask) {
        for (const LocalTriangle& t : patchTriangles(std::uint8_t(mask))) {
            if (unique.emplace(t.i[0], t.j[0], t.i[1], t.j[1], t.i[2], t.j[2]).second) candidates.push_back(t);
        }
    }

    const HeightGrid& grid = surface_.grid();
    for (int level = depth_; level >= 0; --level) {
        const int nodes = 1 << level;
        const int step = stride(level);
        for (int ny = 0; ny < nodes; ++ny) {
            for (int nx = 0; nx < nodes; ++nx) {
                const int x0 = nx * patchCells_ * step, y0 = ny * patchCells_ * step;
                float error = 0.0f;
                for (const LocalTriangle& t : candidates) {
                    const int px[3] = {x0 + t.i[0] * step, x0 + t.i[1] * step, x0 + t.i[2] * step};
                    const int py[3] = {y0 + t.j[0] * step, y0 + t.j[1] * step, y0 + t.j[2] * step};
                    error = std::max(error, triangleError(grid, px, py));
                }
                float lowest, highest;
                if (level == depth_) {
                    lowest = highest = grid.at(x0, y0);
                    for (int y = y0; y <= y0 + patchCells_; ++y)
                        for (int x = x0; x <= x0 + patchCells_; ++x) lowest = std::min(lowest, grid.at(x, y)), highest = std::max(highest, grid.at(x, y));
                } else {
                    lowest = engine::kInfinity, highest = -engine::kInfinity;
                    for (int c = 0; c < 4; ++c) {
                        const std::size_t child = offset(level + 1, 2 * nx + (c & 1), 2 * ny + (c >> 1));
                        error = std::max(error, errors_[child]);
                        lowest = std::min(lowest, minHeights_[child]);
                        highest = std::max(highest, maxHeights_[child]);
                    }
                }
                const std::size_t node = offset(level, nx, ny);
                errors_[node] = error;
                minHeights_[node] = lowest;
                maxHeights_[node] = highest;
            }
        }
    }
}

engine::Bounds3 TerrainLod::nodeBounds(int level, int x, int y) const {
    const int span = patchCells_ * stride(level);
    const glm::vec3 lower = surface_.position(x * span, y * span), upper = surface_.position((x + 1) * span, (y + 1) * span);
    engine::Bounds3 b;
    b.extend(glm::vec3(lower.x, minHeights_[offset(level, x, y)], lower.z));
    b.extend(glm::vec3(upper.x, maxHeights_[offset(level, x, y)], upper.z));
    return b;
}

float TerrainLod::screenError(int level, int x, int y, const engine::ShapeView& view) const {
    const float error = nodeError(level, x, y);
    if (error == 0.0f) return 0.0f;
    const engine::Bounds3 b = nodeBounds(level, x, y);
    if (view.clipFromLocal && engine::outsideClipVolume(b, *view.clipFromLocal)) return 0.0f;
    if (view.orthographic) return error * view.pixelsPerUnit;
    const glm::vec3 nearest = glm::clamp(view.eye, b.lower, b.upper);
    const float distance = glm::length(view.eye - nearest);
    if (distance <= 0.0f) return engine::kInfinity;
    // A length e at distance D covers at most e / D * pixelsPerUnit pixels (seen face-on at
    // the nearest point of the node's bounds).
    return error / distance * view.pixelsPerUnit;
}

template <class Priority>
std::vector<Patch> TerrainLod::selectWith(const Priority& priority, float threshold, std::size_t maxPatches) const {
    struct Open {
        float priority;
        Patch patch;
    };
    // Largest priority first; ties in a fixed order, so that the selection is reproducible.
    const auto before = [](const Open& a, const Open& b) {
        return std::tie(a.priority, b.patch.level, b.patch.y, b.patch.x) < std::tie(b.priority, a.patch.level, a.patch.y, a.patch.x);
    };
    std::priority_queue<Open, std::vector<Open>, decltype(before)> open(before);
    std::vector<Patch> leaves;
    const Patch root{0, 0, 0, 0};
    open.push({priority(root), root});
    while (!open.empty()) {
        const Patch node = open.top().patch;
        const bool coarseEnough = open.top().priority <= threshold;  // NaN refines
        open.pop();
        // Splitting turns one leaf into four.
        const bool affordable = maxPatches == 0 || leaves.size() + open.size() + 4 <= maxPatches;
        if (node.level < depth_ && !coarseEnough && affordable) {
            for (int c = 0; c < 4; ++c) {
                const Patch child{node.level + 1, 2 * node.x + (c & 1), 2 * node.y + (c >> 1), 0};
                open.push({priority(child), child});
            }
        } else {
            leaves.push_back(node);
        }
    }
    return balance(std::move(leaves));
}

std::vector<Patch> TerrainLod::select(const engine::ShapeView& view) const {
    const std::size_t maxPatches = view.triangleBudget == 0 ? 0 : std::max<std::size_t>(1, view.triangleBudget / patchTriangleCount());
    return selectWith([&](const Patch& p) { return screenError(p.level, p.x, p.y, view); }, view.pixelError, maxPatches);
}

std::vector<Patch> TerrainLod::selectByError(float tolerance) const {
    return selectWith([&](const Patch& p) { return nodeError(p.level, p.x, p.y); }, tolerance, 0);
}

std::vector<Patch> TerrainLod::balance(std::vector<Patch> leaves) const {
    // The level of the leaf covering each finest node.
    const int side = 1 << depth_;
    std::vector<int> levelAt(std::size_t(side) * std::size_t(side), 0);
    auto paint = [&](const Patch& p) {
        const int span = 1 << (depth_ - p.level);
        for (int y = p.y * span; y < (p.y + 1) * span; ++y)
            for (int x = p.x * span; x < (p.x + 1) * span; ++x) levelAt[std::size_t(y) * std::size_t(side) + std::size_t(x)] = p.level;
    };
    for (const Patch& p : leaves) paint(p);
    auto levelOf = [&](int x, int y) { return (x < 0 || y < 0 || x >= side || y >= side) ? -1 : levelAt[std::size_t(y) * std::size_t(side) + std::size_t(x)]; };
    // The finest levels found just outside each side of a patch.
    auto neighbourLevels = [&](const Patch& p, int sideBit, int& finest, int& coarsest) {
        const int span = 1 << (depth_ - p.level);
        finest = -1, coarsest = depth_ + 1;
        for (int k = 0; k < span; ++k) {
            int x, y;
            if (sideBit == kLowX) x = p.x * span - 1, y = p.y * span + k;
            else if (sideBit == kHighX) x = (p.x + 1) * span, y = p.y * span + k;
            else if (sideBit == kLowY) x = p.x * span + k, y = p.y * span - 1;
            else x = p.x * span + k, y = (p.y + 1) * span;
            const int level = levelOf(x, y);
            if (level < 0) continue;
            finest = std::max(finest, level);
            coarsest = std::min(coarsest, level);
        }
    };

    // Split any leaf with a neighbour more than one level finer, until none is left. Splitting
    // only adds detail, so every error bound still holds.
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<Patch> next;
        for (const Patch& p : leaves) {
            bool split = false;
            for (const int sideBit : {kLowX, kHighX, kLowY, kHighY}) {
                int finest, coarsest;
                neighbourLevels(p, sideBit, finest, coarsest);
                split = split || finest > p.level + 1;
            }
            if (!split) {
                next.push_back(p);
                continue;
            }
            changed = true;
            for (int c = 0; c < 4; ++c) {
                const Patch child{p.level + 1, 2 * p.x + (c & 1), 2 * p.y + (c >> 1), 0};
                paint(child);
                next.push_back(child);
            }
        }
        leaves = std::move(next);
    }
    for (Patch& p : leaves) {
        for (const int sideBit : {kLowX, kHighX, kLowY, kHighY}) {
            int finest, coarsest;
            neighbourLevels(p, sideBit, finest, coarsest);
            if (finest >= 0 && coarsest < p.level) p.stitch |= std::uint8_t(sideBit);
        }
    }
    std::sort(leaves.begin(), leaves.end(),
              [](const Patch& a, const Patch& b) { return std::tie(a.level, a.y, a.x) < std::tie(b.level, b.y, b.x); });
    return leaves;
}

std::vector<TerrainLod::LocalTriangle> TerrainLod::patchTriangles(std::uint8_t stitch) const {
    const int n = patchCells_;
    // Where a vertex goes: on a stitched side, odd vertices collapse onto the even vertex
    // with the smaller coordinate. Corners are even on both sides and never move.
    auto collapse = [&](int i, int j) {
        if ((stitch & kLowY) && j == 0 && (i & 1)) --i;
        if ((stitch & kHighY) && j == n && (i & 1)) --i;
        if ((stitch & kLowX) && i == 0 && (j & 1)) --j;
        if ((stitch & kHighX) && i == n && (j & 1)) --j;
        return std::pair<int, int>(i, j);
    };
    std::vector<LocalTriangle> triangles;
    triangles.reserve(std::size_t(n) * std::size_t(n) * 2);
    auto emit = [&](std::pair<int, int> a, std::pair<int, int> b, std::pair<int, int> c) {
        a = collapse(a.first, a.second), b = collapse(b.first, b.second), c = collapse(c.first, c.second);
        if (a == b || b == c || a == c) return;  // collapsed away
        triangles.push_back(LocalTriangle{{std::uint16_t(a.first), std::uint16_t(b.first), std::uint16_t(c.first)},
                                          {std::uint16_t(a.second), std::uint16_t(b.second), std::uint16_t(c.second)}});
    };
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            // The Surface's cell split: (i,j) (i,j+1) (i+1,j+1) and (i,j) (i+1,j+1) (i+1,j).
            emit({i, j}, {i, j + 1}, {i + 1, j + 1});
            emit({i, j}, {i + 1, j + 1}, {i + 1, j});
        }
    }
    return triangles;
}

engine::TriangleMesh TerrainLod::patchMesh(const Patch& patch) const {
    engine::TriangleMesh mesh;
    const int n = patchCells_, step = stride(patch.level);
    const int x0 = patch.x * n * step, y0 = patch.y * n * step;
    const std::size_t side = std::size_t(n) + 1;
    mesh.positions.reserve(side * side);
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const int x = x0 + i * step, y = y0 + j * step;
            mesh.positions.push_back(surface_.position(x, y));
            mesh.normals.push_back(surface_.normal(x, y));
            mesh.uvs.push_back(surface_.uv(x, y));
        }
    }
    for (const LocalTriangle& t : patchTriangles(patch.stitch))
        for (int c = 0; c < 3; ++c) mesh.indices.push_back(std::uint32_t(std::size_t(t.j[c]) * side + t.i[c]));
    return mesh;
}

engine::TriangleMesh TerrainLod::mesh(const std::vector<Patch>& patches) const {
    engine::TriangleMesh all;
    for (const Patch& p : patches) {
        const engine::TriangleMesh part = patchMesh(p);
        const auto base = std::uint32_t(all.positions.size());
        all.positions.insert(all.positions.end(), part.positions.begin(), part.positions.end());
        all.normals.insert(all.normals.end(), part.normals.begin(), part.normals.end());
        all.uvs.insert(all.uvs.end(), part.uvs.begin(), part.uvs.end());
        for (const std::uint32_t index : part.indices) all.indices.push_back(base + index);
    }
    return all;
}

}  // namespace terrain

#include "surface.h"

#include <algorithm>
#include <cmath>

namespace terrain {

Surface::Surface(std::shared_ptr<const HeightGrid> grid, float extent, bool wrap)
    : grid_(std::move(grid)), extent_(extent), spacing_(extent / float(grid_->size - 1)), origin_(-0.5f * extent), wrap_(wrap) {}

glm::vec3 Surface::normal(int x, int y) const {
    const int n = cells();
    // Neighbours on each side; at a border either the wrapped-around point (the grid's last
    // row and column repeat its first) or the point itself (a one-sided difference).
    auto neighbour = [&](int i, int delta) {
        const int j = i + delta;
        if (j >= 0 && j <= n) return j;
        if (wrap_) return j < 0 ? j + n : j - n;
        return i;
    };
    const int x0 = neighbour(x, -1), x1 = neighbour(x, 1), y0 = neighbour(y, -1), y1 = neighbour(y, 1);
    // Wrapped neighbours are always two cells apart; clamped ones one or two.
    const float dx = wrap_ ? 2.0f : float(x1 - x0);
    const float dy = wrap_ ? 2.0f : float(y1 - y0);
    const float slopeX = (grid_->at(x1, y) - grid_->at(x0, y)) / (dx * spacing_);
    const float slopeZ = (grid_->at(x, y1) - grid_->at(x, y0)) / (dy * spacing_);
    return glm::normalize(glm::vec3(-slopeX, 1.0f, -slopeZ));
}

engine::TriangleMesh Surface::fullMesh() const {
    const int size = grid_->size;
    engine::TriangleMesh mesh;
    const std::size_t vertices = std::size_t(size) * std::size_t(size);
    mesh.positions.reserve(vertices);
    mesh.normals.reserve(vertices);
    mesh.uvs.reserve(vertices);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            mesh.positions.push_back(position(x, y));
            mesh.normals.push_back(normal(x, y));
            mesh.uvs.push_back(uv(x, y));
        }
    }
    const int n = cells();
    mesh.indices.reserve(std::size_t(n) * std::size_t(n) * 6);
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const auto a = std::uint32_t(y * size + x), b = a + 1, c = a + std::uint32_t(size), d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, d, a, d, b});
        }
    }
    return mesh;
}

float Surface::interpolatedHeight(double gx, double gy) const {
    const int n = cells();
    const int cx = std::clamp(int(std::floor(gx)), 0, n - 1), cy = std::clamp(int(std::floor(gy)), 0, n - 1);
    const double fx = gx - cx, fy = gy - cy;
    const double h00 = grid_->at(cx, cy), h10 = grid_->at(cx + 1, cy);
    const double h01 = grid_->at(cx, cy + 1), h11 = grid_->at(cx + 1, cy + 1);
    if (fy >= fx) return float(h00 + fy * (h01 - h00) + fx * (h11 - h01));
    return float(h00 + fx * (h10 - h00) + fy * (h11 - h10));
}

}  // namespace terrain

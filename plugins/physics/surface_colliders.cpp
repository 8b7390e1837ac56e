#include "surface_colliders.h"

#include <engine/error.h>

#include <cmath>
#include <limits>
#include <string>

namespace physics {

HeightFieldCollider::HeightFieldCollider(terrain::HeightGrid grid, float extent, glm::vec3 center)
    : grid_(std::move(grid)), extent_(extent), center_(center) {
    if (grid_.size < 2) throw engine::Error("a height field collider needs at least 2 x 2 points");
    if (!(extent_ > 0.0f) || !std::isfinite(extent_)) throw engine::Error("a height field collider's extent must be positive");
}

std::optional<HeightFieldCollider::Surface> HeightFieldCollider::under(float x, float z) const {
    const float spacing = extent_ / float(grid_.size - 1);
    const float u = (x - center_.x + 0.5f * extent_) / spacing, v = (z - center_.z + 0.5f * extent_) / spacing;
    const float last = float(grid_.size - 1);
    if (!(u >= 0.0f && u <= last && v >= 0.0f && v <= last)) return std::nullopt;
    const int i = std::min(int(u), grid_.size - 2), j = std::min(int(v), grid_.size - 2);
    const float fu = u - float(i), fv = v - float(j);
    const float h00 = grid_.at(i, j), h10 = grid_.at(i + 1, j), h01 = grid_.at(i, j + 1), h11 = grid_.at(i + 1, j + 1);
    // The facet's slopes along x and z (per metre), on its side of the diagonal.
    float dx, dz, height;
    if (fu >= fv) {  // (i, j), (i + 1, j), (i + 1, j + 1)
        dx = h10 - h00;
        dz = h11 - h10;
    } else {  // (i, j), (i + 1, j + 1), (i, j + 1)
        dx = h11 - h01;
        dz = h01 - h00;
    }
    height = h00 + fu * dx + fv * dz;
    return Surface{center_.y + height, glm::normalize(glm::vec3(-dx / spacing, 1.0f, -dz / spacing))};
}

glm::vec3 nearestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + (d1 / (d1 - d3)) * ab;
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + (d2 / (d2 - d6)) * ac;
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const float denominator = 1.0f / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

MeshCollider::MeshCollider(std::vector<glm::vec3> positions, std::vector<std::uint32_t> indices)
    : positions_(std::move(positions)), indices_(std::move(indices)) {
    if (indices_.empty()) throw engine::Error("a mesh collider needs at least one triangle");
    octree_.build(positions_, indices_);  // checks the indices, the positions and that it is closed
    std::vector<engine::Bounds3> boxes(indices_.size() / 3);
    normals_.resize(boxes.size());
    for (std::size_t t = 0; t < boxes.size(); ++t) {
        const glm::vec3 a = positions_[indices_[3 * t]], b = positions_[indices_[3 * t + 1]], c = positions_[indices_[3 * t + 2]];
        const glm::vec3 cross = glm::cross(b - a, c - a);
        const float length = glm::length(cross);
        if (!(length > 0.0f)) throw engine::Error("triangle " + std::to_string(t) + " has no area");
        normals_[t] = cross / length;
        boxes[t].extend(a);
        boxes[t].extend(b);
        boxes[t].extend(c);
    }
    boxes_.build(std::span<const engine::Bounds3>(boxes));
}

MeshCollider::Nearest MeshCollider::nearestAmong(const glm::vec3& point, const std::vector<std::uint32_t>& triangles) const {
    Nearest best{point, std::numeric_limits<float>::infinity(), 0};
    for (std::uint32_t t : triangles) {  // increasing indices: ties go to the lowest
        const glm::vec3 q = nearestPointOnTriangle(point, positions_[indices_[3 * t]], positions_[indices_[3 * t + 1]],
                                                   positions_[indices_[3 * t + 2]]);
        const float distance = glm::distance(point, q);
        if (distance < best.distance) best = {q, distance, t};
    }
    return best;
}

std::optional<MeshCollider::Nearest> MeshCollider::nearest(const glm::vec3& point, float radius) const {
    const Nearest best = nearestAmong(point, boxes_.withinRadius(point, radius));
    if (best.distance <= radius) return best;
    return std::nullopt;
}

MeshCollider::Nearest MeshCollider::nearest(const glm::vec3& point) const {
    // The triangle of the nearest box bounds the answer; every triangle that could beat it
    // has its box within that distance.
    const std::vector<spatial::Neighbour> first = boxes_.nearest(point, 1);
    const Nearest bound = nearestAmong(point, {first.front().index});
    return nearestAmong(point, boxes_.withinRadius(point, bound.distance));
}

}  // namespace physics

#include "point_cloud.h"

#include <engine/ray_sphere.h>

#include <array>
#include <cmath>
#include <map>
#include <tuple>

namespace meshio {

PointCloudShape::PointCloudShape(std::vector<glm::vec3> centers, float radius, std::vector<std::uint32_t> slots)
    : centers_(std::move(centers)), radius_(radius), slots_(std::move(slots)) {
    for (const glm::vec3& c : centers_) {
        bounds_.extend(c - glm::vec3(radius_));
        bounds_.extend(c + glm::vec3(radius_));
    }
}

engine::Bounds3 PointCloudShape::primitiveBounds(std::uint32_t point) const {
    const glm::vec3& c = centers_[point];
    return {c - glm::vec3(radius_), c + glm::vec3(radius_)};
}

bool PointCloudShape::intersect(const engine::Ray& ray, std::uint32_t point, engine::ShapeHit& hit) const {
    double root;
    float t;
    const glm::vec3& center = centers_[point];
    if (!engine::nearestSphereHit(ray, center, radius_, root, t)) return false;
    const glm::dvec3 p = glm::dvec3(ray.origin) + root * glm::dvec3(ray.direction);
    glm::dvec3 n = p - glm::dvec3(center);
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
    hit.t = t;
    hit.geometricNormal = glm::vec3(n);
    hit.shadingNormal = glm::vec3(n);
    hit.uv = glm::vec2(0.0f);
    hit.materialSlot = slots_.empty() ? 0 : slots_[point];
    return true;
}

bool PointCloudShape::occluded(const engine::Ray& ray, std::uint32_t point) const {
    double root;
    float t;
    return engine::nearestSphereHit(ray, centers_[point], radius_, root, t);
}

engine::TriangleMesh PointCloudShape::tessellate(float) const {
    static constexpr std::array<glm::vec3, 6> kCorners{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
    // Counter-clockwise from outside: +x, +y, +z and its mirror images.
    static constexpr std::array<std::array<std::uint32_t, 3>, 8> kFaces{
        {{0, 2, 4}, {4, 2, 1}, {1, 2, 5}, {5, 2, 0}, {4, 3, 0}, {1, 3, 4}, {5, 3, 1}, {0, 3, 5}}};
    engine::TriangleMesh mesh;
    mesh.positions.reserve(centers_.size() * kCorners.size());
    mesh.normals.reserve(centers_.size() * kCorners.size());
    mesh.indices.reserve(centers_.size() * kFaces.size() * 3);
    if (!slots_.empty()) mesh.faceMaterials.reserve(centers_.size() * kFaces.size());
    for (std::size_t point = 0; point < centers_.size(); ++point) {
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        for (const glm::vec3& corner : kCorners) {
            mesh.positions.push_back(centers_[point] + radius_ * corner);
            mesh.normals.push_back(corner);
        }
        for (const auto& face : kFaces) {
            mesh.indices.insert(mesh.indices.end(), {base + face[0], base + face[1], base + face[2]});
            if (!slots_.empty()) mesh.faceMaterials.push_back(slots_[point]);
        }
    }
    return mesh;
}

float defaultPointRadius(const std::vector<glm::vec3>& positions) {
    engine::Bounds3 bounds;
    for (const glm::vec3& p : positions) bounds.extend(p);
    const float diagonal = glm::length(bounds.upper - bounds.lower);
    return diagonal > 0.0f ? 0.005f * diagonal : 1.0f;
}

std::vector<std::uint32_t> colorSlots(const std::vector<glm::vec3>& colors, std::vector<glm::vec3>& palette) {
    using Key = std::tuple<float, float, float>;
    auto assign = [&](auto&& keyOf) {
        std::map<Key, std::uint32_t> slotOf;
        std::vector<std::uint32_t> slots;
        slots.reserve(colors.size());
        palette.clear();
        for (const glm::vec3& color : colors) {
            const glm::vec3 kept = keyOf(color);
            const auto [it, inserted] =
                slotOf.try_emplace(Key{kept.r, kept.g, kept.b}, static_cast<std::uint32_t>(palette.size()));
            if (inserted) palette.push_back(kept);
            slots.push_back(it->second);
        }
        return slots;
    };
    std::vector<std::uint32_t> slots = assign([](glm::vec3 c) { return c; });
    if (palette.size() <= kMaxColorSlots) return slots;
    constexpr float kLevels = 7.0f;  // 8 levels: 0, 1/7, ..., 1
    return assign([](glm::vec3 c) { return glm::round(glm::clamp(c, 0.0f, 1.0f) * kLevels) / kLevels; });
}

}  // namespace meshio

#include <spheres/sphere_set.h>

#include <engine/ray_sphere.h>

#include <array>

namespace spheres {

SphereSetShape::SphereSetShape(std::vector<glm::vec3> centers, float radius, std::vector<std::uint32_t> slots)
    : centers_(std::move(centers)), radius_(radius), slots_(std::move(slots)) {
    for (const glm::vec3& c : centers_) {
        bounds_.extend(c - glm::vec3(radius_));
        bounds_.extend(c + glm::vec3(radius_));
    }
}

engine::Bounds3 SphereSetShape::primitiveBounds(std::uint32_t sphere) const {
    const glm::vec3& c = centers_[sphere];
    return {c - glm::vec3(radius_), c + glm::vec3(radius_)};
}

bool SphereSetShape::intersect(const engine::Ray& ray, std::uint32_t sphere, engine::ShapeHit& hit) const {
    double root;
    float t;
    const glm::vec3& center = centers_[sphere];
    if (!engine::nearestSphereHit(ray, center, radius_, root, t)) return false;
    const glm::dvec3 p = glm::dvec3(ray.origin) + root * glm::dvec3(ray.direction);
    glm::dvec3 n = p - glm::dvec3(center);
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
    hit.t = t;
    hit.geometricNormal = glm::vec3(n);
    hit.shadingNormal = glm::vec3(n);
    hit.uv = glm::vec2(0.0f);
    hit.materialSlot = slots_.empty() ? 0 : slots_[sphere];
    return true;
}

bool SphereSetShape::occluded(const engine::Ray& ray, std::uint32_t sphere) const {
    double root;
    float t;
    return engine::nearestSphereHit(ray, centers_[sphere], radius_, root, t);
}

engine::TriangleMesh SphereSetShape::tessellate(float) const {
    static constexpr std::array<glm::vec3, 6> kCorners{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
    // Counter-clockwise from outside: +x, +y, +z and its mirror images.
    static constexpr std::array<std::array<std::uint32_t, 3>, 8> kFaces{
        {{0, 2, 4}, {4, 2, 1}, {1, 2, 5}, {5, 2, 0}, {4, 3, 0}, {1, 3, 4}, {5, 3, 1}, {0, 3, 5}}};
    engine::TriangleMesh mesh;
    mesh.positions.reserve(centers_.size() * kCorners.size());
    mesh.normals.reserve(centers_.size() * kCorners.size());
    mesh.indices.reserve(centers_.size() * kFaces.size() * 3);
    if (!slots_.empty()) mesh.faceMaterials.reserve(centers_.size() * kFaces.size());
    for (std::size_t sphere = 0; sphere < centers_.size(); ++sphere) {
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        for (const glm::vec3& corner : kCorners) {
            mesh.positions.push_back(centers_[sphere] + radius_ * corner);
            mesh.normals.push_back(corner);
        }
        for (const auto& face : kFaces) {
            mesh.indices.insert(mesh.indices.end(), {base + face[0], base + face[1], base + face[2]});
            if (!slots_.empty()) mesh.faceMaterials.push_back(slots_[sphere]);
        }
    }
    return mesh;
}

}  // namespace spheres

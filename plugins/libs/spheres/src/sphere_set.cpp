#include <spheres/sphere_set.h>

#include <engine/error.h>
#include <engine/ray_sphere.h>

#include <array>
#include <string>

namespace spheres {

SphereSetShape::SphereSetShape(std::vector<glm::vec3> centers, float radius, std::vector<std::uint32_t> slots)
    : centers_(std::move(centers)), radius_(radius), slots_(std::move(slots)) {
    computeBounds();
}

SphereSetShape::SphereSetShape(std::vector<glm::vec3> centers, std::vector<float> radii, std::vector<glm::vec3> colors)
    : centers_(std::move(centers)), radii_(std::move(radii)), colors_(std::move(colors)) {
    if (radii_.size() != centers_.size() || (!colors_.empty() && colors_.size() != centers_.size()))
        throw engine::Error("a sphere set of " + std::to_string(centers_.size()) + " centres was given " +
                            std::to_string(radii_.size()) + " radii and " + std::to_string(colors_.size()) + " colours");
    computeBounds();
}

void SphereSetShape::computeBounds() {
    for (std::uint32_t sphere = 0; sphere < primitiveCount(); ++sphere) bounds_.extend(primitiveBounds(sphere));
}

engine::Bounds3 SphereSetShape::primitiveBounds(std::uint32_t sphere) const {
    const glm::vec3& c = centers_[sphere];
    const glm::vec3 r(radius(sphere));
    return {c - r, c + r};
}

bool SphereSetShape::intersect(const engine::Ray& ray, std::uint32_t sphere, engine::ShapeHit& hit) const {
    double root;
    float t;
    const glm::vec3& center = centers_[sphere];
    if (!engine::nearestSphereHit(ray, center, radius(sphere), root, t)) return false;
    const glm::dvec3 p = glm::dvec3(ray.origin) + root * glm::dvec3(ray.direction);
    glm::dvec3 n = p - glm::dvec3(center);
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
    hit.t = t;
    hit.geometricNormal = glm::vec3(n);
    hit.shadingNormal = glm::vec3(n);
    hit.uv = glm::vec2(0.0f);
    hit.materialSlot = slots_.empty() ? 0 : slots_[sphere];
    hit.color = color(sphere);
    return true;
}

bool SphereSetShape::occluded(const engine::Ray& ray, std::uint32_t sphere) const {
    double root;
    float t;
    return engine::nearestSphereHit(ray, centers_[sphere], radius(sphere), root, t);
}

engine::TriangleMesh SphereSetShape::tessellate(float) const {
    static constexpr std::array<glm::vec3, 6> kCorners{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
    // Counter-clockwise from outside: +x, +y, +z and its mirror images.
    static constexpr std::array<std::array<std::uint32_t, 3>, 8> kFaces{
        {{0, 2, 4}, {4, 2, 1}, {1, 2, 5}, {5, 2, 0}, {4, 3, 0}, {1, 3, 4}, {5, 3, 1}, {0, 3, 5}}};
    engine::TriangleMesh mesh;
    mesh.positions.reserve(centers_.size() * kCorners.size());
    mesh.normals.reserve(centers_.size() * kCorners.size());
    if (!colors_.empty()) mesh.colors.reserve(centers_.size() * kCorners.size());
    mesh.indices.reserve(centers_.size() * kFaces.size() * 3);
    if (!slots_.empty()) mesh.faceMaterials.reserve(centers_.size() * kFaces.size());
    for (std::uint32_t sphere = 0; sphere < primitiveCount(); ++sphere) {
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        for (const glm::vec3& corner : kCorners) {
            mesh.positions.push_back(centers_[sphere] + radius(sphere) * corner);
            mesh.normals.push_back(corner);
            if (!colors_.empty()) mesh.colors.push_back(colors_[sphere]);
        }
        for (const auto& face : kFaces) {
            mesh.indices.insert(mesh.indices.end(), {base + face[0], base + face[1], base + face[2]});
            if (!slots_.empty()) mesh.faceMaterials.push_back(slots_[sphere]);
        }
    }
    return mesh;
}

}  // namespace spheres

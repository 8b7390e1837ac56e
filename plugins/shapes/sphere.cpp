#include "sphere.h"

#include <engine/ray_sphere.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shapes {

namespace {

glm::vec2 sphericalUv(const glm::dvec3& unitNormal) {
    const double theta = std::acos(std::clamp(unitNormal.y, -1.0, 1.0));
    double phi = std::atan2(-unitNormal.z, unitNormal.x);
    if (phi < 0.0) phi += 2.0 * std::numbers::pi;
    return {static_cast<float>(phi / (2.0 * std::numbers::pi)), static_cast<float>(1.0 - theta / std::numbers::pi)};
}

// The point of the unit sphere at polar angle theta and azimuth phi (see sphere.h).
glm::vec3 unitSpherePoint(double theta, double phi) {
    return glm::vec3(static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
                     static_cast<float>(-std::sin(theta) * std::sin(phi)));
}

}  // namespace

SphereShape::SphereShape(glm::vec3 center, float radius) : center_(center), radius_(radius) {
    bounds_.extend(center - glm::vec3(radius));
    bounds_.extend(center + glm::vec3(radius));
}

bool SphereShape::intersect(const engine::Ray& ray, std::uint32_t, engine::ShapeHit& hit) const {
    double root;
    float t;
    if (!engine::nearestSphereHit(ray, center_, radius_, root, t)) return false;
    const glm::dvec3 p = glm::dvec3(ray.origin) + root * glm::dvec3(ray.direction);
    glm::dvec3 n = p - glm::dvec3(center_);
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
    hit.t = t;
    hit.geometricNormal = glm::vec3(n);
    hit.shadingNormal = glm::vec3(n);
    hit.uv = sphericalUv(n);
    hit.materialSlot = 0;
    return true;
}

bool SphereShape::occluded(const engine::Ray& ray, std::uint32_t) const {
    double root;
    float t;
    return engine::nearestSphereHit(ray, center_, radius_, root, t);
}

SphereShape::Resolution SphereShape::resolutionFor(float tolerance) const {
    // A triangle with its corners on the sphere deviates from it by at most
    // r * (1 - cos(beta)), beta being the angular radius of its circumscribed cap. The cells of
    // a UV sphere with angular steps alpha have caps of at most about alpha / sqrt(2) (half the
    // cell's diagonal), so alpha = sqrt(2) * beta would just meet the tolerance; 1.35 leaves a
    // margin for float rounding. Measured: the chord error stays below 0.85 * tolerance.
    constexpr int kMinRings = 3;
    constexpr int kMinSegments = 6;
    if (!(tolerance > 0.0f)) return {kMaxRings, kMaxSegments};
    const double relative = std::min(1.0, double(tolerance) / double(radius_));
    const double alpha = 1.35 * std::acos(1.0 - relative);
    auto steps = [alpha](double range, int lower, int upper) {
        const double n = std::ceil(range / alpha);
        return n >= upper ? upper : std::max(lower, static_cast<int>(n));
    };
    return {steps(std::numbers::pi, kMinRings, kMaxRings), steps(2.0 * std::numbers::pi, kMinSegments, kMaxSegments)};
}

engine::TriangleMesh SphereShape::tessellate(float tolerance) const {
    const auto [rings, segments] = resolutionFor(tolerance);
    engine::TriangleMesh mesh;
    // (rings + 1) x (segments + 1) vertices: the seam column is duplicated so that u runs to 1,
    // and each pole is a row of vertices whose u sits at the middle of its triangle.
    const std::size_t columns = std::size_t(segments) + 1;
    const std::size_t vertexCount = (std::size_t(rings) + 1) * columns;
    mesh.positions.reserve(vertexCount);
    mesh.normals.reserve(vertexCount);
    mesh.uvs.reserve(vertexCount);
    for (int i = 0; i <= rings; ++i) {
        const double theta = std::numbers::pi * i / rings;
        const bool pole = i == 0 || i == rings;
        for (int j = 0; j <= segments; ++j) {
            // The top pole's column j serves the triangle (j, j + 1) below it, the bottom pole's
            // column j the triangle (j - 1, j) above it.
            double column = j;
            if (i == 0) column = std::min(j + 0.5, double(segments));
            if (i == rings) column = std::max(j - 0.5, 0.0);
            const double u = column / segments;
            const glm::vec3 n = pole ? glm::vec3(0.0f, i == 0 ? 1.0f : -1.0f, 0.0f) : unitSpherePoint(theta, (2.0 * std::numbers::pi) * u);
            mesh.positions.push_back(center_ + radius_ * n);
            mesh.normals.push_back(n);
            mesh.uvs.emplace_back(static_cast<float>(u), static_cast<float>(1.0 - double(i) / rings));
        }
    }
    auto vertex = [columns](int ring, int segment) {
        return static_cast<std::uint32_t>(std::size_t(ring) * columns + std::size_t(segment));
    };
    mesh.indices.reserve(std::size_t(segments) * (std::size_t(rings) - 1) * 6);
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            // Seen from outside with +y up: a = top left, b = bottom left, c = bottom right,
            // d = top right (u grows to the right). The triangle that would collapse onto a
            // pole is left out.
            const std::uint32_t a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
            if (i != rings - 1) mesh.indices.insert(mesh.indices.end(), {a, b, c});
            if (i != 0) mesh.indices.insert(mesh.indices.end(), {a, c, d});
        }
    }
    return mesh;
}

}  // namespace shapes

namespace shapes {

// The same hit and uv parameterisation as intersect(), in GLSL. The discriminant comes from
// the distance of the centre to the line, as in engine::nearestSphereHit(), which keeps small spheres far
// away accurate in float.
std::optional<engine::ShaderShape> SphereShape::shaderShape() const {
    static const char* const kSource = R"glsl(
bool shapeIntersect(vec3 origin, vec3 direction, out float t, out vec3 normal, out vec2 uv) {
    vec3 center = vec3(shapeParameters[0], shapeParameters[1], shapeParameters[2]);
    float radius = shapeParameters[3];
    vec3 f = origin - center;
    float a = dot(direction, direction);
    float b = dot(f, direction);
    vec3 closest = f - (b / a) * direction;
    float discriminant = radius * radius - dot(closest, closest);
    if (discriminant < 0.0) return false;
    float c = dot(f, f) - radius * radius;
    float q = -b - (b >= 0.0 ? 1.0 : -1.0) * sqrt(a * discriminant);
    float t0 = q != 0.0 ? c / q : 0.0;
    float t1 = q / a;
    if (t0 > t1) { float s = t0; t0 = t1; t1 = s; }
    t = t0 >= 0.0 ? t0 : t1;
    if (t < 0.0) return false;
    normal = (origin + t * direction - center) / radius;
    float phi = atan(-normal.z, normal.x);
    if (phi < 0.0) phi += 6.28318530717959;
    uv = vec2(phi / 6.28318530717959, 1.0 - acos(clamp(normal.y, -1.0, 1.0)) / 3.14159265358979);
    return true;
}
)glsl";
    return engine::ShaderShape{kSource, {center_.x, center_.y, center_.z, radius_}};
}

}  // namespace shapes

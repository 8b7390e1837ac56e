#include "primitives.h"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace shapes {

namespace {

std::uint32_t vertexCount(const engine::TriangleMesh& mesh) { return static_cast<std::uint32_t>(mesh.positions.size()); }

void addVertex(engine::TriangleMesh& mesh, glm::vec3 position, glm::vec3 normal, glm::vec2 uv) {
    mesh.positions.push_back(position);
    mesh.normals.push_back(normal);
    mesh.uvs.push_back(uv);
}

// A planar rectangle from `origin` spanned by `right` (u) and `up` (v): counter-clockwise seen
// from the side right x up points to.
void addFace(engine::TriangleMesh& mesh, glm::vec3 origin, glm::vec3 right, glm::vec3 up) {
    const glm::vec3 normal = glm::normalize(glm::cross(right, up));
    const std::uint32_t first = vertexCount(mesh);
    addVertex(mesh, origin, normal, {0.0f, 0.0f});
    addVertex(mesh, origin + right, normal, {1.0f, 0.0f});
    addVertex(mesh, origin + right + up, normal, {1.0f, 1.0f});
    addVertex(mesh, origin + up, normal, {0.0f, 1.0f});
    mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
}

// A fan of `segments` triangles from `center` to the rim points `point(phi)`, all with normal
// `normal` and uvs `uv(p)`. The triangles follow increasing phi, or the reverse if `reverse`.
template <class Rim, class Uv>
void addFan(engine::TriangleMesh& mesh, glm::vec3 center, glm::vec3 normal, int segments, Rim point, Uv uv,
            bool reverse) {
    const std::uint32_t hub = vertexCount(mesh);
    addVertex(mesh, center, normal, uv(center));
    for (int j = 0; j < segments; ++j) {
        const glm::vec3 p = point((2.0 * std::numbers::pi) * j / segments);
        addVertex(mesh, p, normal, uv(p));
    }
    for (int j = 0; j < segments; ++j) {
        const std::uint32_t a = hub + 1 + std::uint32_t(j);
        const std::uint32_t b = hub + 1 + std::uint32_t((j + 1) % segments);
        if (reverse) mesh.indices.insert(mesh.indices.end(), {hub, b, a});
        else mesh.indices.insert(mesh.indices.end(), {hub, a, b});
    }
}

}  // namespace

engine::TriangleMesh makeQuad(glm::vec2 size) {
    engine::TriangleMesh mesh;
    addFace(mesh, glm::vec3(-0.5f * size.x, -0.5f * size.y, 0.0f), glm::vec3(size.x, 0.0f, 0.0f),
            glm::vec3(0.0f, size.y, 0.0f));
    return mesh;
}

engine::TriangleMesh makeBox(glm::vec3 size) {
    const glm::vec3 h = 0.5f * size;
    const glm::vec3 x(size.x, 0.0f, 0.0f), y(0.0f, size.y, 0.0f), z(0.0f, 0.0f, size.z);
    engine::TriangleMesh mesh;
    addFace(mesh, {-h.x, -h.y, h.z}, x, y);    // +z (front)
    addFace(mesh, {h.x, -h.y, -h.z}, -x, y);   // -z (back)
    addFace(mesh, {h.x, -h.y, h.z}, -z, y);    // +x (right)
    addFace(mesh, {-h.x, -h.y, -h.z}, z, y);   // -x (left)
    addFace(mesh, {-h.x, h.y, h.z}, x, -z);    // +y (top)
    addFace(mesh, {-h.x, -h.y, -h.z}, x, z);   // -y (bottom)
    return mesh;
}

engine::TriangleMesh makeDisk(float radius, int segments) {
    engine::TriangleMesh mesh;
    auto rim = [radius](double phi) {
        // Counter-clockwise seen from +z, the side the disk faces.
        return glm::vec3(float(radius * std::cos(phi)), float(radius * std::sin(phi)), 0.0f);
    };
    auto uv = [radius](glm::vec3 p) { return glm::vec2(0.5f + p.x / (2.0f * radius), 0.5f + p.y / (2.0f * radius)); };
    addFan(mesh, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f), segments, rim, uv, false);
    return mesh;
}

engine::TriangleMesh makeCylinder(float radius, float height, int segments, bool caps) {
    engine::TriangleMesh mesh;
    const float halfHeight = 0.5f * height;
    // The side: two rows of segments + 1 vertices (the seam is duplicated so that u reaches 1).
    for (int j = 0; j <= segments; ++j) {
        const double phi = (2.0 * std::numbers::pi) * j / segments;
        const glm::vec3 n(float(std::cos(phi)), 0.0f, float(-std::sin(phi)));
        const float u = float(j) / float(segments);
        addVertex(mesh, glm::vec3(radius * n.x, -halfHeight, radius * n.z), n, {u, 0.0f});
        addVertex(mesh, glm::vec3(radius * n.x, halfHeight, radius * n.z), n, {u, 1.0f});
    }
    for (int j = 0; j < segments; ++j) {
        const std::uint32_t bottom = 2 * std::uint32_t(j), top = bottom + 1, nextBottom = bottom + 2, nextTop = bottom + 3;
        mesh.indices.insert(mesh.indices.end(), {top, bottom, nextBottom, top, nextBottom, nextTop});
    }
    if (caps) {
        auto rim = [radius](float y) {
            return [radius, y](double phi) {
                return glm::vec3(float(radius * std::cos(phi)), y, float(-radius * std::sin(phi)));
            };
        };
        const float scale = 1.0f / (2.0f * radius);
        // Counter-clockwise in phi = atan2(-z, x) is counter-clockwise seen from +y.
        addFan(mesh, glm::vec3(0.0f, halfHeight, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f), segments, rim(halfHeight),
               [scale](glm::vec3 p) { return glm::vec2(0.5f + p.x * scale, 0.5f - p.z * scale); }, false);
        addFan(mesh, glm::vec3(0.0f, -halfHeight, 0.0f), glm::vec3(0.0f, -1.0f, 0.0f), segments, rim(-halfHeight),
               [scale](glm::vec3 p) { return glm::vec2(0.5f + p.x * scale, 0.5f + p.z * scale); }, true);
    }
    return mesh;
}

}  // namespace shapes

#pragma once

// Closed triangle meshes with a known inside, for the closed-mesh octree's tests and benchmark
// (bench/spatial_bench.cpp).

#include "test_shapes.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace spatial_test {

struct IndexedMesh {
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;

    void append(const IndexedMesh& other) {
        const auto base = std::uint32_t(positions.size());
        positions.insert(positions.end(), other.positions.begin(), other.positions.end());
        for (const std::uint32_t i : other.indices) indices.push_back(base + i);
    }
};

// The solid tests' torus about the z axis (tests/solid/test_shapes.h: a welded grid of
// around x tube quads, so every edge has two triangles), in float, moved to `centre`.
inline IndexedMesh torusMesh(float majorRadius, float tubeRadius, int around, int tube, glm::vec3 centre = glm::vec3(0.0f)) {
    const solid_test::Mesh torus = solid_test::torus(majorRadius, tubeRadius, around, tube);
    IndexedMesh mesh;
    for (const glm::dvec3& p : torus.points) mesh.positions.push_back(centre + glm::vec3(p));
    mesh.indices = torus.indices;
    return mesh;
}

// Signed distance to the exact torus of torusMesh (negative inside).
inline float torusDistance(const glm::vec3& p, float majorRadius, float tubeRadius, glm::vec3 centre = glm::vec3(0.0f)) {
    const glm::vec3 q = p - centre;
    const float radial = std::sqrt(q.x * q.x + q.y * q.y) - majorRadius;
    return std::sqrt(radial * radial + q.z * q.z) - tubeRadius;
}

// An axis-aligned box of twelve triangles on eight shared corners (the solid tests' box gives
// each face its own vertices, which is not closed by index).
inline IndexedMesh boxMesh(const glm::vec3& lower, const glm::vec3& upper) {
    IndexedMesh mesh;
    for (int corner = 0; corner < 8; ++corner)
        mesh.positions.push_back({corner & 1 ? upper.x : lower.x, corner & 2 ? upper.y : lower.y, corner & 4 ? upper.z : lower.z});
    // Each face as two triangles, by the corners' bit patterns.
    const std::uint32_t faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    for (const auto& f : faces) mesh.indices.insert(mesh.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
    return mesh;
}

// Crossings of the ray from p along d with every triangle (Moller and Trumbore 1997, in double).
inline int rayCrossings(const IndexedMesh& mesh, const glm::dvec3& p, const glm::dvec3& d) {
    int count = 0;
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        const glm::dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]), c(mesh.positions[mesh.indices[t + 2]]);
        const glm::dvec3 e1 = b - a, e2 = c - a, h = glm::cross(d, e2);
        const double det = glm::dot(e1, h);
        if (det == 0.0) continue;
        const glm::dvec3 s = p - a;
        const double u = glm::dot(s, h) / det;
        if (u < 0.0 || u > 1.0) continue;
        const glm::dvec3 q = glm::cross(s, e1);
        const double v = glm::dot(d, q) / det;
        if (v < 0.0 || u + v > 1.0) continue;
        if (glm::dot(e2, q) / det > 0.0) ++count;
    }
    return count;
}

}  // namespace spatial_test

#pragma once

// Triangle meshes of test solids, counter-clockwise seen from outside.

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace solid_test {

struct Mesh {
    std::vector<glm::dvec3> points;
    std::vector<std::uint32_t> indices;

    void append(const Mesh& other) {
        const auto base = std::uint32_t(points.size());
        points.insert(points.end(), other.points.begin(), other.points.end());
        for (std::uint32_t i : other.indices) indices.push_back(base + i);
    }
    void flip() {
        for (std::size_t t = 0; t + 2 < indices.size(); t += 3) std::swap(indices[t + 1], indices[t + 2]);
    }
};

// An axis-aligned box whose every face is an n x n grid of quads (two triangles each), so
// that its edges carry n - 1 inner points each.
inline Mesh box(const glm::dvec3& lo, const glm::dvec3& hi, int n = 1) {
    Mesh mesh;
    // Each face: an origin corner and two edge vectors whose cross product points outwards.
    const glm::dvec3 e = hi - lo;
    struct Side {
        glm::dvec3 origin, a, b;
    };
    const Side sides[6] = {
        {lo, {0, e.y, 0}, {e.x, 0, 0}},                      // z = lo (normal -z)
        {{lo.x, lo.y, hi.z}, {e.x, 0, 0}, {0, e.y, 0}},      // z = hi
        {lo, {e.x, 0, 0}, {0, 0, e.z}},                      // y = lo
        {{lo.x, hi.y, lo.z}, {0, 0, e.z}, {e.x, 0, 0}},      // y = hi
        {lo, {0, 0, e.z}, {0, e.y, 0}},                      // x = lo
        {{hi.x, lo.y, lo.z}, {0, e.y, 0}, {0, 0, e.z}},      // x = hi
    };
    for (const Side& side : sides) {
        const auto base = std::uint32_t(mesh.points.size());
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) mesh.points.push_back(side.origin + side.a * (double(i) / n) + side.b * (double(j) / n));
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::uint32_t p = base + std::uint32_t(j * (n + 1) + i);
                const std::uint32_t q = p + 1, r = p + std::uint32_t(n + 1), s = r + 1;
                mesh.indices.insert(mesh.indices.end(), {p, q, s, p, s, r});
            }
    }
    return mesh;
}

// A torus about the z axis: a grid of `around` x `tube` quads. Each grid quad is planar (it is
// symmetric about the meridian plane between its two meridians), so each merges into a face.
inline Mesh torus(double major, double minor, int around, int tube) {
    Mesh mesh;
    const double tau = 2.0 * std::numbers::pi;
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) {
            const double u = tau * i / around, v = tau * j / tube;
            const double rho = major + minor * std::cos(v);
            mesh.points.push_back({rho * std::cos(u), rho * std::sin(u), minor * std::sin(v)});
        }
    auto index = [&](int i, int j) { return std::uint32_t((i % around) * tube + (j % tube)); };
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) {
            const std::uint32_t p = index(i, j), q = index(i + 1, j), r = index(i + 1, j + 1), s = index(i, j + 1);
            mesh.indices.insert(mesh.indices.end(), {p, q, r, p, r, s});
        }
    return mesh;
}

// A latitude-longitude sphere: pole fans and quad bands.
inline Mesh sphere(const glm::dvec3& centre, double radius, int slices, int stacks) {
    Mesh mesh;
    const double pi = std::numbers::pi;
    mesh.points.push_back(centre + glm::dvec3(0, 0, radius));
    for (int k = 1; k < stacks; ++k)
        for (int i = 0; i < slices; ++i) {
            const double theta = pi * k / stacks, phi = 2.0 * pi * i / slices;
            mesh.points.push_back(centre + radius * glm::dvec3(std::sin(theta) * std::cos(phi),
                                                               std::sin(theta) * std::sin(phi), std::cos(theta)));
        }
    mesh.points.push_back(centre - glm::dvec3(0, 0, radius));
    const auto south = std::uint32_t(mesh.points.size() - 1);
    auto ring = [&](int k, int i) { return std::uint32_t(1 + (k - 1) * slices + (i % slices)); };
    for (int i = 0; i < slices; ++i) mesh.indices.insert(mesh.indices.end(), {0u, ring(1, i), ring(1, i + 1)});
    for (int k = 1; k + 1 < stacks; ++k)
        for (int i = 0; i < slices; ++i) {
            const std::uint32_t p = ring(k, i), q = ring(k + 1, i), r = ring(k + 1, i + 1), s = ring(k, i + 1);
            mesh.indices.insert(mesh.indices.end(), {p, q, r, p, r, s});
        }
    for (int i = 0; i < slices; ++i) mesh.indices.insert(mesh.indices.end(), {south, ring(stacks - 1, i + 1), ring(stacks - 1, i)});
    return mesh;
}

}  // namespace solid_test

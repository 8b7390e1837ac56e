#pragma once

// The triangles of an n x n grid of vertices numbered row by row, two per cell, for the
// benchmarks' heightfields.

#include <engine/geometry.h>

#include <cstdint>

namespace bench {

inline void addGridTriangles(engine::TriangleMesh& mesh, int n) {
    mesh.indices.reserve(std::size_t(n - 1) * (n - 1) * 6);
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const std::uint32_t a = std::uint32_t(j * n + i), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
        }
}

}  // namespace bench

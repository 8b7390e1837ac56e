#include "planet.h"

#include <terrain/random.h>

#include <engine/error.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>

namespace terrain {

engine::TriangleMesh buildPlanet(const PlanetParams& params) {
    if (params.subdivisions < 0 || params.subdivisions > kMaxPlanetSubdivisions)
        throw engine::Error("planet subdivisions must be in [0, " + std::to_string(kMaxPlanetSubdivisions) + "]");
    if (!(params.H > 0.0) || !(params.d >= 0.0) || !(params.radius > 0.0f))
        throw engine::Error("planet needs H > 0, d >= 0 and radius > 0");

    // The icosahedron: (0, +-1, +-phi) and its cyclic permutations, normalized.
    const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::dvec3> directions = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                                          {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                                          {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
    for (glm::dvec3& v : directions) v = glm::normalize(v);
    std::vector<std::uint32_t> triangles = {0, 11, 5, 0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                                            4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9,  4, 3,  4,  2, 3, 2, 6, 3,
                                            6, 8,  3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8,  6, 7, 9, 8, 1};
    // Displacements are relative to the radius; each vertex draws from its own stream, keyed
    // by its index (assigned in a fixed order), so the planet is the same on every machine.
    std::vector<double> radii;
    for (std::size_t i = 0; i < directions.size(); ++i) {
        SplitMix64 stream = pointStream(params.seed, i);
        radii.push_back(params.radius + params.d * standardNormal(stream));
    }

    for (int level = 1; level <= params.subdivisions; ++level) {
        const double deviation = deterministicPow(0.5, 0.5 * level * params.H) * params.d;
        std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
        midpoints.reserve(triangles.size());
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
            const auto [it, inserted] = midpoints.emplace(key, std::uint32_t(directions.size()));
            if (inserted) {
                directions.push_back(glm::normalize(directions[a] + directions[b]));
                SplitMix64 stream = pointStream(params.seed, directions.size() - 1);
                radii.push_back(0.5 * (radii[a] + radii[b]) + deviation * standardNormal(stream));
            }
            return it->second;
        };
        std::vector<std::uint32_t> next;
        next.reserve(triangles.size() * 4);
        for (std::size_t t = 0; t < triangles.size(); t += 3) {
            const std::uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
            const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
        }
        triangles = std::move(next);
    }

    engine::TriangleMesh mesh;
    mesh.positions.reserve(directions.size());
    const double floor = params.ocean ? double(params.radius) + params.seaLevel : -1e300;
    for (std::size_t i = 0; i < directions.size(); ++i)
        mesh.positions.push_back(glm::vec3(directions[i] * std::max(radii[i], floor)));
    mesh.indices = std::move(triangles);
    // Smooth normals: face normals summed with their areas as weights.
    std::vector<glm::dvec3> sums(mesh.positions.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        const glm::dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]),
            c(mesh.positions[mesh.indices[t + 2]]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k) sums[mesh.indices[t + std::size_t(k)]] += n;
    }
    mesh.normals.reserve(sums.size());
    for (std::size_t i = 0; i < sums.size(); ++i)
        mesh.normals.push_back(glm::length(sums[i]) > 0.0 ? glm::vec3(glm::normalize(sums[i])) : glm::vec3(directions[i]));
    return mesh;
}

}  // namespace terrain

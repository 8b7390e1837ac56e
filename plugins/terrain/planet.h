#pragma once

// A fractal planet: midpoint displacement on a subdivided icosahedron. Every subdivision
// splits each triangle into four at its edge midpoints; a new vertex lies in the direction of
// its edge's midpoint, at the mean of the edge ends' radii plus a normal displacement of
// deviation d_n = (1/2)^(n H / 2) d at subdivision n, as diamond-square does on the plane
// (the 12 icosahedron vertices are stage 0, deviation d).

#include <engine/geometry.h>

#include <cstdint>

namespace terrain {

inline constexpr int kMaxPlanetSubdivisions = 9;  // 20 * 4^9 = 5.2 million triangles, ~130 MB

struct PlanetParams {
    float radius = 1.0f;
    int subdivisions = 6;
    double H = 1.6;
    double d = 0.05;  // metres, along the radius
    std::uint64_t seed = 1;
    // With an ocean, radii below radius + seaLevel are raised to it (a smooth sea).
    bool ocean = false;
    float seaLevel = 0.0f;
};

// Positions and smooth normals (no uvs), counter-clockwise seen from outside.
engine::TriangleMesh buildPlanet(const PlanetParams& params);

}  // namespace terrain

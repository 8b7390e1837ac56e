#pragma once

// A triangle mesh in double precision: the exchange format between the solid-modelling steps
// (a level set's isosurface, a boolean's result) and the B-rep built from it.

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace solid {

struct Mesh {
    std::vector<glm::dvec3> points;
    std::vector<std::uint32_t> indices;    // 3 per triangle, counter-clockwise seen from outside
    std::vector<std::uint32_t> materials;  // empty, or one slot per triangle

    std::size_t triangleCount() const { return indices.size() / 3; }
};

}  // namespace solid

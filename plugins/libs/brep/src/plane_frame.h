#pragma once

// Coordinates in a plane: an orthonormal basis (u, v) with u x v = normal, so that a polygon
// counter-clockwise about the normal is counter-clockwise in (u, v).

#include <glm/glm.hpp>

#include <cmath>

namespace solid {

struct PlaneFrame {
    glm::dvec3 u, v;

    explicit PlaneFrame(const glm::dvec3& normal) {
        // Start from the axis least aligned with the normal, for a well-conditioned cross product.
        const glm::dvec3 a = std::abs(normal.x) < 0.6 ? glm::dvec3(1, 0, 0)
                             : std::abs(normal.y) < 0.6 ? glm::dvec3(0, 1, 0)
                                                         : glm::dvec3(0, 0, 1);
        u = glm::normalize(glm::cross(a, normal));
        v = glm::cross(normal, u);
    }
    glm::dvec2 project(const glm::dvec3& p) const { return {glm::dot(p, u), glm::dot(p, v)}; }
};

}  // namespace solid

#pragma once

// Cloth self-collision by proximity repulsion (Bridson, Fedkiw and Anderson 2002, section 7.1):
// every vertex closer than the thickness to a triangle it is not a corner of is pushed apart
// from it along the triangle's normal, to the thickness, on the side the vertex was on at the
// substep's start, by an impulse shared between the vertex and the triangle's corners by their
// masses and barycentric weights (momentum is conserved). Candidates come from the spatial
// library's RegionTree of the triangles' boxes grown by the thickness.
//
// This is repulsion without the paper's continuous collision detection: a vertex that passes
// through a triangle by more than the thickness within one substep is not caught.

#include "mass_spring.h"

#include <cstdint>
#include <vector>

namespace physics {

inline constexpr int kSelfCollisionPasses = 2;  // Gauss-Seidel passes over the vertices per substep

// Throws InvalidSetting at "thickness" when a vertex of the rest shape (`indices`: three per
// triangle) is already within `thickness` of a triangle it is not a corner of, where the
// repulsion would tear the sheet apart from the first step.
void checkSelfCollisionAtRest(const std::vector<std::uint32_t>& indices, const std::vector<glm::vec3>& rest, float thickness);

// Repels the vertex-triangle pairs closer than `thickness`; `start` are the positions at the
// substep's start (they give each pair its side), h the substep. Sequential, vertices in index
// order and each vertex's triangles in index order: the same bits on any thread count.
void repelSelfCollisions(const MassSpringSystem& system, const std::vector<std::uint32_t>& indices,
                         std::vector<glm::vec3>& positions, std::vector<glm::vec3>& velocities,
                         const std::vector<glm::vec3>& start, float thickness, float h);

// The smallest distance between a vertex and a triangle it is not a corner of, searched within
// `reach` (`reach` when none is closer).
float closestNonAdjacentDistance(const std::vector<std::uint32_t>& indices, const std::vector<glm::vec3>& positions, float reach);

}  // namespace physics

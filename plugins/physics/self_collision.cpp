#include "self_collision.h"

#include "invalid_setting.h"
#include "surface_colliders.h"

#include <spatial/region_tree.h>

#include <string>

namespace physics {

namespace {

spatial::RegionTree<3> triangleBoxes(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices,
                                     float grow) {
    std::vector<engine::Bounds3> boxes(indices.size() / 3);
    for (std::size_t t = 0; t < boxes.size(); ++t) {
        for (int k = 0; k < 3; ++k) boxes[t].extend(positions[indices[3 * t + std::size_t(k)]]);
        boxes[t].lower -= glm::vec3(grow);
        boxes[t].upper += glm::vec3(grow);
    }
    spatial::RegionTree<3> tree;
    tree.build(std::span<const engine::Bounds3>(boxes));
    return tree;
}

bool isCorner(const std::vector<std::uint32_t>& indices, std::uint32_t triangle, std::size_t vertex) {
    return indices[3 * triangle] == vertex || indices[3 * triangle + 1] == vertex || indices[3 * triangle + 2] == vertex;
}

// The barycentric weights of q in triangle abc (q in its plane).
glm::vec3 barycentric(const glm::vec3& q, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 ab = b - a, ac = c - a, aq = q - a;
    const float d00 = glm::dot(ab, ab), d01 = glm::dot(ab, ac), d11 = glm::dot(ac, ac);
    const float d20 = glm::dot(aq, ab), d21 = glm::dot(aq, ac);
    const float denominator = d00 * d11 - d01 * d01;
    if (!(denominator > 0.0f)) return glm::vec3(1.0f / 3.0f);
    const float v = (d11 * d20 - d01 * d21) / denominator, w = (d00 * d21 - d01 * d20) / denominator;
    return glm::vec3(1.0f - v - w, v, w);
}

}  // namespace

void checkSelfCollisionAtRest(const std::vector<std::uint32_t>& indices, const std::vector<glm::vec3>& rest, float thickness) {
    const float closest = closestNonAdjacentDistance(indices, rest, thickness);
    if (closest < thickness)
        throw InvalidSetting("thickness", "self-collision keeps vertices " + std::to_string(thickness) +
                                              " m from the triangles they are not corners of, but at rest one is " +
                                              std::to_string(closest) + " m from one; use a smaller thickness");
}

float closestNonAdjacentDistance(const std::vector<std::uint32_t>& indices, const std::vector<glm::vec3>& positions, float reach) {
    const spatial::RegionTree<3> tree = triangleBoxes(positions, indices, reach);
    float closest = reach;
    for (std::size_t i = 0; i < positions.size(); ++i)
        for (std::uint32_t t : tree.containing(positions[i])) {
            if (isCorner(indices, t, i)) continue;
            const glm::vec3 q = nearestPointOnTriangle(positions[i], positions[indices[3 * t]], positions[indices[3 * t + 1]],
                                                       positions[indices[3 * t + 2]]);
            closest = std::min(closest, glm::distance(positions[i], q));
        }
    return closest;
}

void repelSelfCollisions(const MassSpringSystem& system, const std::vector<std::uint32_t>& indices,
                         std::vector<glm::vec3>& positions, std::vector<glm::vec3>& velocities,
                         const std::vector<glm::vec3>& start, float thickness, float h) {
    auto inverseMass = [&](std::size_t vertex) { return system.pinned(vertex) ? 0.0f : 1.0f / system.mass(vertex); };
    // One tree for every pass, its boxes grown by a thickness more than the pairs need: a
    // correction moves a vertex by less than a thickness, and a pair the boxes miss after
    // several is found in the next substep.
    const spatial::RegionTree<3> tree = triangleBoxes(positions, indices, 2.0f * thickness);
    for (int pass = 0; pass < kSelfCollisionPasses; ++pass) {
        for (std::size_t i = 0; i < positions.size(); ++i)
            for (std::uint32_t t : tree.containing(positions[i])) {
                if (isCorner(indices, t, i)) continue;
                const std::uint32_t corners[3] = {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
                const glm::vec3 a = positions[corners[0]], b = positions[corners[1]], c = positions[corners[2]];
                const glm::vec3 q = nearestPointOnTriangle(positions[i], a, b, c);
                if (glm::distance(positions[i], q) >= thickness) continue;
                const glm::vec3 cross = glm::cross(b - a, c - a);
                const float length = glm::length(cross);
                if (!(length > 0.0f)) continue;  // a collapsed triangle has no side
                glm::vec3 normal = cross / length;
                // The side the vertex was on at the substep's start (or is on now, if it was in the plane).
                const glm::vec3 startCross = glm::cross(start[corners[1]] - start[corners[0]], start[corners[2]] - start[corners[0]]);
                float side = glm::dot(start[i] - start[corners[0]], startCross);
                if (side == 0.0f) side = glm::dot(positions[i] - q, normal);
                if (side < 0.0f) normal = -normal;
                const float gap = thickness - glm::dot(positions[i] - q, normal);
                if (gap <= 0.0f) continue;
                // The impulse that opens the gap: the vertex moves by w_p I, the triangle's point
                // by sum b_k^2 w_k I (Bridson et al.'s weighting), in opposite directions.
                const glm::vec3 weights = barycentric(q, a, b, c);
                const float vertexWeight = inverseMass(i);
                float triangleWeight = 0.0f;
                for (int k = 0; k < 3; ++k) triangleWeight += weights[k] * weights[k] * inverseMass(corners[k]);
                if (vertexWeight + triangleWeight == 0.0f) continue;  // all pinned
                const float impulse = gap / (vertexWeight + triangleWeight);
                const glm::vec3 move = (impulse * vertexWeight) * normal;
                positions[i] += move;
                velocities[i] += move / h;
                for (int k = 0; k < 3; ++k) {
                    const glm::vec3 cornerMove = (-impulse * weights[k] * inverseMass(corners[k])) * normal;
                    positions[corners[k]] += cornerMove;
                    velocities[corners[k]] += cornerMove / h;
                }
            }
    }
}

}  // namespace physics

#pragma once

// Obstacles made of triangles, for Colliders: a terrain height field (the terrain library's
// grid, triangulated as the terrain plugin draws it) and a closed triangle mesh (inside by the
// spatial library's ClosedMeshOctree, nearest surface point through a RegionTree of the
// triangles' boxes). Everything is in the simulated geometry's local space.

#include <spatial/closed_mesh_octree.h>
#include <spatial/region_tree.h>
#include <terrain/heightfield.h>

#include <engine/math.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace physics {

// A height field over the square of side `extent` centred on `center` in the x-z plane:
// grid column i at x = center.x - extent / 2 + i extent / (size - 1), row j likewise along z,
// height center.y + heights(i, j) along +y. Each cell is two triangles split along the
// diagonal from (i, j) to (i + 1, j + 1), as docs/terrain.md draws the terrain.
class HeightFieldCollider {
public:
    // Throws engine::Error for a grid of fewer than 2 x 2 points or an extent that is not positive.
    HeightFieldCollider(terrain::HeightGrid grid, float extent, glm::vec3 center);

    struct Surface {
        float height;      // metres, of the facet under the point
        glm::vec3 normal;  // the facet's unit normal, upwards
    };
    // The facet under (x, z), or nothing beyond the grid's square.
    std::optional<Surface> under(float x, float z) const;

private:
    terrain::HeightGrid grid_;
    float extent_;
    glm::vec3 center_;
};

// A closed triangle mesh: every edge shared by an even number of triangles, of any orientation.
class MeshCollider {
public:
    // Throws engine::Error naming the problem: no triangles, an index past the positions, a
    // non-finite position, a triangle without area, or an open mesh.
    MeshCollider(std::vector<glm::vec3> positions, std::vector<std::uint32_t> indices);

    bool contains(const glm::vec3& point) const { return octree_.contains(point); }

    struct Nearest {
        glm::vec3 point;  // on the surface
        float distance;
        std::uint32_t triangle;
    };
    // The nearest surface point within `radius` of `point`, or nothing.
    std::optional<Nearest> nearest(const glm::vec3& point, float radius) const;
    // The nearest surface point anywhere.
    Nearest nearest(const glm::vec3& point) const;
    glm::vec3 triangleNormal(std::uint32_t triangle) const { return normals_[triangle]; }

private:
    Nearest nearestAmong(const glm::vec3& point, const std::vector<std::uint32_t>& triangles) const;

    std::vector<glm::vec3> positions_;
    std::vector<std::uint32_t> indices_;
    std::vector<glm::vec3> normals_;  // unit, per triangle, in the winding's direction
    spatial::ClosedMeshOctree octree_;
    spatial::RegionTree<3> boxes_;
};

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::vec3 nearestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

}  // namespace physics

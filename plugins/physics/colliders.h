#pragma once

// Obstacles that simulated points (cloth vertices, particles) may not enter: planes, spheres
// and CSG solids (the csg library's tree, its own inside test and distance bound). Everything
// is in the simulated geometry's local space.

#include <engine/math.h>

#include <memory>
#include <vector>

namespace csg {
class Solid;
}

namespace physics {

class HeightFieldCollider;
class MeshCollider;

struct PlaneCollider {
    glm::vec3 point{0.0f};
    glm::vec3 normal{0.0f, 1.0f, 0.0f};  // unit, pointing to the free side
};

struct SphereCollider {
    glm::vec3 center{0.0f};
    float radius = 1.0f;
};

// How a point's velocity changes when it touches an obstacle.
struct ContactResponse {
    float restitution = 0.0f;  // the share of the normal speed kept, reversed: 0 stops, 1 bounces fully
    float friction = 0.0f;     // Coulomb coefficient: the tangential speed lost is at most this times the normal speed lost
};

class Colliders {
public:
    void add(const PlaneCollider& plane);
    void add(const SphereCollider& sphere);
    void add(std::shared_ptr<const csg::Solid> solid);
    void add(std::shared_ptr<const HeightFieldCollider> terrain);  // surface_colliders.h
    void add(std::shared_ptr<const MeshCollider> mesh);
    bool empty() const { return planes_.empty() && spheres_.empty() && solids_.empty() && terrains_.empty() && meshes_.empty(); }

    // Moves `position` out of every obstacle grown by `thickness` (metres) and applies the
    // contact response to `velocity`. `previous` is where the point was before its last move;
    // it must have been outside the obstacles: a point a CSG solid or a closed mesh still
    // contains after the push-out goes back there, so that no point ever ends inside one. A
    // point under a height field goes straight up, to `thickness` from the facet's plane; a
    // point in or near a closed mesh goes to `thickness` beyond its nearest surface point. Obstacles are
    // handled one after another, in the order they were added.
    void resolve(glm::vec3& position, glm::vec3& velocity, const glm::vec3& previous, float thickness,
                 const ContactResponse& response) const;

    // Whether the point is inside an obstacle (not grown by a thickness): the solids' own
    // inside test (csg::Solid::contains), below a height field, inside a closed mesh (its
    // octree's parity test), for checks.
    bool inside(const glm::vec3& position) const;

private:
    std::vector<PlaneCollider> planes_;
    std::vector<SphereCollider> spheres_;
    std::vector<std::shared_ptr<const csg::Solid>> solids_;
    std::vector<std::shared_ptr<const HeightFieldCollider>> terrains_;
    std::vector<std::shared_ptr<const MeshCollider>> meshes_;
};

}  // namespace physics

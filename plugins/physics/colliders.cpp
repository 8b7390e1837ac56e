#include "colliders.h"

#include "surface_colliders.h"

#include <csg/solid.h>

#include <cmath>

namespace physics {

namespace {

// Removes the velocity into the surface (keeping `restitution` of it, reversed) and lets
// Coulomb friction take tangential speed in proportion to the normal speed removed.
void respond(glm::vec3& velocity, const glm::vec3& normal, const ContactResponse& response) {
    const float normalSpeed = glm::dot(velocity, normal);
    if (normalSpeed >= 0.0f) return;  // already leaving
    const glm::vec3 tangential = velocity - normalSpeed * normal;
    const float tangentialSpeed = glm::length(tangential);
    const float normalChange = -(1.0f + response.restitution) * normalSpeed;
    const float kept = tangentialSpeed > 0.0f ? std::max(0.0f, 1.0f - response.friction * normalChange / tangentialSpeed) : 0.0f;
    velocity = kept * tangential - response.restitution * normalSpeed * normal;
}

// The direction in which a solid's distance bound grows fastest at p (central differences),
// or zero where it is flat.
glm::dvec3 outwardDirection(const csg::Solid& solid, const glm::dvec3& p, double step) {
    glm::dvec3 gradient;
    for (int axis = 0; axis < 3; ++axis) {
        glm::dvec3 offset(0.0);
        offset[axis] = step;
        gradient[axis] = solid.distanceBound(p + offset) - solid.distanceBound(p - offset);
    }
    const double length = glm::length(gradient);
    return length > 0.0 ? gradient / length : glm::dvec3(0.0);
}

constexpr int kSolidPushIterations = 8;

}  // namespace

void Colliders::add(const PlaneCollider& plane) { planes_.push_back({plane.point, glm::normalize(plane.normal)}); }
void Colliders::add(const SphereCollider& sphere) { spheres_.push_back(sphere); }
void Colliders::add(std::shared_ptr<const csg::Solid> solid) { solids_.push_back(std::move(solid)); }
void Colliders::add(std::shared_ptr<const HeightFieldCollider> terrain) { terrains_.push_back(std::move(terrain)); }
void Colliders::add(std::shared_ptr<const MeshCollider> mesh) { meshes_.push_back(std::move(mesh)); }

void Colliders::resolve(glm::vec3& position, glm::vec3& velocity, const glm::vec3& previous, float thickness,
                        const ContactResponse& response) const {
    for (const PlaneCollider& plane : planes_) {
        const float distance = glm::dot(position - plane.point, plane.normal);
        if (distance >= thickness) continue;
        position += (thickness - distance) * plane.normal;
        respond(velocity, plane.normal, response);
    }
    for (const SphereCollider& sphere : spheres_) {
        const glm::vec3 offset = position - sphere.center;
        const float distance = glm::length(offset);
        const float reach = sphere.radius + thickness;
        if (distance >= reach) continue;
        // At the very centre any direction is out: take up.
        const glm::vec3 normal = distance > 0.0f ? offset / distance : glm::vec3(0.0f, 1.0f, 0.0f);
        position = sphere.center + reach * normal;
        respond(velocity, normal, response);
    }
    for (const auto& solid : solids_) {
        // distanceBound never exceeds the true distance, so stepping it out along its
        // gradient never overshoots much; a few steps reach the thickness near smooth faces.
        const double step = 1e-4 * std::max(solid->bounds().diagonal(), 1e-3);
        glm::dvec3 p(position);
        glm::dvec3 normal(0.0);
        bool touched = false;
        for (int iteration = 0; iteration < kSolidPushIterations; ++iteration) {
            const double distance = solid->distanceBound(p);
            if (distance >= double(thickness)) break;
            const glm::dvec3 direction = outwardDirection(*solid, p, step);
            if (direction == glm::dvec3(0.0)) break;
            p += (double(thickness) - distance) * direction;
            normal = direction;
            touched = true;
        }
        if (!touched) continue;
        position = glm::vec3(p);
        if (solid->contains(glm::dvec3(position))) position = previous;
        respond(velocity, glm::vec3(normal), response);
    }
    for (const auto& terrain : terrains_) {
        const std::optional<HeightFieldCollider::Surface> surface = terrain->under(position.x, position.z);
        if (!surface) continue;
        // Straight up, so the point stays over the same facet, to `thickness` from its plane.
        const float lowest = surface->height + thickness / surface->normal.y;
        if (position.y >= lowest) continue;
        position.y = lowest;
        respond(velocity, surface->normal, response);
    }
    for (const auto& mesh : meshes_) {
        const bool inside = mesh->contains(position);
        MeshCollider::Nearest nearest;
        if (inside) {
            nearest = mesh->nearest(position);
        } else if (const auto near = mesh->nearest(position, thickness)) {
            nearest = *near;
        } else {
            continue;
        }
        // Out through the nearest surface point: away from it when outside, towards and past
        // it when inside; on the surface itself, along the triangle's normal, to the outside.
        glm::vec3 normal = nearest.distance > 0.0f ? (inside ? -1.0f : 1.0f) * (position - nearest.point) / nearest.distance
                                                   : mesh->triangleNormal(nearest.triangle);
        if (nearest.distance == 0.0f && mesh->contains(nearest.point + thickness * normal)) normal = -normal;
        position = nearest.point + thickness * normal;
        if (mesh->contains(position)) position = previous;
        respond(velocity, normal, response);
    }
}

bool Colliders::inside(const glm::vec3& position) const {
    for (const PlaneCollider& plane : planes_)
        if (glm::dot(position - plane.point, plane.normal) < 0.0f) return true;
    for (const SphereCollider& sphere : spheres_)
        if (glm::length(position - sphere.center) < sphere.radius) return true;
    for (const auto& solid : solids_)
        if (solid->contains(glm::dvec3(position))) return true;
    for (const auto& terrain : terrains_) {
        const auto surface = terrain->under(position.x, position.z);
        if (surface && position.y < surface->height) return true;
    }
    for (const auto& mesh : meshes_)
        if (mesh->contains(position)) return true;
    return false;
}

}  // namespace physics

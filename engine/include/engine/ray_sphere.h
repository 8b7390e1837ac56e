#pragma once

// The one ray-sphere intersection of the engine and its plugins (the sphere shape, point
// clouds), so that every sphere is hit the same, precise way.

#include <engine/api.h>
#include <engine/math.h>

namespace engine {

// The smallest root of the ray-sphere equation whose float value lies in (ray.tMin,
// ray.tMax): `tHit` is that float, `t` the root in double, for a hit point that stays exact
// when t is large. False if the ray misses or its direction is zero.
//
// Double precision and the formulation of Haines et al., "Precision Improvements for
// Ray/Sphere Intersection" (Ray Tracing Gems, ch. 7): the discriminant comes from the distance
// of the centre to the ray's closest point instead of b^2 - ac, and the two roots are found
// without subtracting nearly equal numbers, so hits stay exact for rays that start far away or
// graze the sphere.
ENGINE_API bool nearestSphereHit(const Ray& ray, glm::vec3 center, float radius, double& t, float& tHit);

}  // namespace engine

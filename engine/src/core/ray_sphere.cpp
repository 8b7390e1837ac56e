#include <engine/ray_sphere.h>

#include <cmath>
#include <utility>

namespace engine {

bool nearestSphereHit(const Ray& ray, glm::vec3 center, float radius, double& tRoot, float& tHit) {
    const glm::dvec3 f = glm::dvec3(ray.origin) - glm::dvec3(center);
    const glm::dvec3 d(ray.direction);
    const double a = glm::dot(d, d);
    if (!(a > 0.0) || !std::isfinite(a)) return false;
    const double r2 = double(radius) * double(radius);
    const double b = -glm::dot(f, d);  // roots are (b -+ sqrt(disc)) / a
    const glm::dvec3 closest = f + (b / a) * d;
    const double disc = a * (r2 - glm::dot(closest, closest));
    if (disc < 0.0) return false;
    const double q = b + std::copysign(std::sqrt(disc), b);
    double t0, t1;
    if (q == 0.0) {
        t0 = t1 = 0.0;  // tangent at the origin itself (b = 0 and disc = 0)
    } else {
        t0 = (glm::dot(f, f) - r2) / q;
        t1 = q / a;
    }
    if (t0 > t1) std::swap(t0, t1);
    // Compare the float value the caller receives, so that rounding cannot put t on tMin.
    for (const double t : {t0, t1}) {
        const float candidate = static_cast<float>(t);
        if (candidate > ray.tMin && candidate < ray.tMax) {
            tRoot = t;
            tHit = candidate;
            return true;
        }
    }
    return false;
}

}  // namespace engine

#pragma once

#include <engine/math.h>

#include <algorithm>

namespace accel {

// The interval (tMin, tMax) of the ray inside `box`, narrowed from the given one; false if it
// is empty. A zero direction component needs the origin inside that slab.
inline bool clipToBox(const engine::Ray& ray, const engine::Bounds3& box, float& tMin, float& tMax) {
    for (int axis = 0; axis < 3; ++axis) {
        const float d = ray.direction[axis], o = ray.origin[axis];
        if (d == 0.0f) {
            if (o < box.lower[axis] || o > box.upper[axis]) return false;
            continue;
        }
        const float inverse = 1.0f / d;
        float t0 = (box.lower[axis] - o) * inverse, t1 = (box.upper[axis] - o) * inverse;
        if (t0 > t1) std::swap(t0, t1);
        tMin = std::max(tMin, t0);
        tMax = std::min(tMax, t1);
        if (!(tMin <= tMax)) return false;
    }
    return true;
}

}  // namespace accel

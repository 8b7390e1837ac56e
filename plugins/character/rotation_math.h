#pragma once

// Small vector and rotation helpers of the animation and IK jobs (animation_jobs.cpp, ik_jobs.cpp).

#include <engine/math.h>

#include <cmath>

namespace character {

inline bool allFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The shortest rotation taking direction `from` to direction `to` (both non-zero).
inline glm::quat shortestArc(const glm::vec3& from, const glm::vec3& to) {
    const glm::vec3 a = glm::normalize(from), b = glm::normalize(to);
    const float c = glm::dot(a, b);
    if (c < -0.999999f) {
        // Opposite: half a turn about any axis perpendicular to a.
        glm::vec3 axis = glm::cross(glm::vec3(1.0f, 0.0f, 0.0f), a);
        if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), a);
        return glm::angleAxis(engine::kPi, glm::normalize(axis));
    }
    const glm::vec3 axis = glm::cross(a, b);
    return glm::normalize(glm::quat(1.0f + c, axis.x, axis.y, axis.z));
}

}  // namespace character

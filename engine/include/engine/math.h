#pragma once

// Math on GLM: rays, boxes and the conventions the whole engine shares.
// Right-handed, y up, metres; angles in scene files are degrees, radians inside the engine.

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace engine {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;
inline constexpr float kTwoPi = 2.0f * kPi;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

inline float radians(float degrees) { return degrees * (kPi / 180.0f); }

struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // not necessarily unit length
    float tMin = 0.0f;
    float tMax = kInfinity;
    float time = 0.0f;  // within the frame's shutter: 0 at its opening, 1 at its closing (0 if closed)

    glm::vec3 at(float t) const { return origin + t * direction; }
};

struct Bounds3 {
    glm::vec3 lower{kInfinity};
    glm::vec3 upper{-kInfinity};

    bool empty() const { return lower.x > upper.x || lower.y > upper.y || lower.z > upper.z; }
    void extend(const glm::vec3& p) {
        lower = glm::min(lower, p);
        upper = glm::max(upper, p);
    }
    void extend(const Bounds3& b) {
        lower = glm::min(lower, b.lower);
        upper = glm::max(upper, b.upper);
    }
    glm::vec3 center() const { return 0.5f * (lower + upper); }
    glm::vec3 extent() const { return upper - lower; }
    // Bounds of the eight corners after an affine transform.
    Bounds3 transformed(const glm::mat4& m) const;
};

// An orthonormal basis around a unit normal, for shading in a local frame where z is the normal.
struct Frame {
    glm::vec3 s, t, n;

    static Frame fromNormal(const glm::vec3& n);  // Duff et al. 2017, branchless and continuous
    glm::vec3 toLocal(const glm::vec3& v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
    glm::vec3 toWorld(const glm::vec3& v) const { return v.x * s + v.y * t + v.z * n; }
};

inline Frame Frame::fromNormal(const glm::vec3& n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return {glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x), glm::vec3(b, sign + n.y * n.y * a, -n.y), n};
}

inline Bounds3 Bounds3::transformed(const glm::mat4& m) const {
    Bounds3 result;
    if (empty()) return result;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? upper.x : lower.x, (corner & 2) ? upper.y : lower.y,
                          (corner & 4) ? upper.z : lower.z);
        result.extend(glm::vec3(m * glm::vec4(p, 1.0f)));
    }
    return result;
}

// True if the box lies wholly outside the clip volume (-w <= x, y, z <= w) of `clipFromBox`:
// all eight corners beyond one of its six planes. Conservative: a box near a frustum's edge
// can be outside and still count as inside, never the other way round.
inline bool outsideClipVolume(const Bounds3& box, const glm::mat4& clipFromBox) {
    if (box.empty()) return true;
    int beyond[6] = {0, 0, 0, 0, 0, 0};
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec4 c = clipFromBox * glm::vec4((corner & 1) ? box.upper.x : box.lower.x, (corner & 2) ? box.upper.y : box.lower.y,
                                                    (corner & 4) ? box.upper.z : box.lower.z, 1.0f);
        for (int axis = 0; axis < 3; ++axis) {
            beyond[2 * axis] += c[axis] < -c.w;
            beyond[2 * axis + 1] += c[axis] > c.w;
        }
    }
    return std::find(std::begin(beyond), std::end(beyond), 8) != std::end(beyond);
}

// Translation, rotation and scale, composed as T * R * S (scale first).
struct Transform {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};

    glm::mat4 matrix() const {
        glm::mat4 m = glm::mat4_cast(rotation);
        m[0] *= scale.x;
        m[1] *= scale.y;
        m[2] *= scale.z;
        m[3] = glm::vec4(translation, 1.0f);
        return m;
    }
};

inline float luminance(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

}  // namespace engine

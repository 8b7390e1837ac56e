#pragma once

// The velocity of the air that particles are dragged through, beyond the uniform wind: a
// vortex about an axis and curl-noise turbulence (Bridson, Hourihan and Nordenstam 2007,
// "Curl-noise for procedural fluid flow"). Both are velocity fields in m/s; a particle feels
// them through its drag, a = drag (wind + vortex(x) + turbulence(x) - v). Both are pure
// functions of the position, so stepping particles in any order or on any thread gives the
// same bits.

#include <engine/math.h>

#include <cstdint>

namespace physics {

// A Rankine vortex: the air turns about the line through `center` along `axis`
// (counter-clockwise seen from the tip of the axis), as a solid body within `coreRadius`
// and as a free (irrotational) vortex outside, its speed `speed` at the core's edge.
struct Vortex {
    glm::vec3 center{0.0f};
    glm::vec3 axis{0.0f, 1.0f, 0.0f};  // unit
    float speed = 0.0f;                // m/s at coreRadius; 0: no vortex
    float coreRadius = 0.5f;           // m, > 0

    glm::vec3 velocity(const glm::vec3& position) const;
};

// Divergence-free turbulence: the curl of a vector potential whose three components are
// independent gradient noises (Perlin's, with the quintic fade, so the potential has
// continuous second derivatives and its curl is continuous), of feature size `scale`. The curl
// is taken analytically, so the field has no divergence up to rounding. `speed` scales it: the
// field's typical magnitude is about `speed`.
class CurlNoise {
public:
    CurlNoise() = default;
    CurlNoise(float speed, float scale, std::uint64_t seed);

    bool active() const { return speed_ != 0.0f; }
    glm::vec3 velocity(const glm::vec3& position) const;

    // One component of the potential and its gradient (in 1/m), for tests.
    float potential(int component, const glm::vec3& position, glm::vec3& gradient) const;

private:
    float speed_ = 0.0f;
    float scale_ = 1.0f;  // m
    std::uint64_t seeds_[3] = {0, 0, 0};
};

}  // namespace physics

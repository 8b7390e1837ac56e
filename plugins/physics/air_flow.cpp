#include "air_flow.h"

#include <cmath>

namespace physics {

glm::vec3 Vortex::velocity(const glm::vec3& position) const {
    if (speed == 0.0f) return glm::vec3(0.0f);
    const glm::vec3 offset = position - center;
    const glm::vec3 radial = offset - glm::dot(offset, axis) * axis;  // across the axis
    const float distance = glm::length(radial);
    if (!(distance > 0.0f)) return glm::vec3(0.0f);  // on the axis the air is still
    // Tangential speed: speed * r / R inside the core, speed * R / r outside.
    const float tangential = distance < coreRadius ? speed * distance / coreRadius : speed * coreRadius / distance;
    return (tangential / distance) * glm::cross(axis, radial);
}

namespace {

// SplitMix64's finaliser: a well-mixed 64-bit hash of a lattice point and a seed.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

// Perlin's twelve gradients, the directions to the midpoints of a cube's edges: no axis is
// favoured, and none has a component that would make the noise's range uneven.
constexpr glm::vec3 kGradients[12] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1},
                                      {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};

glm::vec3 latticeGradient(std::uint64_t seed, glm::ivec3 cell) {
    std::uint64_t h = mix(seed ^ std::uint64_t(std::uint32_t(cell.x)));
    h = mix(h ^ std::uint64_t(std::uint32_t(cell.y)));
    h = mix(h ^ std::uint64_t(std::uint32_t(cell.z)));
    return kGradients[h % 12];
}

// The quintic fade 6t^5 - 15t^4 + 10t^3 and its derivative: zero first and second derivatives
// at the lattice, so the noise is C2.
float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
float fadeDerivative(float t) { return 30.0f * t * t * (t * (t - 2.0f) + 1.0f); }

// Gradient noise at p (in lattice units) and its gradient.
float gradientNoise(std::uint64_t seed, const glm::vec3& p, glm::vec3& gradient) {
    const glm::vec3 floor = glm::floor(p);
    const glm::ivec3 cell(floor);
    const glm::vec3 f = p - floor;
    const glm::vec3 w(fade(f.x), fade(f.y), fade(f.z));
    const glm::vec3 dw(fadeDerivative(f.x), fadeDerivative(f.y), fadeDerivative(f.z));
    float value = 0.0f;
    gradient = glm::vec3(0.0f);
    for (int corner = 0; corner < 8; ++corner) {
        const glm::ivec3 c(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        const glm::vec3 g = latticeGradient(seed, cell + c);
        const float ramp = glm::dot(g, f - glm::vec3(c));
        // The corner's weight, a product of w or 1 - w per axis, and its derivative per axis.
        const glm::vec3 weight(c.x ? w.x : 1.0f - w.x, c.y ? w.y : 1.0f - w.y, c.z ? w.z : 1.0f - w.z);
        const glm::vec3 slope(c.x ? dw.x : -dw.x, c.y ? dw.y : -dw.y, c.z ? dw.z : -dw.z);
        const float product = weight.x * weight.y * weight.z;
        value += product * ramp;
        gradient += product * g + ramp * glm::vec3(slope.x * weight.y * weight.z, weight.x * slope.y * weight.z,
                                                   weight.x * weight.y * slope.z);
    }
    return value;
}

}  // namespace

CurlNoise::CurlNoise(float speed, float scale, std::uint64_t seed) : speed_(speed), scale_(scale) {
    for (std::uint64_t k = 0; k < 3; ++k) seeds_[k] = mix(mix(seed) + k);
}

float CurlNoise::potential(int component, const glm::vec3& position, glm::vec3& gradient) const {
    const float value = gradientNoise(seeds_[component], position / scale_, gradient);
    gradient /= scale_;
    return value;
}

glm::vec3 CurlNoise::velocity(const glm::vec3& position) const {
    if (!active()) return glm::vec3(0.0f);
    glm::vec3 dx, dy, dz;  // gradients of the potential's x, y and z components
    potential(0, position, dx);
    potential(1, position, dy);
    potential(2, position, dz);
    // curl psi = (d psi_z/dy - d psi_y/dz, d psi_x/dz - d psi_z/dx, d psi_y/dx - d psi_x/dy); the
    // potential's slopes are about 1 / scale, so multiplying by the scale makes `speed` the
    // field's typical magnitude whatever the feature size.
    return speed_ * scale_ * glm::vec3(dz.y - dy.z, dx.z - dz.x, dy.x - dx.y);
}

}  // namespace physics

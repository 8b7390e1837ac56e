#pragma once

// Integrators compute the radiance arriving along a camera ray.

#include <engine/accelerator.h>
#include <engine/api.h>
#include <engine/material.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <cstdint>

namespace engine {

// PCG32 (O'Neill 2014): a small, specified generator, so images are the same on every
// machine and compiler.
// Inline: it runs several times per sample, and a call across the library boundary would
// cost more than the generator itself.
class Rng {
public:
    explicit Rng(std::uint64_t seed, std::uint64_t stream = 0x853c49e6748fea9bULL)
        : state_(0), increment_((stream << 1u) | 1u) {
        nextUInt();
        state_ += seed;
        nextUInt();
    }
    std::uint32_t nextUInt() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + increment_;
        const auto xorShifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
        const auto rotation = std::uint32_t(old >> 59u);
        return (xorShifted >> rotation) | (xorShifted << ((~rotation + 1u) & 31u));
    }
    float next1D() { return float(nextUInt() >> 8) * 0x1p-24f; }  // [0, 1)
    glm::vec2 next2D() { float x = next1D(); return {x, next1D()}; }

private:
    std::uint64_t state_;
    std::uint64_t increment_;
};

// What an integrator needs to trace rays through one evaluated frame.
struct ENGINE_API RenderContext {
    const EvaluatedScene* scene = nullptr;
    const Accelerator* accelerator = nullptr;
    int imageHeight = 1;
    float pixelSpreadAngle = 0.0f;  // camera's, for texture footprints

    // The surface behind a hit, with world-space normals and uv.
    SurfaceInteraction interaction(const Ray& ray, const Hit& hit) const;
    // Visibility between two points, with offsets that avoid self-intersection.
    bool visible(const SurfaceInteraction& from, const glm::vec3& direction, float distance) const;
    // Origin offset along the geometric normal, scaled to the magnitude of p.
    static glm::vec3 offsetOrigin(const glm::vec3& p, const glm::vec3& ng, const glm::vec3& direction);
};

class ENGINE_API Integrator : public SceneObject {
public:
    static constexpr Category kCategory = Category::Integrator;
    // Radiance along `ray` (world space). rng is the pixel sample's own generator.
    virtual glm::vec3 radiance(const Ray& ray, const RenderContext& context, Rng& rng) const = 0;
};

}  // namespace engine

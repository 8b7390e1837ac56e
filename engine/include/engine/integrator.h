#pragma once

// Integrators compute the radiance arriving along a camera ray.

#include <engine/accelerator.h>
#include <engine/api.h>
#include <engine/material.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <cstdint>
#include <span>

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
    // Visibility between two points, with offsets that avoid self-intersection: whether
    // shadowRay(from, direction, distance) is not occluded.
    bool visible(const SurfaceInteraction& from, const glm::vec3& direction, float distance) const;
    // The ray visible() traces from `from` to the point `distance` along `direction` (infinite:
    // towards a light at infinity).
    static Ray shadowRay(const SurfaceInteraction& from, const glm::vec3& direction, float distance);
    // Origin offset along the geometric normal, scaled to the magnitude of p.
    static glm::vec3 offsetOrigin(const glm::vec3& p, const glm::vec3& ng, const glm::vec3& direction);
};

class ENGINE_API Integrator : public SceneObject {
public:
    static constexpr Category kCategory = Category::Integrator;
    // Radiance along `ray` (world space). rng is the pixel sample's own generator.
    virtual glm::vec3 radiance(const Ray& ray, const RenderContext& context, Rng& rng) const = 0;
    // radiance(rays[i], context, rngs[i]) into out[i] for every i, bit for bit, so that an
    // integrator may trace the rays together: the renderer hands it the camera rays of a tile
    // (one sample each). The default calls radiance() for each ray; the built-in path and
    // whitted integrators trace each bounce and each round of shadow rays as one batch
    // (Accelerator::intersectBatch, occludedBatch).
    virtual void radianceBatch(std::span<const Ray> rays, const RenderContext& context, std::span<Rng> rngs,
                               std::span<glm::vec3> out) const {
        for (std::size_t i = 0; i < rays.size(); ++i) out[i] = radiance(rays[i], context, rngs[i]);
    }
};

}  // namespace engine

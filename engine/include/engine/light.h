#pragma once

// Light sources. All lights are in world space.

#include <engine/api.h>
#include <engine/geometry.h>
#include <engine/math.h>
#include <engine/registry.h>

#include <memory>
#include <optional>

namespace engine {

struct LightSample {
    glm::vec3 wi{0.0f};        // unit, from the shaded point towards the light
    float distance = kInfinity;  // to the sampled point; infinity for directional and environment
    glm::vec3 radiance{0.0f};  // arriving along -wi (for delta lights: intensity / distance^2)
    float pdf = 0.0f;          // solid-angle density; 1 for delta lights
    bool delta = false;
};

class ENGINE_API Light : public SceneObject {
public:
    static constexpr Category kCategory = Category::Light;

    // Samples a direction from `point` towards the light; u uniform in [0, 1)^2.
    virtual std::optional<LightSample> sample(const glm::vec3& point, glm::vec2 u) const = 0;
    // The solid-angle density sample() gives to direction wi from `point`, when that direction
    // reaches the light at lightPoint (ignored by infinite lights). 0 for delta lights.
    virtual float pdf(const glm::vec3& point, const glm::vec3& wi, const glm::vec3& lightPoint) const = 0;
    // Radiance leaving the light's surface at lightPoint with normal lightNormal towards wo.
    virtual glm::vec3 emitted(const glm::vec3& /*lightNormal*/, const glm::vec3& /*wo*/) const { return glm::vec3(0.0f); }
    // Radiance arriving from an infinitely far light along direction -dir (dir points away).
    virtual glm::vec3 environment(const glm::vec3& /*dir*/) const { return glm::vec3(0.0f); }

    virtual bool isDelta() const { return false; }
    virtual bool isInfinite() const { return false; }
    // Area lights are also surfaces that rays hit; the renderer adds this shape to the scene.
    virtual std::shared_ptr<const Shape> shape() const { return nullptr; }
    // Called once per frame before rendering, with the bounds of the scene's geometry.
    virtual void preprocess(const Bounds3& /*sceneBounds*/) {}
};

// The light at infinity: "environment" in the scene file (constant or image).
class ENGINE_API Environment : public Light {
public:
    static constexpr Category kCategory = Category::Environment;
    bool isInfinite() const override { return true; }
};

}  // namespace engine

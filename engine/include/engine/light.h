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

// How a rasterizing backend (the OpenGL viewer) lights with a light: as a point or
// directional source, with shadow maps. An area light is drawn as a point at its centre with
// the intensity it sends along each direction from afar; infinite lights (environments) have no
// preview: backends look them up through environment().
struct LightPreview {
    enum class Kind { Point, Directional };
    Kind kind = Kind::Point;
    glm::vec3 position{0.0f};    // Point: world-space position
    // Directional: the direction light travels (unit). Point: the axis of a cosine lobe
    // (area lights emitting from one side), or zero for an isotropic source.
    glm::vec3 direction{0.0f};
    bool twoSided = false;       // a Point lobe that emits on both sides of its axis: |cos|
    // Point: W/sr (along the axis for lobes); Directional: irradiance on a facing surface.
    glm::vec3 intensity{0.0f};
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
    // For rasterizing backends; nothing means the backend cannot draw the light's effect
    // (it still draws an area light's shape, with its emission).
    virtual std::optional<LightPreview> preview() const { return std::nullopt; }
};

// The light at infinity: "environment" in the scene file (constant or image).
class ENGINE_API Environment : public Light {
public:
    static constexpr Category kCategory = Category::Environment;
    bool isInfinite() const override { return true; }
};

}  // namespace engine

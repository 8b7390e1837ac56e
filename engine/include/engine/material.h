#pragma once

// Materials: how light scatters at a surface. All vectors are world space and unit length;
// wo points from the surface towards the viewer, wi towards the light.

#include <engine/api.h>
#include <engine/math.h>
#include <engine/registry.h>
#include <engine/texture.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace engine {

// A point on a surface as the integrators see it.
struct SurfaceInteraction {
    glm::vec3 position{0.0f};
    glm::vec3 geometricNormal{0.0f, 0.0f, 1.0f};  // unit, points out of the shape
    glm::vec3 shadingNormal{0.0f, 0.0f, 1.0f};    // unit, same side as geometricNormal
    glm::vec2 uv{0.0f};
    glm::vec2 duvdx{0.0f}, duvdy{0.0f};           // pixel footprint in uv (texture filtering)
    // The shape's colour at the point (TriangleMesh::colors, ShapeHit::color; white when the
    // shape has none), linear RGB. It multiplies the colour a material shows, the texture of
    // its MaterialPreview::color: what the built-in materials do and the viewer draws.
    glm::vec3 color{1.0f};
    const class Material* material = nullptr;
    std::uint32_t objectId = 0;                    // index of the scene node that was hit
    int lightIndex = -1;                           // >= 0 when the surface is an area light
    float time = 0.0f;                             // the hitting ray's Ray::time, which rays leaving keep
    double sceneTime = 0.0;                        // seconds: Ray::time placed in the frame's shutter

    TextureCoord textureCoord() const { return {uv, position, duvdx, duvdy, sceneTime}; }
};

struct BsdfSample {
    glm::vec3 wi{0.0f};
    glm::vec3 weight{0.0f};  // f * |cos(theta_i)| / pdf
    float pdf = 0.0f;        // solid-angle density; for delta lobes, the lobe's probability
    bool delta = false;      // chosen from a mirror or refraction lobe
};

// What a backend that cannot evaluate the BSDF (the OpenGL viewer; an exporter to a real-time
// format) draws for a material: the standard reflection model closest to it and its textures.
// It is plain data, not GLSL, so it stays in the core; per-fragment GLSL colour is the
// rasterizer extension engine::RasterMaterial (<engine/raster.h>). Backends evaluate the
// renderer's own formulas for Diffuse and Glossy; Mirror and Glass reflect (and let through)
// the environment only.
struct MaterialPreview {
    enum class Model { Diffuse, Glossy, Mirror, Glass, Emissive };
    Model model = Model::Diffuse;
    // Diffuse and Glossy: the base albedo; Mirror: the reflectance; Glass: the transmittance;
    // Emissive: the emitted radiance (times emissionScale). Never null.
    std::shared_ptr<const Texture> color;
    std::shared_ptr<const Texture> specular;  // Glossy: Schlick f0; else null
    float roughness = 1.0f;                   // Glossy: GGX alpha = max(roughness^2, 1e-3)
    float ior = 1.5f;                         // Glass
    float emissionScale = 1.0f;               // Emissive
};

class ENGINE_API Material : public SceneObject {
public:
    static constexpr Category kCategory = Category::Material;

    // f(wo, wi) * |cos(theta_i)|, without delta lobes.
    virtual glm::vec3 eval(const SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const = 0;
    // Density sample() has for wi, without delta lobes.
    virtual float pdf(const SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const = 0;
    // u and uLobe are uniform in [0, 1). Returns nothing when the sample is absorbed.
    virtual std::optional<BsdfSample> sample(const SurfaceInteraction& si, const glm::vec3& wo,
                                             glm::vec2 u, float uLobe) const = 0;

    // Radiance the surface emits towards wo.
    virtual glm::vec3 emitted(const SurfaceInteraction&, const glm::vec3&) const { return glm::vec3(0.0f); }
    // True if every lobe is a delta (mirror, glass): light sampling cannot help there.
    virtual bool isDelta() const { return false; }
    // The reflectance colour at the point, for the albedo AOV.
    virtual glm::vec3 albedo(const SurfaceInteraction& si) const = 0;
    // For backends that do not evaluate the BSDF. The default is a diffuse surface of the constant colour
    // albedo() gives at a default SurfaceInteraction; plugin materials override it to show
    // their textures and highlights.
    virtual MaterialPreview preview() const;
};

}  // namespace engine

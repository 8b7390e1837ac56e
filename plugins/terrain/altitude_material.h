#pragma once

// "terrain.altitude": a Lambertian surface whose albedo is altitudeColor() of the hit point's
// altitude and slope, measured either above a horizontal plane (world y, up = +y) or above a
// sphere (distance to its centre minus its radius, up = the radial direction) for planets.

#include "altitude_color.h"

#include <engine/material.h>
#include <engine/raster.h>
#include <engine/properties.h>

#include <memory>

namespace terrain {

struct AltitudeReference {
    bool sphere = false;
    glm::vec3 center{0.0f};
    float radius = 0.0f;
};

class AltitudeMaterial final : public engine::Material, public engine::RasterMaterial {
public:
    AltitudeMaterial(AltitudePalette palette, AltitudeReference reference) : palette_(palette), reference_(reference) {}

    glm::vec3 eval(const engine::SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const override;
    float pdf(const engine::SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const override;
    std::optional<engine::BsdfSample> sample(const engine::SurfaceInteraction& si, const glm::vec3& wo, glm::vec2 u,
                                             float uLobe) const override;
    glm::vec3 albedo(const engine::SurfaceInteraction& si) const override;
    // Diffuse, coloured per fragment by previewShader(): the viewer shows the same colours as
    // the renderer.
    engine::MaterialPreview preview() const override;
    // shaders/terrain_altitude.glsl with this palette and reference as its parameters.
    engine::MaterialShader previewShader() const override;

    const AltitudePalette& palette() const { return palette_; }

private:
    AltitudePalette palette_;
    AltitudeReference reference_;
};

std::shared_ptr<engine::Material> createAltitudeMaterial(const engine::Properties& properties);

}  // namespace terrain

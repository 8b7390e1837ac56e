#include "altitude_material.h"

#include "terrain_altitude_glsl.h"

#include <engine/math.h>
#include <engine/texture.h>

#include <cmath>

namespace terrain {

namespace {

// Two-sided shading as the built-in materials do it: the side of the geometric normal that wo
// is on is the front; directions below either normal reflect nothing.
struct Hemisphere {
    engine::Frame frame;
    glm::vec3 front{0.0f};
    bool valid = false;

    Hemisphere(const engine::SurfaceInteraction& si, const glm::vec3& wo) {
        const float side = glm::dot(wo, si.geometricNormal) < 0.0f ? -1.0f : 1.0f;
        front = side * si.geometricNormal;
        frame = engine::Frame::fromNormal(side * si.shadingNormal);
        valid = frame.toLocal(wo).z > 0.0f;
    }
    // cos theta of wi in the shading frame, or 0 when wi does not leave on the front.
    float cosine(const glm::vec3& wi) const {
        if (!valid || glm::dot(wi, front) <= 0.0f) return 0.0f;
        return std::max(0.0f, glm::dot(wi, frame.n));
    }
};

// Cosine-weighted hemisphere around +z (Malley's method on Shirley and Chiu's concentric disk).
glm::vec3 cosineHemisphere(glm::vec2 u) {
    const glm::vec2 offset = 2.0f * u - 1.0f;
    if (offset.x == 0.0f && offset.y == 0.0f) return {0.0f, 0.0f, 1.0f};
    float r, theta;
    if (std::fabs(offset.x) > std::fabs(offset.y)) {
        r = offset.x;
        theta = 0.25f * engine::kPi * (offset.y / offset.x);
    } else {
        r = offset.y;
        theta = 0.5f * engine::kPi - 0.25f * engine::kPi * (offset.x / offset.y);
    }
    const glm::vec2 d = r * glm::vec2(std::cos(theta), std::sin(theta));
    return {d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(d, d)))};
}

}  // namespace

glm::vec3 AltitudeMaterial::albedo(const engine::SurfaceInteraction& si) const {
    float altitude = si.position.y;
    glm::vec3 up(0.0f, 1.0f, 0.0f);
    if (reference_.sphere) {
        const glm::vec3 radial = si.position - reference_.center;
        const float distance = glm::length(radial);
        altitude = distance - reference_.radius;
        if (distance > 0.0f) up = radial / distance;
    }
    // Slope from the shading normal, on whichever side faces up.
    const float upDot = std::fabs(glm::dot(si.shadingNormal, up));
    return altitudeColor(palette_, altitude, upDot);
}

glm::vec3 AltitudeMaterial::eval(const engine::SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const {
    const float cosine = Hemisphere(si, wo).cosine(wi);
    return cosine > 0.0f ? albedo(si) * (engine::kInvPi * cosine) : glm::vec3(0.0f);
}

float AltitudeMaterial::pdf(const engine::SurfaceInteraction& si, const glm::vec3& wo, const glm::vec3& wi) const {
    return Hemisphere(si, wo).cosine(wi) * engine::kInvPi;
}

std::optional<engine::BsdfSample> AltitudeMaterial::sample(const engine::SurfaceInteraction& si, const glm::vec3& wo,
                                                           glm::vec2 u, float) const {
    const Hemisphere hemisphere(si, wo);
    if (!hemisphere.valid) return std::nullopt;
    const glm::vec3 wi = hemisphere.frame.toWorld(cosineHemisphere(u));
    const float cosine = hemisphere.cosine(wi);
    if (cosine <= 0.0f) return std::nullopt;
    // f cos / pdf = (albedo / pi) cos / (cos / pi).
    return engine::BsdfSample{wi, albedo(si), cosine * engine::kInvPi, false};
}

engine::MaterialPreview AltitudeMaterial::preview() const {
    engine::MaterialPreview preview;
    preview.model = engine::MaterialPreview::Model::Diffuse;
    // The shader ignores the texture. One shared object: the viewer bakes each texture object
    // once and keeps it, so a new one per call would pile up.
    static const auto white = std::make_shared<const engine::ConstantTexture>(glm::vec3(1.0f));
    preview.color = white;
    return preview;
}

engine::MaterialShader AltitudeMaterial::previewShader() const {
    engine::MaterialShader shader;
    shader.source = kAltitudeGlsl;
    // The layout terrain_altitude.glsl reads (listed at its top).
    const AltitudePalette& p = palette_;
    shader.parameters = {p.seaLevel, p.peak, p.waterDepth, p.sandTop, p.grassTop, p.snowLine, p.rockSlope};
    for (const glm::vec3& c : {p.deepWater, p.shallowWater, p.sand, p.grass, p.rock, p.snow})
        shader.parameters.insert(shader.parameters.end(), {c.x, c.y, c.z});
    shader.parameters.insert(shader.parameters.end(), {reference_.sphere ? 1.0f : 0.0f, reference_.center.x,
                                                       reference_.center.y, reference_.center.z, reference_.radius});
    return shader;
}

std::shared_ptr<engine::Material> createAltitudeMaterial(const engine::Properties& properties) {
    AltitudePalette p;
    p.seaLevel = properties.get<float>("sea_level", p.seaLevel);
    p.peak = properties.get<float>("peak", p.peak);
    if (!(p.peak > p.seaLevel)) throw properties.error("peak", "must be above \"sea_level\"");
    p.waterDepth = properties.get<float>("water_depth", p.waterDepth, engine::Range::positive());
    p.sandTop = properties.get<float>("sand_top", p.sandTop, engine::Range{0.0, 1.0, true});
    p.grassTop = properties.get<float>("grass_top", p.grassTop, engine::Range::unit());
    p.snowLine = properties.get<float>("snow_line", p.snowLine, engine::Range::unit());
    const float rockSlopeDegrees = properties.get<float>("rock_slope", 40.0f, engine::Range{0.0, 90.0});
    p.rockSlope = std::cos(engine::radians(rockSlopeDegrees));
    p.deepWater = properties.getColor("deep_water", p.deepWater);
    p.shallowWater = properties.getColor("shallow_water", p.shallowWater);
    p.sand = properties.getColor("sand", p.sand);
    p.grass = properties.getColor("grass", p.grass);
    p.rock = properties.getColor("rock", p.rock);
    p.snow = properties.getColor("snow", p.snow);

    AltitudeReference reference;
    if (properties.getEnum("reference", "plane", {"plane", "sphere"}) == "sphere") {
        reference.sphere = true;
        reference.center = properties.get<glm::vec3>("center", glm::vec3(0.0f));
        reference.radius = properties.getRequired<float>("radius", engine::Range::positive());
    }
    return std::make_shared<AltitudeMaterial>(p, reference);
}

}  // namespace terrain

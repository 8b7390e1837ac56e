#pragma once

// Terrain colour by altitude and slope: water, sand, grass, rock, snow.
//
// Written with GLSL's vocabulary only (mix, clamp, smoothstep on floats and vec3) so that a
// fragment shader can mirror it line by line; shaders/terrain_altitude.glsl is that mirror.
// Colours are linear RGB reflectances.

#include <glm/glm.hpp>

namespace terrain {

struct AltitudePalette {
    float seaLevel = 0.0f;    // altitude of the water surface (metres)
    float peak = 20.0f;       // altitude of the highest snow (metres); bands are fractions of
                              // the height between sea level and peak
    float waterDepth = 5.0f;  // depth below sea level where the water is fully "deep"
    float sandTop = 0.04f;    // fraction where the beach turns to grass
    float grassTop = 0.5f;    // ... grass to rock
    float snowLine = 0.75f;   // ... rock to snow
    float rockSlope = 0.77f;  // cos of the slope (~40 degrees) beyond which grass and snow give way to rock
    glm::vec3 deepWater{0.02f, 0.05f, 0.16f};
    glm::vec3 shallowWater{0.05f, 0.18f, 0.30f};
    glm::vec3 sand{0.62f, 0.56f, 0.38f};
    glm::vec3 grass{0.12f, 0.30f, 0.07f};
    glm::vec3 rock{0.30f, 0.26f, 0.22f};
    glm::vec3 snow{0.85f, 0.87f, 0.90f};
};

inline float smoothstep01(float edge0, float edge1, float x) {
    const float t = glm::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Water reaches this fraction of the height between sea level and peak above sea level: a
// surface flattened to sea level ("sea_level" of terrain.fractal) is hit by rays at altitudes
// off by rounding, in either direction, and it must not speckle with beach.
inline constexpr float kSeaLevelTolerance = 1e-5f;

// `altitude` in metres, `upDot` = cos of the angle between the surface normal and "up".
inline glm::vec3 altitudeColor(const AltitudePalette& p, float altitude, float upDot) {
    if (altitude <= p.seaLevel + kSeaLevelTolerance * (p.peak - p.seaLevel)) {
        const float depth = glm::clamp((p.seaLevel - altitude) / p.waterDepth, 0.0f, 1.0f);
        return glm::mix(p.shallowWater, p.deepWater, depth);
    }
    const float t = (altitude - p.seaLevel) / (p.peak - p.seaLevel);
    const float land = smoothstep01(0.5f * p.sandTop, p.sandTop, t);
    glm::vec3 color = glm::mix(p.sand, p.grass, land);
    color = glm::mix(color, p.rock, smoothstep01(p.grassTop - 0.05f, p.grassTop + 0.05f, t));
    color = glm::mix(color, p.snow, smoothstep01(p.snowLine - 0.04f, p.snowLine + 0.04f, t));
    // Steep faces above the beach hold neither grass nor snow.
    const float steep = 1.0f - smoothstep01(p.rockSlope - 0.08f, p.rockSlope + 0.08f, upDot);
    return glm::mix(color, p.rock, steep * land);
}

}  // namespace terrain

// The terrain.altitude material's colour for the OpenGL viewer: MaterialPreview::shader of
// plugins/terrain/altitude_material.cpp, which embeds this file at build time. altitudeColor()
// is the line-by-line GLSL mirror of terrain::altitudeColor in plugins/terrain/altitude_color.h
// (keep the two identical; defaults are documented in docs/terrain.md). Colours are linear RGB.
//
// materialParameters (written by AltitudeMaterial::preview(), kAltitudeParameter* there):
//   0 seaLevel, 1 peak, 2 waterDepth, 3 sandTop, 4 grassTop, 5 snowLine, 6 rockSlope (a cosine),
//   7-9 deepWater, 10-12 shallowWater, 13-15 sand, 16-18 grass, 19-21 rock, 22-24 snow,
//   25 reference (0 plane: altitude = y, up = +y; 1 sphere), 26-28 centre, 29 radius.

struct AltitudePalette {
    float seaLevel;
    float peak;
    float waterDepth;
    float sandTop;
    float grassTop;
    float snowLine;
    float rockSlope;
    vec3 deepWater;
    vec3 shallowWater;
    vec3 sand;
    vec3 grass;
    vec3 rock;
    vec3 snow;
};

// kSeaLevelTolerance of altitude_color.h.
#define SEA_LEVEL_TOLERANCE 1e-5

vec3 altitudeColor(AltitudePalette p, float altitude, float upDot) {
    if (altitude <= p.seaLevel + SEA_LEVEL_TOLERANCE * (p.peak - p.seaLevel)) {
        float depth = clamp((p.seaLevel - altitude) / p.waterDepth, 0.0, 1.0);
        return mix(p.shallowWater, p.deepWater, depth);
    }
    float t = (altitude - p.seaLevel) / (p.peak - p.seaLevel);
    float land = smoothstep(0.5 * p.sandTop, p.sandTop, t);
    vec3 color = mix(p.sand, p.grass, land);
    color = mix(color, p.rock, smoothstep(p.grassTop - 0.05, p.grassTop + 0.05, t));
    color = mix(color, p.snow, smoothstep(p.snowLine - 0.04, p.snowLine + 0.04, t));
    float steep = 1.0 - smoothstep(p.rockSlope - 0.08, p.rockSlope + 0.08, upDot);
    return mix(color, p.rock, steep * land);
}

vec3 materialVec3(int first) {
    return vec3(materialParameters[first], materialParameters[first + 1], materialParameters[first + 2]);
}

// As AltitudeMaterial::albedo(): altitude above the plane or sphere, slope from the shading
// normal on whichever side faces up.
vec3 materialColor(vec3 worldPosition, vec3 shadingNormal, vec2 uv, vec3 textureColor) {
    AltitudePalette p = AltitudePalette(materialParameters[0], materialParameters[1], materialParameters[2],
                                        materialParameters[3], materialParameters[4], materialParameters[5],
                                        materialParameters[6], materialVec3(7), materialVec3(10), materialVec3(13),
                                        materialVec3(16), materialVec3(19), materialVec3(22));
    float altitude = worldPosition.y;
    vec3 up = vec3(0.0, 1.0, 0.0);
    if (materialParameters[25] > 0.5) {
        vec3 radial = worldPosition - materialVec3(26);
        float distance = length(radial);
        altitude = distance - materialParameters[29];
        if (distance > 0.0) up = radial / distance;
    }
    return altitudeColor(p, altitude, abs(dot(shadingNormal, up)));
}

// Terrain colour by altitude and slope, the GLSL mirror of terrain::altitudeColor in
// plugins/terrain/altitude_color.h (keep the two identical; defaults are documented in
// docs/terrain.md). Colours are linear RGB.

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

vec3 altitudeColor(AltitudePalette p, float altitude, float upDot) {
    if (altitude <= p.seaLevel) {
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

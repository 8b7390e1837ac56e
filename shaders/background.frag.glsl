#version 330 core
// The environment seen through each pixel (black without one).
#define PI 3.14159265358979
in vec2 ndc;
uniform mat4 worldFromClip;
uniform bool hasEnvironment;
uniform sampler2D environmentMap;
out vec4 fragColor;
void main() {
    if (!hasEnvironment) {
        fragColor = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    vec4 nearPoint = worldFromClip * vec4(ndc, -1.0, 1.0);
    vec4 farPoint = worldFromClip * vec4(ndc, 1.0, 1.0);
    vec3 d = normalize(farPoint.xyz / farPoint.w - nearPoint.xyz / nearPoint.w);
    float theta = acos(clamp(d.y, -1.0, 1.0));
    float phi = atan(-d.x, d.z);
    if (phi < 0.0) phi += 2.0 * PI;
    fragColor = vec4(textureLod(environmentMap, vec2(phi / (2.0 * PI), theta / PI), 0.0).rgb, 1.0);
}

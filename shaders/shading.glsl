// shading.glsl: included by scene.frag.glsl and raycast.frag.glsl (no #version: the
// including file has it). Shading of scene surfaces in linear radiance, with the offline
// renderer's formulas: a
// Lambertian base, and for "glossy" a GGX layer with Schlick Fresnel whose base is weighted by
// (1 - F(cos_o)) (1 - F(cos_i)). Lights are point or directional sources with shadow maps
// (area lights arrive as points with a cosine lobe); the environment adds diffuse light
// through spherical harmonics and mirror-like reflections from its baked lat-long image.

#define MAX_LIGHTS 8
#define PI 3.14159265358979

// Material models (MaterialPreview::Model), plus the surface of an area light.
#define MODEL_DIFFUSE 0
#define MODEL_GLOSSY 1
#define MODEL_MIRROR 2
#define MODEL_GLASS 3
#define MODEL_EMISSIVE 4
#define MODEL_LIGHT_SURFACE 5

uniform vec3 eyePosition;    // world space; for orthographic views a point far behind the film
uniform vec3 viewDirection;  // unit, used instead of the eye position when orthographic
uniform bool orthographic;

uniform int model;
uniform sampler2D colorTexture;
uniform sampler2D specularTexture;
uniform float alpha;  // GGX alpha
uniform float ior;
uniform float emissionScale;
uniform vec3 emissionFront;  // area light surfaces
uniform vec3 emissionBack;

uniform int lightCount;
uniform vec4 lightPosition[MAX_LIGHTS];   // w = 1: point at xyz; w = 0: directional, xyz = travel direction
uniform vec4 lightAxis[MAX_LIGHTS];       // xyz: cosine lobe axis (zero: isotropic); w = 1: two-sided
uniform vec3 lightIntensity[MAX_LIGHTS];  // W/sr, or irradiance for directional lights
uniform int lightShadowLayer[MAX_LIGHTS]; // first layer in shadowMaps, or -1
uniform float lightTexel[MAX_LIGHTS];     // world size of a shadow texel (times the distance for points)
uniform mat4 lightShadowMatrix[MAX_LIGHTS];  // directional lights: clip space of their shadow map
uniform vec2 lightDepthParams[MAX_LIGHTS];    // point lights: depth projection of their faces
uniform sampler2DArrayShadow shadowMaps;
uniform bool shadowsEnabled;
uniform float shadowSlack;  // world units: how much coarser than the surface its shadow caster is (level of detail)

uniform bool hasEnvironment;
uniform sampler2D environmentMap;  // lat-long: s = phi / 2pi with phi = atan(-x, z), t = theta / pi from +y
uniform float environmentLevels;  // MIP levels of environmentMap
uniform vec3 irradianceSH[9];      // irradiance / pi (the radiance a white Lambertian surface reflects)

vec3 fresnelSchlick(vec3 f0, float cosTheta) {
    float m = clamp(1.0 - cosTheta, 0.0, 1.0);
    float m2 = m * m;
    return f0 + (vec3(1.0) - f0) * (m2 * m2 * m);
}

float ggxD(float cosH, float a) {
    float a2 = a * a;
    float c2 = cosH * cosH;
    float d = c2 * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

float ggxLambda(float cosTheta, float a) {
    float c2 = max(cosTheta * cosTheta, 1e-8);
    float tan2 = (1.0 - c2) / c2;
    return 0.5 * (sqrt(1.0 + a * a * tan2) - 1.0);
}

float ggxG2(float cosO, float cosI, float a) { return 1.0 / (1.0 + ggxLambda(cosO, a) + ggxLambda(cosI, a)); }

vec2 latLong(vec3 d) {
    float theta = acos(clamp(d.y, -1.0, 1.0));
    float phi = atan(-d.x, d.z);
    if (phi < 0.0) phi += 2.0 * PI;
    return vec2(phi / (2.0 * PI), theta / PI);
}

vec3 environment(vec3 d, float lod) {
    if (!hasEnvironment) return vec3(0.0);
    return textureLod(environmentMap, latLong(normalize(d)), lod).rgb;
}

// Irradiance / pi around unit normal n from the order-2 spherical-harmonic projection.
vec3 diffuseEnvironment(vec3 n) {
    if (!hasEnvironment) return vec3(0.0);
    return max(irradianceSH[0] + irradianceSH[1] * n.y + irradianceSH[2] * n.z + irradianceSH[3] * n.x +
               irradianceSH[4] * (n.x * n.y) + irradianceSH[5] * (n.y * n.z) + irradianceSH[6] * (3.0 * n.z * n.z - 1.0) +
               irradianceSH[7] * (n.x * n.z) + irradianceSH[8] * (n.x * n.x - n.y * n.y), vec3(0.0));
}

// Where direction d from a point light falls in its six shadow-map faces: the face, the
// coordinates across it and the distance along its axis. The faces' axes are those the
// backend renders them with (scene_renderer.cpp, kPointFaces): +x, -x, +y, -y, +z, -z.
void pointFace(vec3 d, out int face, out vec2 across, out float along) {
    vec3 a = abs(d);
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x > 0.0 ? 0 : 1;
        across = d.x > 0.0 ? vec2(-d.z, -d.y) : vec2(d.z, -d.y);
        along = a.x;
    } else if (a.y >= a.z) {
        face = d.y > 0.0 ? 2 : 3;
        across = d.y > 0.0 ? vec2(d.x, d.z) : vec2(d.x, -d.z);
        along = a.y;
    } else {
        face = d.z > 0.0 ? 4 : 5;
        across = d.z > 0.0 ? vec2(d.x, -d.y) : vec2(-d.x, -d.y);
        along = a.z;
    }
}

// 1 where the point is lit, 0 in shadow. The shadow sampler filters linearly, so one lookup
// is a 2x2 percentage-closer filter. Point lights project analytically rather than through a
// matrix per face: indexing large uniform arrays per fragment is slow on llvmpipe.
float shadow(int light, vec3 position) {
    int layer = lightShadowLayer[light];
    if (!shadowsEnabled || layer < 0) return 1.0;
    vec3 p;
    if (lightPosition[light].w > 0.5) {
        int face;
        vec2 across;
        float along;
        pointFace(position - lightPosition[light].xyz, face, across, along);
        if (along <= 0.0) return 1.0;
        vec2 depth = lightDepthParams[light];  // the faces' projection[2][2] and [3][2]
        p = vec3(across / along, -depth.x + depth.y / along);
        layer += face;
    } else {
        vec4 clip = lightShadowMatrix[light] * vec4(position, 1.0);
        p = clip.xyz / clip.w;
    }
    p = p * 0.5 + 0.5;
    if (p.z >= 1.0) return 1.0;
    return texture(shadowMaps, vec4(p.xy, float(layer), p.z));
}

// The shape's colour at the point (SurfaceInteraction::color): it multiplies the material's
// colour, as in the renderer. Rasterized meshes set it from their vertex colours; ray-cast
// shapes leave it white.
vec3 surfaceTint = vec3(1.0);

// The radiance leaving a surface point towards the viewer. n: the interpolated (or exact)
// normal; ngIn: the geometric normal, either side; uvDx, uvDy: the change of uv to the next
// pixel (texture filtering); frontFacing: the viewer sees the side the shape's outside faces
// (emission shows there only).
vec3 shade(vec3 worldPosition, vec3 n, vec3 ngIn, vec2 uv, vec2 uvDx, vec2 uvDy, bool frontFacing) {
    vec3 wo = orthographic ? -viewDirection : normalize(eyePosition - worldPosition);
    // Opaque surfaces are two-sided, as in the renderer: the geometric normal turned towards
    // the viewer decides the front, and the shading normal follows it.
    vec3 ng = dot(ngIn, wo) < 0.0 ? -ngIn : ngIn;
    if (dot(n, ng) < 0.0) n = -n;
    float cosO = dot(n, wo);


    if (model == MODEL_LIGHT_SURFACE) {
        return frontFacing ? emissionFront : emissionBack;
    }
    vec3 color = textureGrad(colorTexture, uv, uvDx, uvDy).rgb;
    // materialColor() comes from the including file's <material>: the material's own GLSL
    // (MaterialPreview::shader) or the texture's colour unchanged.
    if (model == MODEL_DIFFUSE || model == MODEL_GLOSSY) color = materialColor(worldPosition, n, uv, color);
    color *= surfaceTint;
    if (model == MODEL_EMISSIVE) {
        return frontFacing ? emissionScale * color : vec3(0.0);
    }
    vec3 reflected = reflect(-wo, n);
    if (model == MODEL_MIRROR) {
        return color * environment(reflected, 0.0);
    }
    if (model == MODEL_GLASS) {
        float r0 = (ior - 1.0) / (ior + 1.0);
        float f = fresnelSchlick(vec3(r0 * r0), max(cosO, 0.0)).r;
        vec3 through = refract(-wo, n, 1.0 / ior);
        if (dot(through, through) == 0.0) through = reflected;
        return f * environment(reflected, 0.0) + (1.0 - f) * color * environment(through, 0.0);
    }

    vec3 f0 = model == MODEL_GLOSSY ? textureGrad(specularTexture, uv, uvDx, uvDy).rgb : vec3(0.0);
    vec3 radiance = vec3(0.0);
    if (cosO > 0.0) {
        for (int i = 0; i < lightCount; ++i) {
            vec3 wi;
            vec3 arriving;
            if (lightPosition[i].w > 0.5) {
                vec3 d = lightPosition[i].xyz - worldPosition;
                float distance2 = max(dot(d, d), 1e-12);
                wi = d * inversesqrt(distance2);
                float lobe = 1.0;
                if (dot(lightAxis[i].xyz, lightAxis[i].xyz) > 0.0) {
                    float c = dot(-wi, lightAxis[i].xyz);
                    lobe = lightAxis[i].w > 0.5 ? abs(c) : max(c, 0.0);
                }
                arriving = lightIntensity[i] * lobe / distance2;
            } else {
                wi = -lightPosition[i].xyz;
                arriving = lightIntensity[i];
            }
            float cosI = dot(n, wi);
            if (cosI <= 0.0 || dot(ng, wi) <= 0.0) continue;
            vec3 f;
            if (model == MODEL_GLOSSY) {
                vec3 h = normalize(wo + wi);
                vec3 specular = fresnelSchlick(f0, dot(wo, h)) * (ggxD(dot(n, h), alpha) * ggxG2(cosO, cosI, alpha) / (4.0 * cosO));
                vec3 base = color * (vec3(1.0) - fresnelSchlick(f0, cosO)) * (vec3(1.0) - fresnelSchlick(f0, cosI)) * (cosI / PI);
                f = specular + base;
            } else {
                f = color * (cosI / PI);
            }
            // Looking the shadow up a texel and a half off the surface keeps it from shadowing itself,
            // and shadowSlack more where the shadow maps hold a coarser form of the surface.
            float texel = lightTexel[i] * (lightPosition[i].w > 0.5 ? length(lightPosition[i].xyz - worldPosition) : 1.0);
            radiance += f * arriving * shadow(i, worldPosition + (1.5 * texel + shadowSlack) * ng);
        }
        vec3 diffuseWeight = model == MODEL_GLOSSY ? (vec3(1.0) - fresnelSchlick(f0, cosO)) : vec3(1.0);
        radiance += color * diffuseWeight * diffuseEnvironment(n);
        if (model == MODEL_GLOSSY) {
            // Rougher surfaces reflect a blurrier environment: a higher MIP level.
            radiance += fresnelSchlick(f0, cosO) * environment(reflected, sqrt(alpha) * environmentLevels);
        }
    }
    return radiance;
}

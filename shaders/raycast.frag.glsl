#version 330 core
// Ray-cast shapes: rays through this pixel, from the near to the far plane, in the shape's
// local space, intersected by the plugin's shapeIntersect() (#include <shape>). The hit's
// depth replaces the box's, so ray-cast and rasterized surfaces hide each other correctly.
// One program serves the camera (mode 0: shading.glsl), the mask (mode 1: the pixel-centre
// ray, as the renderer's mask) and the shadow maps (mode 2: depth only).
//
// With multisampling the camera pass casts four rays per pixel and writes the fraction that
// hit as alpha, which alpha-to-coverage turns into sample coverage: silhouettes get the same
// antialiasing as rasterized edges (a discard alone would cover all samples or none).

uniform float shapeParameters[16];
uniform samplerBuffer shapeData;  // ShaderShape::data, one float per texel
uniform int shapeMaterialSlot;    // the slot this pass draws, -1 for all (ShaderShape::materialSlots)
uniform mat4 clipFromWorld;
// Where rays start: the projection's centre, or (orthographic, rayFromCentre false) a point
// rayDirection before the box point, rayDirection spanning the whole view's depth.
uniform bool rayFromCentre;
uniform vec3 rayCentre;
uniform vec3 rayDirection;
in vec3 boxPoint;
uniform mat4 localFromWorld;
uniform mat3 normalMatrix;    // world from local, for normals
uniform int mode;
uniform int subsamples;       // 1 or 4 rays per pixel

out vec4 fragColor;

// The material's per-fragment colour (MaterialPreview::shader), or the texture's as it is.
uniform float materialParameters[32];
#include <material>
#include "shading.glsl"
#include <shape>

struct Hit {
    bool found;
    vec3 worldPosition;
    vec3 normal;  // local
    vec2 uv;
};

// The ray through window position `pixel` (the fragment's own or a sub-pixel offset of it),
// intersected in local space: from the projection's centre (perspective) or from behind the
// film (orthographic) to the point of the box's back face, interpolated per fragment, which
// keeps silhouettes where the renderer has them (a ray from unprojected near and far points
// moved them by hundredths of a pixel when the far plane was far). t runs from 0 at the origin
// to 1 at the box.
Hit castRay(vec2 pixel) {
    vec2 offset = pixel - gl_FragCoord.xy;
    vec3 target = boxPoint + offset.x * dFdx(boxPoint) + offset.y * dFdy(boxPoint);
    vec3 worldOrigin = rayFromCentre ? rayCentre : target - rayDirection;
    vec3 worldDirection = target - worldOrigin;
    Hit hit;
    float t;
    hit.found = shapeIntersect((localFromWorld * vec4(worldOrigin, 1.0)).xyz, mat3(localFromWorld) * worldDirection, t,
                               hit.normal, hit.uv) && t <= 1.0;
    hit.worldPosition = worldOrigin + t * worldDirection;
    // Nothing in front of the near plane.
    vec4 clip = clipFromWorld * vec4(hit.worldPosition, 1.0);
    hit.found = hit.found && clip.z >= -clip.w;
    return hit;
}

void main() {
    Hit hit = castRay(gl_FragCoord.xy);
    float coverage = hit.found ? 1.0 : 0.0;
    if (mode == 0 && subsamples > 1) {
        // Four rays on a rotated grid inside the pixel; shade the first that hits.
        const vec2 offsets[4] = vec2[4](vec2(-0.125, -0.375), vec2(0.375, -0.125), vec2(0.125, 0.375), vec2(-0.375, 0.125));
        coverage = 0.0;
        bool shaded = false;
        for (int i = 0; i < 4; ++i) {
            Hit sub = castRay(gl_FragCoord.xy + offsets[i]);
            if (!sub.found) continue;
            coverage += 0.25;
            if (!shaded && !hit.found) hit = sub;
            shaded = true;
        }
        hit.found = coverage > 0.0;
    }
    if (!hit.found) discard;
    vec4 clip = clipFromWorld * vec4(hit.worldPosition, 1.0);
    gl_FragDepth = clamp(0.5 * clip.z / clip.w + 0.5, 0.0, 1.0);
    if (mode == 1) {
        fragColor = vec4(1.0);
        return;
    }
    if (mode == 2) {
        fragColor = vec4(0.0);
        return;
    }
    vec3 n = normalize(normalMatrix * hit.normal);
    vec3 toViewer = orthographic ? -viewDirection : eyePosition - hit.worldPosition;
    // uv changes to the neighbouring pixels; a jump of more than half the texture is a
    // wrap-around (a sphere's seam), not a footprint.
    vec2 uvDx = dFdx(hit.uv), uvDy = dFdy(hit.uv);
    uvDx -= round(uvDx);
    uvDy -= round(uvDy);
    fragColor = vec4(shade(hit.worldPosition, n, n, hit.uv, uvDx, uvDy, dot(n, toViewer) > 0.0), coverage);
}

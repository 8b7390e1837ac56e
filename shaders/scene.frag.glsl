#version 330 core
// Rasterized scene surfaces: shading.glsl at each fragment of the triangles.

in vec3 worldPosition;
in vec3 worldNormal;
in vec2 uv;
in vec3 shapeColor;

out vec4 fragColor;

// The material's per-fragment colour (MaterialPreview::shader), or the texture's as it is.
uniform float materialParameters[32];
// A mesh skinned on the GPU without vertex normals: shaded with its posed face normal, as the
// triangles() of such a mesh are (ng faces the viewer; the winding's normal does on front faces).
uniform bool faceNormals;
#include <material>
#include "shading.glsl"

void main() {
    vec3 ng = cross(dFdx(worldPosition), dFdy(worldPosition));
    vec3 normal = faceNormals ? (gl_FrontFacing ? ng : -ng) : worldNormal;
    surfaceTint = shapeColor;
    fragColor = vec4(shade(worldPosition, normalize(normal), normalize(ng), uv, dFdx(uv), dFdy(uv), gl_FrontFacing), 1.0);
}

// Linear blend skinning of meshes a shape skins on the GPU (engine::RasterSkin, <engine/raster.h>):
// the same formula as its triangles(). Other meshes leave `skinned` false and draw their
// vertices as they are (attributes 3 and 4 then are not enabled).

layout(location = 3) in uvec4 inJoints;
layout(location = 4) in vec4 inWeights;

uniform bool skinned;
uniform samplerBuffer skinPalette;  // the palette's matrices, four texels (columns) each

mat4 paletteMatrix(uint joint) {
    int first = 4 * int(joint);
    return mat4(texelFetch(skinPalette, first), texelFetch(skinPalette, first + 1), texelFetch(skinPalette, first + 2),
                texelFetch(skinPalette, first + 3));
}

// The vertex's blended matrix, or the identity for meshes not skinned here.
mat4 skinMatrix() {
    if (!skinned) return mat4(1.0);
    return inWeights.x * paletteMatrix(inJoints.x) + inWeights.y * paletteMatrix(inJoints.y) +
           inWeights.z * paletteMatrix(inJoints.z) + inWeights.w * paletteMatrix(inJoints.w);
}

// A normal under the blended matrix: its cofactors (det times the inverse transpose), the
// determinant's sign keeping a mirroring matrix from turning it inside out; a collapsed
// matrix keeps the rest normal.
vec3 skinNormal(mat4 blended, vec3 normal) {
    if (!skinned) return normal;
    vec3 c0 = blended[0].xyz, c1 = blended[1].xyz, c2 = blended[2].xyz;
    vec3 cof0 = cross(c1, c2), cof1 = cross(c2, c0), cof2 = cross(c0, c1);
    vec3 turned = cof0 * normal.x + cof1 * normal.y + cof2 * normal.z;
    float length2 = dot(turned, turned);
    if (!(length2 > 0.0)) return normal;
    return (dot(c0, cof0) < 0.0 ? -1.0 : 1.0) * inversesqrt(length2) * turned;
}

#pragma once

// Triangle meshes of the simple shapes, all centred at the origin of their local space.
// Every mesh has one normal and one uv per vertex and counter-clockwise triangles seen from
// outside. Azimuths follow the sphere's convention: phi = atan2(-z, x), u = phi / 2pi.

#include <engine/geometry.h>

namespace shapes {

// A w x h rectangle in the xy plane facing +z; uv (0, 0) at (-w/2, -h/2), (1, 1) at (w/2, h/2).
engine::TriangleMesh makeQuad(glm::vec2 size);

// An axis-aligned box, 4 vertices and 2 triangles per face so that normals are flat; each face
// maps the whole uv square, seen from outside with u to the right and v up (+y up for the side
// faces, -z up for the top and +z up for the bottom).
engine::TriangleMesh makeBox(glm::vec3 size);

// A disk in the xy plane facing +z, fanned around its centre; planar uvs as for makeQuad with
// w = h = 2 * radius.
engine::TriangleMesh makeDisk(float radius, int segments);

// A cylinder around the y axis from y = -height/2 to height/2. The side has smooth radial
// normals and u = phi / 2pi, v = (y + height/2) / height; the caps (if any) are flat disks
// with planar uvs u = 0.5 + x / 2r, v = 0.5 - z / 2r on the top (+y) and v = 0.5 + z / 2r on
// the bottom, so that both read upright from outside.
engine::TriangleMesh makeCylinder(float radius, float height, int segments, bool caps);

}  // namespace shapes

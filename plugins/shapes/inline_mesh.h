#pragma once

// "trianglemesh": a mesh written directly in the scene file.
//
//   {"type": "trianglemesh",
//    "positions": [[x, y, z], ...] or [x, y, z, x, y, z, ...],
//    "indices": [i0, i1, i2, ...],                 // 3 per triangle, counter-clockwise
//    "normals": same shape as positions (optional, one per position),
//    "uvs": [[u, v], ...] or [u, v, ...] (optional, one per position)}

#include <engine/geometry.h>
#include <engine/properties.h>

namespace shapes {

// Reads and validates the mesh; every problem is a SceneError located at the offending
// element or key.
engine::TriangleMesh readInlineMesh(const engine::Properties& properties);

}  // namespace shapes

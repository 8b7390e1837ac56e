#pragma once

// Triangles for a CSG solid, for backends that cannot ray-cast it (the OpenGL viewer).
//
// Each primitive's surface is sampled on a grid in its own parameters, fine enough for the
// chord error to stay within the tolerance and for the trimming curves (where other
// primitives cut it) to be followed within it. A surface point belongs to the solid's boundary
// when the solid's membership differs just in front of and just behind it; that test also
// says which way the boundary faces (a cutter's surface faces inwards), and it handles
// coincident faces (both sides inside or both outside: not a boundary). Grid triangles whose
// corners disagree are clipped at the trimming curve, located by bisection in the parameter
// domain, so vertices stay on the exact surface. The uv and material slot of each triangle are
// those Solid::firstHit reports.

#include <csg/solid.h>

#include <engine/geometry.h>

#include <cstddef>

namespace csg {

// `tolerance` in solid units; if the mesh would exceed maxTriangles the tolerance is relaxed
// until it fits.
engine::TriangleMesh tessellate(const Solid& solid, double tolerance, std::size_t maxTriangles = 2'000'000);

}  // namespace csg

#pragma once

// A B-rep as the renderer's triangle mesh: the surface beneath (Brep::triangles()), each
// triangle with its face's material slot, so that a B-rep can be rendered in place of the
// solid it describes (the csg plugin's "representation": "brep", the solid plugin's
// "solid.vdb"; docs/solid-modelling.md).

#include <solid/brep.h>

#include <engine/geometry.h>

namespace solid {

enum class MeshNormals : std::uint8_t {
    Flat,    // no vertex normals: each triangle shades with its own plane (polyhedral B-reps)
    Smooth,  // per point, the angle-weighted mean of the normals of the triangles around it
             // (B-reps meshed from a level set, whose triangles approximate a curved surface)
};

// Throws engine::Error (naming `what`) if the B-rep has no triangles or a triangle names a
// point or face that does not exist.
engine::TriangleMesh renderMesh(const Brep& brep, MeshNormals normals, const std::string& what);

}  // namespace solid

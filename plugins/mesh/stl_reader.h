#pragma once

// A reader for STL ("stereolithography") files, the triangle soups CAD tools, CSG modellers
// and slicers exchange.
//
// Binary STL (an 80-byte header, a 32-bit triangle count, 50 bytes per triangle) and ASCII
// STL ("solid ... facet normal ... outer loop vertex x y z ... endsolid"), several solids in
// one file merged, empty solids allowed. A binary file whose header happens to start with
// "solid" (many exporters write one) is recognised by its size. The file's facet normals are
// ignored: the winding gives the orientation, and the mesh is flat shaded.
//
// STL repeats each vertex in every triangle that uses it: corners closer than
// kStlWeldTolerance times the bounding-box diagonal are welded into one vertex, so that the
// mesh is connected (closed, for a watertight part). Triangles that welding collapses (two
// corners on one vertex) are dropped, with a warning.

#include "import_report.h"

#include <engine/geometry.h>

#include <filesystem>

namespace meshio {

inline constexpr float kStlWeldTolerance = 1e-6f;

// Throws engine::Error "<file>: line N: ..." (ASCII) or "<file>: ..." (binary) for files that
// are malformed or truncated; the triangle count of a binary file is checked against its size
// before anything is allocated.
engine::TriangleMesh readStl(const std::filesystem::path& file, ImportReport& report);

// Welds the corners of a triangle soup (3 positions per triangle) within `tolerance` (an
// absolute distance; 0 welds equal positions only): the first corner of a cluster is kept.
// Triangles whose corners do not stay distinct are dropped; `dropped` counts them.
engine::TriangleMesh weldTriangleSoup(const std::vector<glm::vec3>& corners, float tolerance, std::size_t& dropped);

}  // namespace meshio

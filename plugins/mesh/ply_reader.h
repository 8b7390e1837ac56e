#pragma once

// A reader for PLY ("Polygon File Format") triangle meshes.
//
// Accepts format ascii, binary_little_endian and binary_big_endian 1.0 with any scalar types.
// From element "vertex" it takes x y z, optionally nx ny nz and one uv pair (u v, s t,
// texture_u texture_v or texture_s texture_t); from element "face" the list vertex_indices
// (or vertex_index), fan-triangulating polygons. Other elements and properties are skipped.
// A file without faces (no element "face", or none in it) is a point cloud: its vertices, with
// their colours (red green blue or diffuse_red diffuse_green diffuse_blue) where it has them.
//
// Lenient: a UTF-8 byte order mark and header lines with keywords the format does not define
// (Blender 2.4 wrote "Created by Blender3D ...") are skipped, with a warning.
//
// The whole file is read into memory first so that every count in the header can be checked
// against the bytes that are really there before anything is allocated.

#include "imported_mesh.h"
#include "import_report.h"

#include <engine/geometry.h>

#include <cstdint>
#include <filesystem>

namespace meshio {

// Counts above this are refused outright, whatever the file size.
inline constexpr std::uint64_t kMaxPlyElementCount = std::uint64_t(1) << 28;

// Throws engine::Error "<file>: line N: ..." for header and ascii data problems and
// "<file>: <element> I: ..." for binary data problems.
ImportedMesh readPly(const std::filesystem::path& file, ImportReport& report);

}  // namespace meshio

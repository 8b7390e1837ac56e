#pragma once

// Wavefront OBJ meshes and their MTL materials, read with tinyobjloader.

#include "imported_mesh.h"
#include "import_report.h"

#include <engine/properties.h>
#include <engine/registry.h>

#include <filesystem>

namespace meshio {

// Reads `file` (all its objects and groups merged into one mesh) and creates an engine
// material for every MTL material a face uses, through `services`. `properties` is the
// geometry's own bag: material errors are located at its "file" key.
//
// Lenient (docs/geometry.md): the text may be UTF-8 with a byte order mark or UTF-16; MTL
// files are read wherever their mtllib statements are; a missing MTL file, a usemtl naming no
// material and a missing texture leave the faces to the default material (or to Kd); '\' in
// file names is a path separator; point (p) and line (l) statements beside faces are
// skipped. Each is a warning in `report`. A file with vertices and no faces is a point cloud:
// its p statements' vertices, or all vertices (with their colours, v x y z r g b).
// keepPolygons: the faces are not triangulated but kept as a subdivision cage (ImportedMesh::cage,
// with the file's crease and corner tags; obj_cage.h), and the triangle mesh is left empty.
// Throws engine::Error "<file>: ..." for problems of the OBJ or MTL file.
ImportedMesh loadObj(const std::filesystem::path& file, const engine::Properties& properties,
                     engine::HostServices& services, ImportReport& report, bool keepPolygons = false);

}  // namespace meshio

#pragma once

// Wavefront OBJ meshes and their MTL materials, read with tinyobjloader.

#include <engine/geometry.h>
#include <engine/material.h>
#include <engine/properties.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace meshio {

struct ObjMesh {
    engine::TriangleMesh mesh;  // faceMaterials set when the file uses materials
    // One entry per material slot of mesh.faceMaterials; a null material is a slot for faces
    // that name none (the scene's default applies there).
    std::vector<std::shared_ptr<const engine::Material>> materials;
    std::vector<std::string> materialNames;
};

// Reads `file` (all its objects and groups merged into one mesh) and creates an engine
// material for every MTL material a face uses, through `services`. `properties` is the
// geometry's own bag: material errors are located at its "file" key.
// Throws engine::Error "<file>: ..." for problems of the OBJ or MTL file.
ObjMesh loadObj(const std::filesystem::path& file, const engine::Properties& properties,
                engine::HostServices& services);

}  // namespace meshio

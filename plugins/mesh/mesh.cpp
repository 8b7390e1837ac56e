// The "mesh" plugin: triangle meshes from OBJ (with MTL materials) and PLY files.
//
//   {"type": "mesh", "file": "bunny.ply"}
//
// Normals come from the file where it has them; faces without are flat shaded.

#include "obj_loader.h"
#include "ply_reader.h"

#include <engine/geometry.h>
#include <engine/plugin.h>
#include <engine/properties.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <string>

namespace meshio {

namespace {

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

std::shared_ptr<engine::Geometry> createMesh(const engine::Properties& properties, engine::HostServices& services) {
    const std::filesystem::path file = properties.getPath("file");
    const std::string extension = lowercase(file.extension().string());
    auto shape = std::shared_ptr<engine::MeshShape>();
    // Problems of the mesh file are reported at the "file" key of the scene; errors that are
    // already located (a material the MTL file asks for) pass unchanged.
    try {
        if (extension == ".obj") {
            ObjMesh obj = loadObj(file, properties, services);
            engine::validateMesh(obj.mesh, file.string());
            shape = std::make_shared<engine::MeshShape>(std::move(obj.mesh));
            shape->materials = std::move(obj.materials);
            shape->materialNames = std::move(obj.materialNames);
        } else if (extension == ".ply") {
            engine::TriangleMesh mesh = readPly(file);
            engine::validateMesh(mesh, file.string());
            shape = std::make_shared<engine::MeshShape>(std::move(mesh));
        } else {
            throw properties.error("file", "unsupported mesh format \"" + file.extension().string() + "\" (" +
                                               file.string() + "); supported: .obj, .ply");
        }
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw properties.error("file", e.what());
    }
    return std::make_shared<engine::StaticGeometry>(std::move(shape));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("mesh", "triangle mesh from an OBJ (with MTL) or PLY file {file}", &createMesh);
}

}  // namespace

}  // namespace meshio

ENGINE_PLUGIN("mesh", "Triangle meshes from OBJ/MTL and PLY files", meshio::registerTypes)

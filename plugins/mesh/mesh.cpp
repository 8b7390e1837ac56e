// The "mesh" plugin: triangle meshes from OBJ (with MTL materials), PLY and STL files, and
// point clouds from OBJ and PLY files with vertices only.
//
//   {"type": "mesh", "file": "bunny.ply"}
//   {"type": "mesh", "file": "scan.ply", "point_radius": 0.002}
//   {"type": "mesh", "file": "part.STL", "strict": true}
//   {"type": "mesh", "file": "cage.obj", "subdivision": {"level": 3}}
//
// Normals come from the file where it has them; faces without are flat shaded. Recoverable
// problems of the file are warnings (HostServices::warn) unless the import is strict.

#include "import_report.h"
#include "obj_loader.h"
#include "ply_reader.h"
#include "point_cloud.h"
#include "stl_reader.h"

#include <spheres/sphere_set.h>
#include <subdivision/subdivision.h>

#include <engine/geometry.h>
#include <engine/plugin.h>
#include <engine/raster.h>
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

// keepPolygons: an OBJ file's faces as a subdivision cage (ImportedMesh::cage).
ImportedMesh readMeshFile(const std::filesystem::path& file, const engine::Properties& properties,
                          engine::HostServices& services, ImportReport& report, bool keepPolygons) {
    const std::string extension = lowercase(file.extension().string());
    if (extension == ".obj") return loadObj(file, properties, services, report, keepPolygons);
    if (extension == ".ply") return readPly(file, report);
    if (extension == ".stl") {
        ImportedMesh result;
        result.mesh = readStl(file, report);
        return result;
    }
    throw properties.error("file", "unsupported mesh format \"" + file.extension().string() + "\" (" + file.string() +
                                       "); supported: .obj, .ply, .stl");
}

// The point cloud's spheres, with a diffuse material per colour when the file has colours.
std::shared_ptr<engine::Shape> pointCloudShape(PointCloud points, float radius, const engine::Properties& properties,
                                               engine::HostServices& services) {
    std::vector<std::uint32_t> slots;
    std::vector<glm::vec3> palette;
    if (!points.colors.empty()) slots = colorSlots(points.colors, palette);
    auto shape = std::make_shared<spheres::SphereSetShape>(std::move(points.positions), radius, std::move(slots));
    const engine::Value* fileValue = properties.getValue("file");
    const engine::FileLoc loc = fileValue ? fileValue->loc() : properties.loc();
    for (std::size_t slot = 0; slot < palette.size(); ++slot) {
        const glm::vec3& c = palette[slot];
        const std::string name = "point color " + std::to_string(slot);
        const engine::Properties parameters =
            engine::Properties(engine::Value::makeObject(loc), properties.keyPath("file") + "#" + name, properties.baseDir())
                .with("albedo", engine::Value::makeArray({engine::Value::makeNumber(c.r, loc),
                                                          engine::Value::makeNumber(c.g, loc),
                                                          engine::Value::makeNumber(c.b, loc)},
                                                         loc));
        shape->materials.push_back(services.create<engine::Material>("diffuse", parameters));
        shape->materialNames.push_back(name);
    }
    return shape;
}

// The Catmull-Clark surface of the file's polygons (OBJ) or of its triangles welded at equal
// positions (PLY, STL), refused at the key before refining when it would be too large.
std::shared_ptr<engine::MeshShape> subdividedShape(ImportedMesh& imported, const engine::Properties& properties,
                                                   const subdivision::Settings& settings) {
    subdivision::Cage cage = imported.cage.faceSizes.empty() ? subdivision::cageFromTriangles(imported.mesh) : std::move(imported.cage);
    subdivision::checkRefinedSize(properties, settings, cage);
    return std::make_shared<engine::MeshShape>(subdivision::Subdivider(cage, settings.level, settings.surface).mesh());
}

std::shared_ptr<engine::Geometry> createMesh(const engine::Properties& properties, engine::HostServices& services) {
    const std::filesystem::path file = properties.getPath("file");
    const bool strict = properties.get<bool>("strict", services.strictImport());
    const std::optional<float> pointRadius = properties.getOptional<float>("point_radius", engine::Range::positive());
    const std::optional<subdivision::Settings> subdivide = subdivision::readSettings(properties);
    ImportReport report(properties.keyPath("file"), strict);
    std::shared_ptr<engine::Shape> shape;
    // Problems of the mesh file are reported at the "file" key of the scene; errors that are
    // already located (a material the MTL file asks for) pass unchanged.
    try {
        ImportedMesh imported = readMeshFile(file, properties, services, report, subdivide.has_value());
        if (imported.isPointCloud()) {
            if (subdivide) throw properties.error("subdivision", file.string() + " is a point cloud: it has no faces to subdivide");
            const float radius = pointRadius.value_or(defaultPointRadius(imported.points.positions));
            shape = pointCloudShape(std::move(imported.points), radius, properties, services);
        } else {
            if (pointRadius)
                throw properties.error("point_radius", "\"point_radius\" is for point clouds, and " + file.string() +
                                                           " has faces");
            if (imported.cage.faceSizes.empty()) engine::validateMesh(imported.mesh, file.string());
            auto mesh = subdivide ? subdividedShape(imported, properties, *subdivide)
                                  : std::make_shared<engine::MeshShape>(std::move(imported.mesh));
            mesh->materials = std::move(imported.materials);
            mesh->materialNames = std::move(imported.materialNames);
            shape = std::move(mesh);
        }
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw properties.error("file", e.what());
    }
    report.flush(services);
    return std::make_shared<engine::StaticGeometry>(std::move(shape));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.uses<engine::RasterShape>();  // point clouds are drawn as octahedra
    registrar.add<engine::Geometry>(
        "mesh", "triangle mesh from an OBJ (with MTL), PLY or STL file, or a point cloud {file, point_radius, strict, subdivision}",
        &createMesh);
}

}  // namespace

}  // namespace meshio

ENGINE_PLUGIN("mesh", "Triangle meshes and point clouds from OBJ/MTL, PLY and STL files", meshio::registerTypes)

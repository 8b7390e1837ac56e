// The "solid" plugin: solids from spatial enumeration (docs/solid-modelling.md). "solid.vdb"
// reads an OpenVDB level set back as a solid: the grid's zero isosurface is meshed, the B-rep
// built from the triangles, and the B-rep's surface rendered.

#include <solid/brep.h>
#include <solid/level_set.h>
#include <solid/render_mesh.h>

#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/plugin.h>

namespace {

std::shared_ptr<engine::Geometry> createVdbSolid(const engine::Properties& properties, engine::HostServices&) {
    const std::filesystem::path file = properties.getPath("file");
    const std::optional<std::string> grid = properties.getOptional<std::string>("grid");
    const double adaptivity = properties.get<double>("adaptivity", 0.0, engine::Range::unit());

    // A file that cannot be read is the file key's fault; a grid that is missing or not a level
    // set (a fog volume, a vector grid) is the grid key's when one was named.
    solid::LevelSet levelSet;
    try {
        levelSet = solid::LevelSet::read(file, grid.value_or(""));
    } catch (const engine::Error& e) {
        const bool gridProblem = grid && std::filesystem::is_regular_file(file);
        throw properties.error(gridProblem ? "grid" : "file", e.what());
    }
    if (levelSet.empty()) throw properties.error("file", file.string() + ": the level set has no surface (no voxel in its band)");

    const solid::Mesh mesh = levelSet.toMesh(adaptivity);
    if (mesh.triangleCount() == 0)
        throw properties.error("file", file.string() + ": the level set's zero isosurface is empty");
    const solid::Brep brep = solid::Brep::fromTriangles(mesh.points, mesh.indices);
    return std::make_shared<engine::StaticGeometry>(std::make_shared<engine::MeshShape>(
        solid::renderMesh(brep, solid::MeshNormals::Smooth, properties.keyPath())));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("solid.vdb", "a solid read from an OpenVDB level set {file, grid, adaptivity}",
                                    &createVdbSolid);
}

}  // namespace

ENGINE_PLUGIN("solid", "Solid modelling: solids read from OpenVDB level sets", registerTypes)

// The "csg" plugin: constructive solid geometry (docs/csg.md).

#include "brep_options.h"

#include <csg/csg_shape.h>
#include <csg/parse.h>

#include <solid/csg_brep.h>
#include <solid/render_mesh.h>

#include <engine/error.h>
#include <engine/plugin.h>

namespace {

// The solid's B-rep as a triangle mesh with the tree's materials: what the renderer draws in
// place of the exact ray-traced tree. Conversion failures (an empty solid, a non-manifold
// boolean, a curved primitive with "brep_method": "exact") are scene errors at the key that
// asked for the B-rep.
std::shared_ptr<engine::Shape> brepShape(csg::ParsedSolid parsed, const csg::Representation& representation,
                                         const engine::Properties& properties) {
    solid::CsgBrep brep;
    try {
        brep = solid::csgToBrep(*parsed.solid, brepOptions(representation));
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw properties.error("representation", std::string("cannot build the B-rep: ") + e.what());
    }
    // Planar faces shade flat; a level set's triangles approximate curved surfaces.
    const solid::MeshNormals normals =
        brep.method == solid::BrepMethod::Exact ? solid::MeshNormals::Flat : solid::MeshNormals::Smooth;
    auto shape = std::make_shared<engine::MeshShape>(solid::renderMesh(brep.brep, normals, properties.keyPath()));
    shape->materials = std::move(parsed.materials);
    shape->materialNames = std::move(parsed.materialNames);
    return shape;
}

std::shared_ptr<engine::Geometry> createCsg(const engine::Properties& properties, engine::HostServices& services) {
    const csg::Representation representation = csg::readRepresentation(properties);
    csg::ParsedSolid parsed = csg::readSolid(properties, services);
    if (representation.brep)
        return std::make_shared<engine::StaticGeometry>(brepShape(std::move(parsed), representation, properties));
    return std::make_shared<engine::StaticGeometry>(std::make_shared<csg::CsgShape>(std::move(parsed)));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>(
        "csg", "constructive solid geometry {solid, solids, representation, brep_method, brep_resolution, "
               "brep_tolerance, brep_adaptivity}",
        &createCsg);
}

}  // namespace

ENGINE_PLUGIN("csg", "Constructive solid geometry: primitives combined by union, intersection and difference",
              registerTypes)

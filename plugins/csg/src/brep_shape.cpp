#include "brep_shape.h"

#include <solid/csg_brep.h>
#include <solid/csg_brep_options.h>
#include <solid/render_mesh.h>

#include <engine/error.h>

namespace csg {

// What the renderer draws in place of the exact ray-traced tree. Conversion failures (an empty
// solid, a non-manifold boolean, a curved primitive with "brep_method": "exact") are scene
// errors at the key that asked for the B-rep.
std::shared_ptr<engine::Shape> brepShape(ParsedSolid parsed, const Representation& representation,
                                         const engine::Properties& properties) {
    solid::CsgBrep brep;
    try {
        brep = solid::csgToBrep(*parsed.solid, solid::csgBrepOptions(representation));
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

}  // namespace csg

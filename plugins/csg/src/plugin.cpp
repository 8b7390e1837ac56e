// The "csg" plugin: constructive solid geometry (docs/csg.md).

#include "brep_shape.h"

#include <csg/csg_shape.h>
#include <csg/parse.h>

#include <engine/plugin.h>
#include <engine/raster.h>

namespace {

std::shared_ptr<engine::Geometry> createCsg(const engine::Properties& properties, engine::HostServices& services) {
    const csg::Representation representation = csg::readRepresentation(properties);
    csg::ParsedSolid parsed = csg::readSolid(properties, services);
    if (representation.brep)
        return std::make_shared<engine::StaticGeometry>(csg::brepShape(std::move(parsed), representation, properties));
    return std::make_shared<engine::StaticGeometry>(std::make_shared<csg::CsgShape>(std::move(parsed)));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.uses<engine::RasterShape>();  // the viewer draws the tree's tessellation
    registrar.add<engine::Geometry>(
        "csg", "constructive solid geometry {solid, solids, representation, brep_method, brep_resolution, "
               "brep_tolerance, brep_adaptivity}",
        &createCsg);
}

}  // namespace

ENGINE_PLUGIN("csg", "Constructive solid geometry: primitives combined by union, intersection and difference",
              registerTypes)

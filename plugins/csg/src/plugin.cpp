// The "csg" plugin: constructive solid geometry (docs/csg.md).

#include <csg/csg_shape.h>
#include <csg/parse.h>

#include <engine/plugin.h>

namespace {

std::shared_ptr<engine::Geometry> createCsg(const engine::Properties& properties, engine::HostServices& services) {
    return std::make_shared<engine::StaticGeometry>(std::make_shared<csg::CsgShape>(csg::readSolid(properties, services)));
}

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("csg", "constructive solid geometry {solid, solids}", &createCsg);
}

}  // namespace

ENGINE_PLUGIN("csg", "Constructive solid geometry: primitives combined by union, intersection and difference",
              registerTypes)

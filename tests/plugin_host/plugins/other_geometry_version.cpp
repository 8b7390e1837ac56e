// A geometry plugin built against the next geometry interface; the other entries match.
#include "built_against.h"

#include <engine/geometry.h>

namespace {

std::shared_ptr<engine::Geometry> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("test_fresh", "a type nobody else registers", &createNothing);
}

}  // namespace

TEST_PLUGIN_BUILT_AGAINST("other_geometry_version", registerTypes,
                          {"geometry", ENGINE_GEOMETRY_INTERFACE_VERSION + 1},
                          {"material", ENGINE_MATERIAL_INTERFACE_VERSION})

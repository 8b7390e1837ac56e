// A second well-formed plugin, so that a search path can hold two folders that both load.
#include <engine/geometry.h>
#include <engine/plugin.h>

namespace {

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Geometry>("test_other", "a geometry from the other good test plugin",
                                    [](const engine::Properties&, engine::HostServices&) {
                                        return std::shared_ptr<engine::Geometry>();
                                    });
}

}  // namespace

ENGINE_PLUGIN("other_good", "The other good test plugin", registerTypes)

// Registers a light and declares a backend extension interface, but its table states neither
// the light version nor the extension, which this engine does not have.
#include "built_against.h"

#include <engine/light.h>

namespace {

struct FutureExtension {
    static constexpr const char* kInterface = "test.future_extension";
};

std::shared_ptr<engine::Light> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Light>("test_light", "", &createNothing);
    registrar.uses<FutureExtension>();
}

}  // namespace

TEST_PLUGIN_BUILT_AGAINST("unstated_interfaces", registerTypes, {"geometry", ENGINE_GEOMETRY_INTERFACE_VERSION})

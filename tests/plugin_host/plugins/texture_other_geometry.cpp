// A texture-only plugin built against another geometry interface: it never touches geometry,
// so the host must accept it.
#include "built_against.h"

#include <engine/texture.h>

namespace {

std::shared_ptr<engine::Texture> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Texture>("test_texture", "a texture of a plugin built against another geometry",
                                   &createNothing);
}

}  // namespace

TEST_PLUGIN_BUILT_AGAINST("texture_other_geometry", registerTypes,
                          {"geometry", ENGINE_GEOMETRY_INTERFACE_VERSION + 3},
                          {"texture", ENGINE_TEXTURE_INTERFACE_VERSION})

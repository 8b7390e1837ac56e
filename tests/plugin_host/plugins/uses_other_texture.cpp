// A material plugin that evaluates textures (Registrar::uses) and was built against another
// texture interface: its material version matches, the texture one does not.
#include "built_against.h"

#include <engine/material.h>
#include <engine/texture.h>

namespace {

std::shared_ptr<engine::Material> createNothing(const engine::Properties&, engine::HostServices&) { return nullptr; }

void registerTypes(engine::Registrar& registrar) {
    registrar.add<engine::Material>("test_material", "a material that samples textures", &createNothing);
    registrar.uses<engine::Texture>();
}

}  // namespace

TEST_PLUGIN_BUILT_AGAINST("uses_other_texture", registerTypes,
                          {"material", ENGINE_MATERIAL_INTERFACE_VERSION},
                          {"texture", ENGINE_TEXTURE_INTERFACE_VERSION + 1})

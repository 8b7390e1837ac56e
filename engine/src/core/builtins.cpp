#include "builtins.h"

namespace engine {

void registerBuiltinTypes(Registry& registry) {
    Registrar registrar("<builtin>");
    registerBuiltinTextures(registrar);
    registerBuiltinMaterials(registrar);
    registerBuiltinLights(registrar);
    registerBuiltinCameras(registrar);
    registerBuiltinIntegrators(registrar);
    registerEmbreeAccelerator(registrar);
    for (TypeInfo& info : registrar.takeStaged()) registry.add(std::move(info));
}

}  // namespace engine

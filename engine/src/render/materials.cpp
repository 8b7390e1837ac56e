#include "builtins.h"

namespace engine {

// Placeholder until this module lands.
void registerBuiltinMaterials(Registrar&) {}

}  // namespace engine

#include "builtins.h"

namespace engine {

// Placeholder until this module lands.
void registerBuiltinLights(Registrar&) {}

}  // namespace engine

#include "builtins.h"

namespace engine {

// Placeholder until this module lands.
void registerBuiltinTextures(Registrar&) {}

}  // namespace engine

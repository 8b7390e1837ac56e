#include "builtins.h"

namespace engine {

// Placeholder until this module lands.
void registerBuiltinIntegrators(Registrar&) {}

}  // namespace engine

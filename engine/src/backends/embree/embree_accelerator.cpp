#include "builtins.h"

namespace engine {

// Placeholder until this module lands.
void registerEmbreeAccelerator(Registrar&) {}

}  // namespace engine

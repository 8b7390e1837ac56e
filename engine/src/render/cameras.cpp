#include "builtins.h"

namespace engine {

// Placeholder until this module lands.
void registerBuiltinCameras(Registrar&) {}

}  // namespace engine

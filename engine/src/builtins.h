#pragma once

// Registration functions of the built-in types, one per module, called by
// registerBuiltinTypes() (core/registry.cpp). Internal to the engine library.

#include <engine/registry.h>

namespace engine {

void registerBuiltinTextures(Registrar& registrar);     // render/textures.cpp
void registerBuiltinMaterials(Registrar& registrar);    // render/materials.cpp
void registerBuiltinLights(Registrar& registrar);       // render/lights.cpp (and environments)
void registerBuiltinCameras(Registrar& registrar);      // render/cameras.cpp
void registerBuiltinIntegrators(Registrar& registrar);  // render/integrators.cpp
void registerEmbreeAccelerator(Registrar& registrar);   // backends/embree/embree_accelerator.cpp

}  // namespace engine

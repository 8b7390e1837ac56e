// Scene files: the JSON document parser (engine/src/core/document.cpp) and the scene loader
// (engine/src/scene/scene_loader.cpp) with the engine's built-in types. Geometry types come from
// plugins, which this build does not load: a geometry is an "unknown type" error, so the loader's
// handling of materials, textures, lights, cameras, nodes, animation and includes is what runs.

#include "fuzz_support.h"

#include <engine/registry.h>
#include <engine/scene_loader.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const engine::Registry registry = [] {
        engine::Registry r;
        engine::registerBuiltinTypes(r);
        return r;
    }();
    const std::filesystem::path file = engine_fuzz::writeInput("scene.json", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] { engine::loadScene(file, registry); });
    return 0;
}

// glTF 2.0 (plugins/character/gltf_import.cpp): tinygltf's parse and the importer's checks of
// accessors, skins, animations and materials. An input that starts with the binary magic "glTF"
// is read as a .glb file, any other as a .gltf file (buffers as data URIs; an external buffer
// is a missing file here).

#include "fuzz_support.h"

#include <gltf_import.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool binary = engine_fuzz::startsWith(data, size, "glTF");
    const std::filesystem::path file = engine_fuzz::writeInput(binary ? "fuzz.glb" : "fuzz.gltf", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] { character::importGltf(file); });
    return 0;
}

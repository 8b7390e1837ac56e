// Wavefront OBJ (plugins/mesh/obj_loader.cpp): the text decoding, tinyobjloader's parse and the
// loader's checks of what it returns, as the mesh plugin reads a file (lenient, warnings kept).

#include "mesh_fuzz_support.h"

#include <obj_loader.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.obj", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] {
        meshio::ImportReport report("geometries.fuzz.file", false);
        meshio::loadObj(file, engine_fuzz::meshProperties("fuzz.obj"), engine_fuzz::meshHostServices(), report);
    });
    return 0;
}

// STL meshes (plugins/mesh/stl_reader.cpp): binary and ASCII, and the welding of the soup.

#include "fuzz_support.h"

#include <stl_reader.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.stl", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] {
        meshio::ImportReport report("geometries.fuzz.file", false);
        meshio::readStl(file, report);
    });
    return 0;
}

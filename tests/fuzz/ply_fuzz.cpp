// PLY meshes and point clouds (plugins/mesh/ply_reader.cpp): header, ascii and binary data.

#include "fuzz_support.h"

#include <ply_reader.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.ply", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] {
        meshio::ImportReport report("geometries.fuzz.file", false);
        meshio::readPly(file, report);
    });
    return 0;
}

// Wavefront OBJ (plugins/mesh/obj_loader.cpp): the text decoding, tinyobjloader's parse and the
// loader's checks of what it returns, as the mesh plugin reads a file (lenient, warnings kept);
// and the same file as a subdivision cage (its polygons and t tags), refined once.

#include "mesh_fuzz_support.h"

#include <obj_loader.h>

#include <subdivision/subdivision.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.obj", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] {
        meshio::ImportReport report("geometries.fuzz.file", false);
        meshio::loadObj(file, engine_fuzz::meshProperties("fuzz.obj"), engine_fuzz::meshHostServices(), report);
    });
    engine_fuzz::expectOnlyEngineErrors([&] {
        meshio::ImportReport report("geometries.fuzz.file", false);
        const meshio::ImportedMesh cage =
            meshio::loadObj(file, engine_fuzz::meshProperties("fuzz.obj"), engine_fuzz::meshHostServices(), report, true);
        if (subdivision::kAvailable && !cage.cage.faceSizes.empty()) subdivision::Subdivider(cage.cage, 1);
    });
    return 0;
}

// MTL material libraries (plugins/mesh/obj_loader.cpp): the input is the MTL file of a fixed
// OBJ triangle whose faces use every material the input names with "newmtl", so that each
// becomes an engine material through the host services.

#include "mesh_fuzz_support.h"

#include <obj_loader.h>

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    engine_fuzz::writeInput("fuzz.mtl", data, size);
    std::ostringstream obj;
    obj << "mtllib fuzz.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";
    std::istringstream mtl(std::string(reinterpret_cast<const char*>(data), size));
    for (std::string line; std::getline(mtl, line);) {
        if (line.rfind("newmtl ", 0) != 0) continue;
        obj << "usemtl " << line.substr(7) << "\nf 1/1 2/2 3/3\n";
    }
    obj << "usemtl not-in-the-library\nf 1/1 2/2 3/3\n";
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.obj", obj.str());
    engine_fuzz::expectOnlyEngineErrors([&] {
        meshio::ImportReport report("geometries.fuzz.file", false);
        meshio::loadObj(file, engine_fuzz::meshProperties("fuzz.obj"), engine_fuzz::meshHostServices(), report);
    });
    return 0;
}

// Height-map (base-map) images as the terrain plugin reads them: engine::readDataImage's size
// checks before allocating and its conversion (engine/src/image/image.cpp), and the terrain
// library's checks of the pixels (plugins/libs/terrain/src/terrain_params.cpp), through
// OpenImageIO's readers. The file is named by its format's magic bytes (PNG, OpenEXR, TIFF,
// JPEG, PFM, Radiance HDR, PNM, BMP), as a user's file would be, so that OpenImageIO opens it
// with that reader first.

#include "fuzz_support.h"

#include <engine/document.h>
#include <engine/properties.h>
#include <terrain/terrain_params.h>

#include <string>

namespace {

std::string heightmapExtension(const std::uint8_t* data, std::size_t size) {
    using engine_fuzz::startsWith;
    if (startsWith(data, size, "\x89PNG")) return ".png";
    if (startsWith(data, size, "\x76\x2f\x31\x01")) return ".exr";
    if (startsWith(data, size, "II*") || startsWith(data, size, "MM\0*")) return ".tif";
    if (startsWith(data, size, "\xff\xd8")) return ".jpg";
    if (startsWith(data, size, "PF") || startsWith(data, size, "Pf")) return ".pfm";
    if (startsWith(data, size, "#?")) return ".hdr";
    if (size >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6') return ".pnm";
    if (startsWith(data, size, "BM")) return ".bmp";
    return ".png";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string name = "base" + heightmapExtension(data, size);
    engine_fuzz::writeInput(name, data, size);
    engine::Value base = engine::Value::makeObject();
    base.set("file", engine::Value::makeString(name));
    engine::Value object = engine::Value::makeObject();
    object.set("size", engine::Value::makeNumber(3));
    object.set("base", std::move(base));
    const engine::Properties properties(std::move(object), "geometries.fuzz", engine_fuzz::workFolder());
    engine_fuzz::expectOnlyEngineErrors(
        [&] { terrain::buildHeightGrid(terrain::readHeightFieldConfig(properties), properties); });
    return 0;
}

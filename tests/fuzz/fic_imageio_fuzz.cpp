// The fic OpenImageIO plugin's reader (plugins/libs/fic/imageio/fic_imageio.cpp, compiled
// into this target): valid_file, open (which decodes, at the file's size and with fic:width)
// and every scanline. Errors must come back as false with an error message, never as an
// exception across the plugin boundary.

#include "fic_fuzz_support.h"

#include <OpenImageIO/imageio.h>

#include <memory>

OIIO_PLUGIN_NAMESPACE_BEGIN
OIIO_PLUGIN_EXPORTS_BEGIN
ImageInput* fic_input_imageio_create();
OIIO_PLUGIN_EXPORTS_END
OIIO_PLUGIN_NAMESPACE_END

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::uint8_t> bytes = engine_fuzz::forgedFic(data, size);
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.fic", bytes.data(), bytes.size());
    // The decode size is the file's, which may be large: skip what fic_fuzz also skips.
    try {
        const fic::FileInfo info = fic::parseInfo(bytes);
        if (long(info.width) * info.height > engine_fuzz::kMaxDecodedPixels) return 0;
    } catch (const engine::Error&) {
    }
    for (const int width : {0, 1 + int(size % 64)}) {
        const std::unique_ptr<OIIO::ImageInput> in(OIIO::fic_input_imageio_create());
        if (!in->valid_file(file.string())) continue;
        OIIO::ImageSpec config, spec;
        if (width > 0) config.attribute("fic:width", width);
        if (!in->open(file.string(), spec, config)) {
            (void)in->geterror();
            continue;
        }
        std::vector<std::uint8_t> row(spec.scanline_bytes());
        for (int y = 0; y < spec.height; ++y) in->read_scanline(y, 0, OIIO::TypeDesc::UINT8, row.data());
        in->close();
    }
    return 0;
}

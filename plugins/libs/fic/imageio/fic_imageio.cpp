// fic.imageio.so: an OpenImageIO input plugin for .fic files (docs/fic.md, "OpenImageIO
// plugin"), so that oiiotool, iinfo and the engine's image textures read them.
//
// The whole image is decoded in open(): a fractal code has no scanlines of its own, every
// pixel depends on the whole set of maps. The decode size may be chosen through the open
// configuration (fic:width, fic:scale), since the maps are resolution independent.

#include <fic/decoder.h>
#include <fic/file_format.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <vector>

OIIO_PLUGIN_NAMESPACE_BEGIN

namespace {

class FicInput final : public ImageInput {
public:
    const char* format_name() const override { return "fic"; }
    bool valid_file(const std::string& filename) const override;
    bool open(const std::string& name, ImageSpec& newspec) override { return open(name, newspec, ImageSpec()); }
    bool open(const std::string& name, ImageSpec& newspec, const ImageSpec& config) override;
    bool close() override;
    bool read_native_scanline(int subimage, int miplevel, int y, int z, void* data) override;

private:
    std::vector<std::uint8_t> pixels_;  // the decoded image, 8 bits a channel as the file codes them
};

bool FicInput::valid_file(const std::string& filename) const {
    static constexpr unsigned char kMagic[4] = {0x89, 'F', 'I', 'C'};
    unsigned char magic[4] = {};
    std::ifstream in(filename, std::ios::binary);
    return in.read(reinterpret_cast<char*>(magic), 4) && std::memcmp(magic, kMagic, 4) == 0;
}

bool FicInput::open(const std::string& name, ImageSpec& newspec, const ImageSpec& config) {
    close();
    fic::DecodeOptions options;
    options.width = config.get_int_attribute("fic:width", 0);
    options.scale = config.get_float_attribute("fic:scale", 1.0f);
    if (options.width < 0) {
        errorfmt("{}: fic:width {} must be positive", name, options.width);
        return false;
    }
    // The fic library reports every problem (missing, truncated or corrupt file, a decode
    // size beyond the engine's limits) as an exception naming the file; OIIO wants an error
    // and a false return instead, never an exception across the plugin boundary.
    try {
        const fic::DecodeResult decoded = fic::decode(fic::readFile(name), options);
        const engine::Image& image = decoded.image;
        m_spec = ImageSpec(image.width, image.height, image.channels, TypeDesc::UINT8);
        if (image.channels == 1) m_spec.channelnames = {"Y"};
        // Decoded values are the coded 8-bit display values of the source image.
        m_spec.attribute("oiio:ColorSpace", "sRGB");
        m_spec.attribute("fic:iterations", decoded.iterations);
        m_spec.attribute("fic:converged", int(decoded.converged));
        pixels_.resize(image.pixels.size());
        std::transform(image.pixels.begin(), image.pixels.end(), pixels_.begin(), [](float v) {
            return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
        });
    } catch (const std::exception& e) {
        errorfmt("{}", e.what());
        return false;
    }
    newspec = m_spec;
    return true;
}

bool FicInput::close() {
    pixels_.clear();
    pixels_.shrink_to_fit();
    return true;
}

bool FicInput::read_native_scanline(int subimage, int miplevel, int y, int /*z*/, void* data) {
    if (!seek_subimage(subimage, miplevel)) return false;
    if (y < 0 || y >= m_spec.height || pixels_.empty()) {
        errorfmt("fic: scanline {} is outside the image", y);
        return false;
    }
    const std::size_t row = std::size_t(m_spec.width) * std::size_t(m_spec.nchannels);
    std::memcpy(data, pixels_.data() + std::size_t(y) * row, row);
    return true;
}

}  // namespace

OIIO_PLUGIN_EXPORTS_BEGIN

OIIO_EXPORT int fic_imageio_version = OIIO_PLUGIN_VERSION;

OIIO_EXPORT const char* fic_imageio_library_version() { return "fic format 1"; }

OIIO_EXPORT ImageInput* fic_input_imageio_create() { return new FicInput; }

OIIO_EXPORT const char* fic_input_extensions[] = {"fic", nullptr};

OIIO_PLUGIN_EXPORTS_END

OIIO_PLUGIN_NAMESPACE_END

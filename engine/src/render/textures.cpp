// Built-in textures: "constant", "checker" and "image".

#include "builtins.h"
#include "image/image_read.h"
#include "render/image_map.h"

#include <engine/atomic_file.h>
#include <engine/image.h>
#include <engine/texture.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <unistd.h>

namespace engine {

// ---------------------------------------------------------------------------------------------
// ImageMap

ImageMap ImageMap::load(const std::filesystem::path& path) { return fromImage(readImage(path), path); }

ImageMap ImageMap::fromImage(const Image& image, const std::filesystem::path& path) {
    if (image.channels < 1) throw Error(path.string() + ": image has no channels");
    std::vector<glm::vec3> pixels(std::size_t(image.width) * std::size_t(image.height));
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const float* p = image.at(x, y);
            // One or two channels: grey (and alpha); three or more: RGB (and alpha or others).
            glm::vec3 rgb = image.channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
            if (!std::isfinite(rgb.r) || !std::isfinite(rgb.g) || !std::isfinite(rgb.b)) {
                throw Error(path.string() + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is not a finite number");
            }
            pixels[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] = glm::max(rgb, glm::vec3(0.0f));
        }
    }
    return ImageMap(image.width, image.height, std::move(pixels));
}

ImageMap::ImageMap(int width, int height, std::vector<glm::vec3> pixels)
    : width_(width), height_(height), pixels_(std::move(pixels)) {
    if (width <= 0 || height <= 0 || pixels_.size() != std::size_t(width) * std::size_t(height))
        throw Error("ImageMap: " + std::to_string(pixels_.size()) + " pixels for " + std::to_string(width) + "x" +
                    std::to_string(height));
    glm::dvec3 sum(0.0);
    for (const glm::vec3& p : pixels_) sum += glm::dvec3(p);
    average_ = glm::vec3(sum / double(pixels_.size()));
}

namespace {

// The two texels around continuous texel coordinate x (texel centres at i + 0.5) and the
// weight of the second one.
struct TexelPair {
    int first, second;
    float weight;
};

TexelPair texelPair(float coord, int size, ImageMap::Wrap wrap) {
    if (!std::isfinite(coord)) coord = 0.0f;
    if (wrap == ImageMap::Wrap::Repeat) {
        coord -= std::floor(coord);
    } else {
        coord = std::clamp(coord, 0.0f, 1.0f);
    }
    const float x = coord * float(size) - 0.5f;
    const float x0 = std::floor(x);
    int first = int(x0), second = first + 1;
    if (wrap == ImageMap::Wrap::Repeat) {
        first = (first % size + size) % size;
        second = second % size;
    } else {
        first = std::clamp(first, 0, size - 1);
        second = std::clamp(second, 0, size - 1);
    }
    return {first, second, x - x0};
}

}  // namespace

glm::vec3 ImageMap::bilinear(glm::vec2 st, Wrap wrapS, Wrap wrapT) const {
    const TexelPair s = texelPair(st.x, width_, wrapS);
    const TexelPair t = texelPair(st.y, height_, wrapT);
    const glm::vec3 top = glm::mix(texel(s.first, t.first), texel(s.second, t.first), s.weight);
    const glm::vec3 bottom = glm::mix(texel(s.first, t.second), texel(s.second, t.second), s.weight);
    return glm::mix(top, bottom, t.weight);
}

namespace {

// ---------------------------------------------------------------------------------------------
// Checker

// Alternating squares of two textures, box-filtered over the pixel footprint (pbrt's
// closed-form integral) so that distant checkerboards fade to the mean instead of aliasing.
class CheckerTexture final : public Texture {
public:
    CheckerTexture(std::shared_ptr<Texture> even, std::shared_ptr<Texture> odd, float scale)
        : even_(std::move(even)), odd_(std::move(odd)), scale_(scale) {}

    glm::vec3 eval(const TextureCoord& coord) const override {
        const glm::vec2 st = scale_ * coord.uv;
        const float ds = scale_ * std::max(std::abs(coord.duvdx.x), std::abs(coord.duvdy.x));
        const float dt = scale_ * std::max(std::abs(coord.duvdx.y), std::abs(coord.duvdy.y));
        if (std::floor(st.x - ds) == std::floor(st.x + ds) && std::floor(st.y - dt) == std::floor(st.y + dt)) {
            return isOdd(std::floor(st.x) + std::floor(st.y)) ? odd_->eval(coord) : even_->eval(coord);
        }
        float oddFraction = 0.5f;  // footprints over a whole check see the mean
        if (ds <= 1.0f && dt <= 1.0f) {
            const float s = oddCellFraction(st.x, ds), t = oddCellFraction(st.y, dt);
            // Cells where exactly one of the two coordinates is odd have odd parity.
            oddFraction = s + t - 2.0f * s * t;
        }
        return (1.0f - oddFraction) * even_->eval(coord) + oddFraction * odd_->eval(coord);
    }

    glm::vec3 average() const override { return 0.5f * (even_->average() + odd_->average()); }
    bool changesOverTime() const override { return even_->changesOverTime() || odd_->changesOverTime(); }

private:
    static bool isOdd(float integer) { return std::fmod(integer, 2.0f) != 0.0f; }

    // Integral of [floor(y) is odd] for y from 0 to x.
    static float oddCellIntegral(float x) {
        const float half = std::floor(x / 2.0f);
        return half + 2.0f * std::max(x / 2.0f - half - 0.5f, 0.0f);
    }

    // Fraction of [x - d, x + d] that lies in odd cells.
    static float oddCellFraction(float x, float d) {
        if (d <= 0.0f) return isOdd(std::floor(x)) ? 1.0f : 0.0f;
        return std::clamp((oddCellIntegral(x + d) - oddCellIntegral(x - d)) / (2.0f * d), 0.0f, 1.0f);
    }

    std::shared_ptr<Texture> even_, odd_;
    float scale_;
};

// ---------------------------------------------------------------------------------------------
// Image

// OpenImageIO's TextureSystem filters the texel values a file stores, and 8- and 16-bit files
// store sRGB-encoded values, which must not be averaged. So each image is decoded to linear
// light once (readImage) and converted into a tiled, MIP-mapped half-float OpenEXR in the
// texture cache folder; the TextureSystem then does the MIP selection and anisotropic
// filtering from the pixel footprint. The cache file is named by the source's path, size and
// modification time, so an edited image is converted again.
std::filesystem::path textureCacheFolder() {
    if (const char* folder = std::getenv("ENGINE_TEXTURE_CACHE"); folder && *folder) return folder;
    return std::filesystem::temp_directory_path() / ("fractal-engine-textures-" + std::to_string(::getuid()));
}

// The most the cache folder may hold before its least recently used textures go: 1 GiB, or
// $ENGINE_TEXTURE_CACHE_MB megabytes.
std::uintmax_t textureCacheLimit() {
    constexpr std::uintmax_t kDefault = std::uintmax_t(1) << 30;
    const char* text = std::getenv("ENGINE_TEXTURE_CACHE_MB");
    if (!text || !*text) return kDefault;
    char* end = nullptr;
    const double megabytes = std::strtod(text, &end);
    if (end == text || *end || !(megabytes >= 0.0 && megabytes < 1e9)) return kDefault;
    return std::uintmax_t(megabytes * 1024.0 * 1024.0);
}

// Removes the least recently used textures (by modification time: a cache hit touches its
// file) until the folder holds at most textureCacheLimit() bytes, never `keep`. Best effort:
// a folder another process changes meanwhile is pruned next time.
void pruneTextureCache(const std::filesystem::path& folder, const std::filesystem::path& keep) try {
    struct Entry {
        std::filesystem::file_time_type used;
        std::uintmax_t bytes;
        std::filesystem::path path;
    };
    std::vector<Entry> entries;
    std::uintmax_t total = 0;
    std::error_code error;
    for (const auto& item : std::filesystem::directory_iterator(folder, error)) {
        if (!item.is_regular_file(error) || item.path().extension() != ".exr" || item.path().filename().string().front() == '.') continue;
        const std::uintmax_t bytes = item.file_size(error);
        if (error) continue;
        total += bytes;
        if (item.path() != keep) entries.push_back({item.last_write_time(error), bytes, item.path()});
    }
    const std::uintmax_t limit = textureCacheLimit();
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
    for (const Entry& entry : entries) {
        if (total <= limit) break;
        if (std::filesystem::remove(entry.path, error)) total -= entry.bytes;
    }
} catch (const std::filesystem::filesystem_error&) {
}

// The MIP-mapped copy of `source` decoded at `decodeScale` times its coded size (files that
// decode at any size: .fic files, docs/fic.md), or as stored if decodeScale is 0.
std::filesystem::path mipmappedCopy(const std::filesystem::path& source, double decodeScale) {
    std::error_code error;
    const auto absolute = std::filesystem::absolute(source, error);
    const auto size = std::filesystem::file_size(source, error);
    const auto modified = std::filesystem::last_write_time(source, error).time_since_epoch().count();
    const std::size_t key = std::hash<std::string>()(absolute.string() + "|" + std::to_string(size) + "|" + std::to_string(modified) +
                                                     (decodeScale > 0.0 ? "|" + std::to_string(decodeScale) : ""));
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016zx", key);
    const std::filesystem::path folder = textureCacheFolder();
    const std::filesystem::path cached = folder / (source.stem().string() + "-" + hex + ".exr");
    if (std::filesystem::exists(cached, error)) {  // a name the system refuses is not cached: made below, or an error there
        std::filesystem::last_write_time(cached, std::filesystem::file_time_type::clock::now(), error);  // recently used
        return cached;
    }

    OIIO::ImageSpec hints;
    if (decodeScale > 0.0) hints.attribute("fic:scale", float(decodeScale));
    const ImageMap image = ImageMap::fromImage(readImage(source, hints), source);  // linear RGB, finite, non-negative
    OIIO::ImageBuf linear(OIIO::ImageSpec(image.width(), image.height(), 3, OIIO::TypeDesc::FLOAT));
    linear.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, &image.texel(0, 0));

    std::filesystem::create_directories(folder, error);
    if (error) throw Error(folder.string() + ": cannot create the texture cache folder: " + error.message());
    OIIO::ImageSpec config;
    config.format = OIIO::TypeDesc::HALF;
    config.tile_width = config.tile_height = 64;
    config.attribute("compression", "zip");
    // Atomically, so that a concurrent or interrupted conversion never leaves a truncated
    // texture behind.
    writeAtomically(cached, [&](const std::filesystem::path& temporary) {
        if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, linear, temporary.string(), config))
            throw Error(source.string() + ": cannot make a MIP-mapped texture: " + OIIO::geterror());
    });
    pruneTextureCache(folder, cached);
    return cached;
}

OIIO::TextureSystem& textureSystem() {
    // The process-wide shared TextureSystem, owned by OIIO.
    static OIIO::TextureSystem* system = [] {
        OIIO::TextureSystem* ts = OIIO::TextureSystem::create(true);
        ts->attribute("max_memory_MB", 512.0f);
        return ts;
    }();
    return *system;
}

// Files whose reader decodes them at any size asked for (fic.imageio.so reads the fic:scale
// hint: docs/fic.md). Asks OIIO for the file's reader without opening (decoding) it.
bool decodesAtAnySize(const std::filesystem::path& file) {
    const std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create(file.string());
    if (!in) {
        OIIO::geterror();  // no reader: readImage says so with the file's name
        return false;
    }
    return std::string_view(in->format_name()) == "fic";
}

// The decoded size of a width x height file at `scale`, as the fic decoder rounds it.
glm::ivec2 decodedSize(glm::ivec2 coded, double scale) {
    const auto side = [](double v) { return int(std::max(1.0, std::min(std::round(v), 1e9))); };
    return {side(coded.x * scale), side(coded.y * scale)};
}

bool withinImageLimits(glm::ivec2 size) {
    return size.x <= kMaxImageSide && size.y <= kMaxImageSide && std::int64_t(size.x) * size.y <= kMaxImagePixels;
}

// A decode_scale that would decode the file beyond the engine's image limits.
struct DecodeScaleError : Error {
    using Error::Error;
};

// The automatic decode scales of a file that decodes at any size: 1, 2, 4 and 8 times the
// coded size, as far as the engine's image limits allow.
constexpr int kAutoDecodeLevels = 4;

// uv (0, 0) is the bottom-left corner of the image; the TextureSystem's t runs downwards.
//
// A file that decodes at any size (.fic) with no decode_scale has one MIP-mapped copy per
// automatic decode scale, each made the first time a lookup needs it: a lookup uses the
// smallest scale at which its pixel footprint spans at least about one texel (a footprint of
// 0, unknown, uses the coded size). Which copy a lookup reads depends on its footprint alone,
// and a copy is made once whichever thread asks first, so renders stay the same for any
// number of threads.
class ImageTexture final : public Texture {
public:
    // decodeScale: the one scale a file that decodes at any size is decoded at, 0 for the
    // automatic scales (or for any other file, as stored).
    ImageTexture(const std::filesystem::path& file, OIIO::TextureOpt::Wrap wrap, double decodeScale, bool anySize)
        : file_(file), wrap_(wrap) {
        Level& coded = addLevel(0.0);
        openLevelOrThrow(coded);
        resolution_ = fullResolution(coded);
        if (decodeScale > 0.0 && decodeScale != 1.0) {
            const glm::ivec2 decoded = decodedSize(resolution_, decodeScale);
            if (!withinImageLimits(decoded))
                throw DecodeScaleError(file.string() + ": decoding at " + formatScale(decodeScale) + " times its " +
                            std::to_string(resolution_.x) + "x" + std::to_string(resolution_.y) + " pixels gives " +
                            std::to_string(decoded.x) + "x" + std::to_string(decoded.y) + ", beyond the limit of " +
                            std::to_string(kMaxImageSide) + " pixels per side and " + std::to_string(kMaxImagePixels) +
                            " pixels in all");
            levels_.clear();
            openLevelOrThrow(addLevel(decodeScale));
            resolution_ = fullResolution(*levels_.front());
        } else if (anySize && decodeScale == 0.0) {
            for (int level = 1; level < kAutoDecodeLevels && withinImageLimits(decodedSize(resolution_, double(1 << level)));
                 ++level)
                addLevel(double(1 << level));
        }
        // The mean is the top MIP level: a 1x1 lookup with a footprint covering the image.
        float mean[3] = {0.0f, 0.0f, 0.0f};
        lookup(levels_.front()->handle, 0.5f, 0.5f, 1.0f, 0.0f, 0.0f, 1.0f, mean);
        average_ = {mean[0], mean[1], mean[2]};
    }

    glm::vec3 eval(const TextureCoord& coord) const override {
        float rgb[3] = {0.0f, 0.0f, 0.0f};
        lookup(handleFor(coord), coord.uv.x, 1.0f - coord.uv.y, coord.duvdx.x, -coord.duvdx.y, coord.duvdy.x,
               -coord.duvdy.y, rgb);
        return {rgb[0], rgb[1], rgb[2]};
    }
    glm::vec3 average() const override { return average_; }
    glm::ivec2 resolution() const override { return resolution_; }

private:
    // One MIP-mapped copy of the file; handle and error are set once (std::call_once) and
    // then only read.
    struct Level {
        double scale = 0.0;  // decode scale, 0: as stored
        std::once_flag made;
        OIIO::TextureSystem::TextureHandle* handle = nullptr;
        std::string error;   // why handle is null
    };

    static std::string formatScale(double scale) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", scale);
        return text;
    }

    // The size of a level's full-resolution MIP level: the decoded image's.
    static glm::ivec2 fullResolution(const Level& level) {
        int size[2] = {0, 0};
        textureSystem().get_texture_info(level.handle, nullptr, 0, OIIO::ustring("resolution"),
                                         OIIO::TypeDesc(OIIO::TypeDesc::INT, 2), size);
        return {size[0], size[1]};
    }

    Level& addLevel(double scale) {
        levels_.push_back(std::make_unique<Level>());
        levels_.back()->scale = scale;
        return *levels_.back();
    }

    // Makes the level's copy, once; false (and level.error) if it cannot be made or opened.
    // Nothing is thrown out of call_once: with libstdc++'s pthread_once, an exception leaves
    // the flag in progress, and the next call would wait for ever.
    static bool openLevel(Level& level, const std::filesystem::path& file) {
        std::call_once(level.made, [&] {
            try {
                const std::filesystem::path cached = mipmappedCopy(file, level.scale);
                level.handle = textureSystem().get_texture_handle(OIIO::ustring(cached.string()));
                if (!level.handle) level.error = file.string() + ": the texture system cannot open " + cached.string();
            } catch (const std::exception& e) {
                level.error = e.what();
            }
        });
        return level.handle != nullptr;
    }

    // openLevel, or throws engine::Error: while the texture is made.
    void openLevelOrThrow(Level& level) const {
        if (!openLevel(level, file_)) throw Error(level.error);
    }

    // The level a lookup reads (see the class comment). A level that cannot be made during a
    // render (a full disk) falls back to the coded size, with a warning.
    OIIO::TextureSystem::TextureHandle* handleFor(const TextureCoord& coord) const {
        const Level& coded = *levels_.front();
        if (levels_.size() == 1) return coded.handle;
        // Texels of the coded image across the footprint, along its narrower side.
        const float across = std::abs(coord.duvdx.x) + std::abs(coord.duvdy.x);
        const float down = std::abs(coord.duvdx.y) + std::abs(coord.duvdy.y);
        float texels = std::numeric_limits<float>::infinity();
        if (across > 0.0f) texels = across * float(resolution_.x);
        if (down > 0.0f) texels = std::min(texels, down * float(resolution_.y));
        if (!(texels < 1.0f) || !(texels > 0.0f)) return coded.handle;
        // A twentieth of an octave of slack: 256 texels over 512 pixels need scale 2, not 4.
        const int wanted = int(std::ceil(std::log2(1.0f / texels) - 0.05f));
        Level& level = *levels_[std::size_t(std::clamp(wanted, 0, int(levels_.size()) - 1))];
        if (openLevel(level, file_)) return level.handle;
        static std::once_flag warned;
        std::call_once(warned, [&] { std::fprintf(stderr, "warning: %s; using its coded size\n", level.error.c_str()); });
        return coded.handle;
    }

    void lookup(OIIO::TextureSystem::TextureHandle* handle, float s, float t, float dsdx, float dtdx, float dsdy,
                float dtdy, float* rgb) const {
        OIIO::TextureSystem& ts = textureSystem();
        OIIO::TextureOpt options;
        options.swrap = options.twrap = wrap_;
        // Bilinear within a MIP level (bicubic B-splines would blur texel values even for
        // a point lookup); the MIP levels and anisotropic probes come from the footprint.
        options.interpmode = OIIO::TextureOpt::InterpBilinear;
        ts.texture(handle, ts.get_perthread_info(), options, s, t, dsdx, dtdx, dsdy, dtdy, 3, rgb);
    }

    std::filesystem::path file_;
    OIIO::TextureOpt::Wrap wrap_;
    std::vector<std::unique_ptr<Level>> levels_;  // [0] made on construction
    glm::vec3 average_{0.0f};
    glm::ivec2 resolution_{0, 0};
};

}  // namespace

void registerBuiltinTextures(Registrar& registrar) {
    registrar.add<Texture>("constant", "one colour everywhere", [](const Properties& p, HostServices&) {
        if (!p.has("value")) throw p.error("value", "missing: a constant texture needs a \"value\" colour");
        return std::make_shared<ConstantTexture>(p.getColor("value", glm::vec3(0.0f)));
    });
    registrar.add<Texture>("checker", "checkerboard of two colours or textures in uv",
                           [](const Properties& p, HostServices& s) {
                               auto even = s.getTexture(p, "color0", glm::vec3(0.8f));
                               auto odd = s.getTexture(p, "color1", glm::vec3(0.2f));
                               const float scale = p.get<float>("scale", 8.0f, Range::positive());
                               return std::make_shared<CheckerTexture>(std::move(even), std::move(odd), scale);
                           });
    registrar.add<Texture>("image", "image file, MIP-mapped and filtered by OIIO's TextureSystem",
                           [](const Properties& p, HostServices&) {
        const std::filesystem::path file = p.getPath("file");
        const auto wrap = p.getEnum("wrap", "repeat", {"repeat", "clamp"}) == "clamp" ? OIIO::TextureOpt::WrapClamp
                                                                                    : OIIO::TextureOpt::WrapPeriodic;
        const bool anySize = decodesAtAnySize(file);
        const double decodeScale = p.getOptional<double>("decode_scale", Range::positive()).value_or(0.0);
        if (decodeScale > 0.0 && !anySize)
            throw p.error("decode_scale", file.string() + " is read at its stored size: only files that decode at any "
                                          "size (.fic) take a decode scale");
        try {
            return std::make_shared<ImageTexture>(file, wrap, decodeScale, anySize);
        } catch (const SceneError&) {
            throw;
        } catch (const DecodeScaleError& e) {
            throw p.error("decode_scale", e.what());
        } catch (const Error& e) {
            throw p.error("file", e.what());
        }
    });
}

}  // namespace engine

#include <engine/atomic_file.h>
#include <engine/error.h>
#include <engine/image.h>

#include "image/image_read.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <system_error>

namespace engine {

void checkImageSize(int width, int height) {
    if (width <= 0 || height <= 0)
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) + " must be positive");
    if (width > kMaxImageSide || height > kMaxImageSide ||
        std::int64_t(width) * height > kMaxImagePixels) {
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " exceeds the limit of " + std::to_string(kMaxImageSide) + " pixels per side and " +
                    std::to_string(kMaxImagePixels) + " pixels in all");
    }
}

void checkImageSize(int width, int height, int channels) {
    checkImageSize(width, height);
    if (channels < 1 || channels > kMaxImageChannels)
        throw Error("image of " + std::to_string(channels) + " channels: the limit is 1 to " + std::to_string(kMaxImageChannels));
    if (std::int64_t(width) * height * channels > kMaxImageValues)
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) + " with " + std::to_string(channels) +
                    " channels exceeds the limit of " + std::to_string(kMaxImageValues) + " values (pixels times channels)");
}

Image::Image(int w, int h, int c) : width(w), height(h), channels(c) {
    checkImageSize(w, h, c);
    pixels.assign(std::size_t(w) * h * c, 0.0f);
}

namespace {

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    return ext;
}

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff"; }

float linearToSrgb(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

bool isColourChannel(const std::string& name) { return name == "R" || name == "G" || name == "B"; }

}  // namespace

PixelFormat resolvedFormat(const std::filesystem::path& path, const WriteOptions& options) {
    const std::string ext = lowerExtension(path);
    PixelFormat format = options.format;
    if (format == PixelFormat::Auto) format = isFloatFormat(ext) ? PixelFormat::Half : PixelFormat::UInt8;
    const bool integer = format == PixelFormat::UInt8 || format == PixelFormat::UInt16;
    if (integer && (ext == ".exr" || ext == ".hdr"))
        throw Error(path.string() + ": " + ext + " files hold half or float pixels, not 8- or 16-bit");
    if (!integer && (ext == ".png" || ext == ".jpg" || ext == ".jpeg"))
        throw Error(path.string() + ": " + ext + " files hold 8- or 16-bit pixels, not half or float");
    if ((ext == ".jpg" || ext == ".jpeg") && format == PixelFormat::UInt16)
        throw Error(path.string() + ": JPEG files hold 8-bit pixels only");
    return format;
}

void checkImageOutput(const std::filesystem::path& path, const WriteOptions& options) {
    if (path.filename().empty()) throw Error(path.string() + ": not a file name");
    if (options.fullWidth > 0 && lowerExtension(path) != ".exr")
        throw Error(path.string() + ": only EXR files hold a tile's place in the picture (its data window)");
    resolvedFormat(path, options);
    std::filesystem::path folder = path.parent_path();
    if (folder.empty()) folder = ".";
    if (!std::filesystem::is_directory(folder)) throw Error(path.string() + ": folder " + folder.string() + " does not exist");
    if (!OIIO::ImageOutput::create(path.string()))
        throw Error(path.string() + ": no image writer for \"" + path.extension().string() + "\" files");
}

namespace {

// An image as a file of `path`'s type stores it: its header, and its pixels as floats for
// OIIO to convert (integer formats sRGB-encoded here, clamped to [0, 1]).
struct EncodedImage {
    OIIO::ImageSpec spec;
    std::vector<float> encoded;  // empty: the image's own pixels are written
    const float* data = nullptr;
};

EncodedImage encodeForFile(const std::filesystem::path& path, const Image& image, const WriteOptions& options) {
    const PixelFormat format = resolvedFormat(path, options);
    const bool integer = format == PixelFormat::UInt8 || format == PixelFormat::UInt16;

    OIIO::TypeDesc type = format == PixelFormat::UInt8    ? OIIO::TypeDesc::UINT8
                          : format == PixelFormat::UInt16 ? OIIO::TypeDesc::UINT16
                          : format == PixelFormat::Half   ? OIIO::TypeDesc::HALF
                                                          : OIIO::TypeDesc::FLOAT;
    EncodedImage result;
    OIIO::ImageSpec& spec = result.spec;
    spec = OIIO::ImageSpec(image.width, image.height, image.channels, type);
    if (!image.channelNames.empty()) spec.channelnames = image.channelNames;
    if (image.channels == 4) spec.alpha_channel = 3;
    const auto colour = [&](int c) {
        return image.channelNames.empty() ? (c < 3 && image.channels >= 3) : isColourChannel(image.channelNames[std::size_t(c)]);
    };
    bool anyColour = false;
    for (int c = 0; c < image.channels; ++c) anyColour = anyColour || colour(c);
    // Tagged sRGB only if some channel is encoded: a mask or a single grey channel is written
    // as it is, and says so, so that readImage() gives back what was written.
    const bool srgb = integer && options.srgb && anyColour;
    spec.attribute("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
    if (options.fullWidth > 0) {
        spec.x = options.originX, spec.y = options.originY;
        spec.full_x = spec.full_y = 0;
        spec.full_width = options.fullWidth, spec.full_height = options.fullHeight;
    }
    for (const auto& [name, value] : options.attributes) spec.attribute(name, value);

    // Integer files hold display values: encode colour channels with the sRGB curve ourselves,
    // so the result does not depend on OIIO's colour configuration.
    result.data = image.pixels.data();
    if (integer) {
        result.encoded = image.pixels;
        for (std::size_t i = 0; i < result.encoded.size(); ++i) {
            const int c = int(i % std::size_t(image.channels));
            float& v = result.encoded[i];
            v = srgb && colour(c) ? linearToSrgb(v) : std::clamp(v, 0.0f, 1.0f);
        }
        result.data = result.encoded.data();
    }
    return result;
}

}  // namespace

void writeImage(const std::filesystem::path& path, const Image& image, const WriteOptions& options) {
    checkImageOutput(path, options);
    const EncodedImage encoded = encodeForFile(path, image, options);
    writeAtomically(path, [&](const std::filesystem::path& temporary) {
        auto out = OIIO::ImageOutput::create(temporary.string());
        if (!out) throw Error(path.string() + ": no image writer for \"" + path.extension().string() + "\" (" + OIIO::geterror() + ")");
        if (!(out->open(temporary.string(), encoded.spec) && out->write_image(OIIO::TypeDesc::FLOAT, encoded.data) &&
              out->close()))
            throw Error(path.string() + ": cannot write image: " + out->geterror());
    });
}

namespace {

// Grey (and alpha) spread over R, G and B, for writers that take colour only (GIF).
Image asColour(Image image) {
    if (image.channels > 2) return image;
    Image colour(image.width, image.height, image.channels + 2);
    colour.channelNames = image.channels == 2 ? std::vector<std::string>{"R", "G", "B", "A"} : std::vector<std::string>{"R", "G", "B"};
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const float* from = image.at(x, y);
            float* to = colour.at(x, y);
            to[0] = to[1] = to[2] = from[0];
            if (image.channels == 2) to[3] = from[1];
        }
    return colour;
}

}  // namespace

void checkAnimationOutput(const std::filesystem::path& path, double framesPerSecond, const WriteOptions& options) {
    checkImageOutput(path, options);
    if (lowerExtension(path) != ".gif")
        throw Error(path.string() + ": animations are written as GIF files (.gif), not \"" + path.extension().string() + "\"");
    if (!(framesPerSecond > 0.0 && framesPerSecond <= kMaxAnimationFps))
        throw Error(path.string() + ": " + std::to_string(framesPerSecond) + " frames per second: a GIF holds between 0 and " +
                    std::to_string(int(kMaxAnimationFps)) + " (a frame lasts a whole number of hundredths of a second)");
}

void writeAnimation(const std::filesystem::path& path, int frames, double framesPerSecond,
                    const std::function<Image(int frame)>& render, const WriteOptions& options) {
    checkAnimationOutput(path, framesPerSecond, options);
    if (frames < 1) throw Error(path.string() + ": an animation needs at least one frame, not " + std::to_string(frames));
    writeAtomically(path, [&](const std::filesystem::path& temporary) {
        auto out = OIIO::ImageOutput::create(temporary.string());
        if (!out) throw Error(path.string() + ": no image writer for \"" + path.extension().string() + "\" (" + OIIO::geterror() + ")");
        int width = 0, height = 0;
        for (int frame = 0; frame < frames; ++frame) {
            const Image image = asColour(render(frame));
            if (frame == 0) width = image.width, height = image.height;
            if (image.width != width || image.height != height)
                throw Error(path.string() + ": frame " + std::to_string(frame) + " is " + std::to_string(image.width) + "x" +
                            std::to_string(image.height) + ", the first " + std::to_string(width) + "x" + std::to_string(height));
            EncodedImage encoded = encodeForFile(path, image, options);
            // OIIO's GIF writer gives every frame int(100 / fps) hundredths of a second.
            encoded.spec.attribute("FramesPerSecond", float(framesPerSecond));
            const bool opened = frame == 0 ? out->open(temporary.string(), encoded.spec)
                                           : out->open(temporary.string(), encoded.spec, OIIO::ImageOutput::AppendSubimage);
            if (!(opened && out->write_image(OIIO::TypeDesc::FLOAT, encoded.data)))
                throw Error(path.string() + ": cannot write frame " + std::to_string(frame) + ": " + out->geterror());
        }
        if (!out->close()) throw Error(path.string() + ": cannot write image: " + out->geterror());
    });
}

namespace {

// An image as stored, integer formats scaled to [0, 1], with what its file says of it.
struct StoredImage {
    Image image;
    bool integer = false;  // stored as integers
    std::string colorSpace;
    int alphaChannel = -1;
};

// Checks an opened image's header sizes (its pixels' with their channels and, for a tile, the
// whole picture's) against the limits, before anything is allocated; errors name `name`.
std::unique_ptr<OIIO::ImageInput> checkedSizes(std::unique_ptr<OIIO::ImageInput> in, const std::string& name) {
    const OIIO::ImageSpec& spec = in->spec();
    try {
        checkImageSize(spec.width, spec.height, spec.nchannels);
        checkImageSize(spec.full_width, spec.full_height);
    } catch (const Error& e) {
        throw Error(name + ": " + e.what());
    }
    return in;
}

// Opens an image file whose header sizes are within the limits; errors name the file.
// `config` goes to the reader's open (OIIO's open-time configuration hints).
std::unique_ptr<OIIO::ImageInput> openImage(const std::filesystem::path& path, const OIIO::ImageSpec* config = nullptr) {
    std::error_code error;  // a name the system refuses (too long) is not found either
    if (!std::filesystem::exists(path, error)) throw Error(path.string() + ": file not found");
    auto in = OIIO::ImageInput::open(path.string(), config);
    if (!in) throw Error(path.string() + ": cannot read image: " + OIIO::geterror());
    return checkedSizes(std::move(in), path.string());
}

// Every channel of an opened image as floats (integer formats scaled to [0, 1]).
Image readPixels(OIIO::ImageInput& in, const std::string& name) {
    const OIIO::ImageSpec& spec = in.spec();
    Image image(spec.width, spec.height, spec.nchannels);
    image.channelNames = spec.channelnames;
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw Error(name + ": cannot read image: " + in.geterror());
    return image;
}

// The pixels of an opened image and what its header says of them.
StoredImage readStored(OIIO::ImageInput& in, const std::string& name) {
    const OIIO::ImageSpec& spec = in.spec();
    StoredImage stored;
    stored.image = readPixels(in, name);
    stored.integer = !spec.format.is_floating_point();
    stored.colorSpace = spec.get_string_attribute("oiio:ColorSpace", stored.integer ? "sRGB" : "Linear");
    stored.alphaChannel = spec.alpha_channel;
    return stored;
}

StoredImage readStored(const std::filesystem::path& path, const OIIO::ImageSpec* config = nullptr) {
    return readStored(*openImage(path, config), path.string());
}

// Colour channels of integer files that are not declared linear are sRGB-encoded: decoded here.
Image toLinear(StoredImage stored) {
    Image& image = stored.image;
    if (stored.integer && stored.colorSpace != "Linear") {
        for (std::size_t i = 0; i < image.pixels.size(); ++i) {
            const int c = int(i % std::size_t(image.channels));
            if (c == stored.alphaChannel || c >= 3) continue;
            float& v = image.pixels[i];
            v = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
        }
    }
    return std::move(stored.image);
}

}  // namespace

Image readImage(const std::filesystem::path& path) { return readImage(path, OIIO::ImageSpec()); }

Image readImage(const std::filesystem::path& path, const OIIO::ImageSpec& config) { return toLinear(readStored(path, &config)); }

Image readImageFromMemory(std::span<const unsigned char> encoded, const std::string& format, const std::string& name) {
    OIIO::Filesystem::IOMemReader reader(encoded.data(), encoded.size());
    // The reader is chosen by the extension of the name it is given; the bytes come from `reader`.
    auto in = OIIO::ImageInput::open("memory." + format, nullptr, &reader);
    if (!in) throw Error(name + ": cannot decode the " + format + " image: " + OIIO::geterror());
    return toLinear(readStored(*checkedSizes(std::move(in), name), name));
}

Image readDataImage(const std::filesystem::path& path) { return std::move(readStored(path).image); }

ImageTile readImageTile(const std::filesystem::path& path, const std::vector<std::string>& attributeNames) {
    const std::unique_ptr<OIIO::ImageInput> in = openImage(path);
    const OIIO::ImageSpec& spec = in->spec();
    ImageTile tile;
    tile.window = {spec.x - spec.full_x, spec.y - spec.full_y, spec.width, spec.height};
    tile.fullWidth = spec.full_width, tile.fullHeight = spec.full_height;
    tile.image = readPixels(*in, path.string());
    for (const std::string& name : attributeNames) tile.attributes.emplace_back(name, spec.get_string_attribute(name));
    return tile;
}

namespace {

void checkComparable(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        throw Error("cannot compare a " + std::to_string(a.width) + "x" + std::to_string(a.height) + "x" +
                    std::to_string(a.channels) + " image with a " + std::to_string(b.width) + "x" +
                    std::to_string(b.height) + "x" + std::to_string(b.channels) + " image");
}

OIIO::ImageBuf wrap(const Image& image) {
    const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    return OIIO::ImageBuf(spec, const_cast<float*>(image.pixels.data()));
}

}  // namespace

ImageComparison compareImages(const Image& actual, const Image& reference, float failThreshold) {
    checkComparable(actual, reference);
    const OIIO::ImageBuf a = wrap(actual), b = wrap(reference);
    // CompareResults::error is also set when pixels fail; sizes and channels were checked above.
    const auto result = OIIO::ImageBufAlgo::compare(a, b, failThreshold, failThreshold);
    ImageComparison comparison;
    comparison.failingPixels = std::size_t(result.nfail);
    comparison.pixels = std::size_t(actual.width) * std::size_t(actual.height);
    comparison.maxError = result.maxerror;
    comparison.meanError = result.meanerror;
    return comparison;
}

Image differenceImage(const Image& actual, const Image& reference, float scale) {
    checkComparable(actual, reference);
    Image difference(actual.width, actual.height, actual.channels);
    difference.channelNames = actual.channelNames;
    for (std::size_t i = 0; i < difference.pixels.size(); ++i)
        difference.pixels[i] = std::abs(actual.pixels[i] - reference.pixels[i]) * scale;
    return difference;
}

}  // namespace engine

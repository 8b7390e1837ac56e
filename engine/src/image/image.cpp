#include <engine/atomic_file.h>
#include <engine/error.h>
#include <engine/image.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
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

void writeImage(const std::filesystem::path& path, const Image& image, const WriteOptions& options) {
    checkImageOutput(path, options);
    const std::string ext = lowerExtension(path);
    const PixelFormat format = resolvedFormat(path, options);
    const bool integer = format == PixelFormat::UInt8 || format == PixelFormat::UInt16;

    OIIO::TypeDesc type = format == PixelFormat::UInt8    ? OIIO::TypeDesc::UINT8
                          : format == PixelFormat::UInt16 ? OIIO::TypeDesc::UINT16
                          : format == PixelFormat::Half   ? OIIO::TypeDesc::HALF
                                                          : OIIO::TypeDesc::FLOAT;
    OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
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
    std::vector<float> encoded;
    const float* data = image.pixels.data();
    if (integer) {
        encoded = image.pixels;
        for (std::size_t i = 0; i < encoded.size(); ++i) {
            const int c = int(i % std::size_t(image.channels));
            encoded[i] = srgb && colour(c) ? linearToSrgb(encoded[i]) : std::clamp(encoded[i], 0.0f, 1.0f);
        }
        data = encoded.data();
    }

    writeAtomically(path, [&](const std::filesystem::path& temporary) {
        auto out = OIIO::ImageOutput::create(temporary.string());
        if (!out) throw Error(path.string() + ": no image writer for \"" + ext + "\" (" + OIIO::geterror() + ")");
        if (!(out->open(temporary.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, data) && out->close()))
            throw Error(path.string() + ": cannot write image: " + out->geterror());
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

// Opens an image file whose header sizes (its pixels' with their channels and, for a tile, the
// whole picture's) are within the limits, checked before anything is allocated; errors name
// the file.
std::unique_ptr<OIIO::ImageInput> openImage(const std::filesystem::path& path) {
    std::error_code error;  // a name the system refuses (too long) is not found either
    if (!std::filesystem::exists(path, error)) throw Error(path.string() + ": file not found");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw Error(path.string() + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    try {
        checkImageSize(spec.width, spec.height, spec.nchannels);
        checkImageSize(spec.full_width, spec.full_height);
    } catch (const Error& e) {
        throw Error(path.string() + ": " + e.what());
    }
    return in;
}

// Every channel of an opened image as floats (integer formats scaled to [0, 1]).
Image readPixels(OIIO::ImageInput& in, const std::filesystem::path& path) {
    const OIIO::ImageSpec& spec = in.spec();
    Image image(spec.width, spec.height, spec.nchannels);
    image.channelNames = spec.channelnames;
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw Error(path.string() + ": cannot read image: " + in.geterror());
    return image;
}

StoredImage readStored(const std::filesystem::path& path) {
    const std::unique_ptr<OIIO::ImageInput> in = openImage(path);
    const OIIO::ImageSpec& spec = in->spec();
    StoredImage stored;
    stored.image = readPixels(*in, path);
    stored.integer = !spec.format.is_floating_point();
    stored.colorSpace = spec.get_string_attribute("oiio:ColorSpace", stored.integer ? "sRGB" : "Linear");
    stored.alphaChannel = spec.alpha_channel;
    return stored;
}

}  // namespace

Image readImage(const std::filesystem::path& path) {
    StoredImage stored = readStored(path);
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

Image readDataImage(const std::filesystem::path& path) { return std::move(readStored(path).image); }

ImageTile readImageTile(const std::filesystem::path& path, const std::vector<std::string>& attributeNames) {
    const std::unique_ptr<OIIO::ImageInput> in = openImage(path);
    const OIIO::ImageSpec& spec = in->spec();
    ImageTile tile;
    tile.window = {spec.x - spec.full_x, spec.y - spec.full_y, spec.width, spec.height};
    tile.fullWidth = spec.full_width, tile.fullHeight = spec.full_height;
    tile.image = readPixels(*in, path);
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

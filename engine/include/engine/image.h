#pragma once

// Float RGBA images, and all image files in and out through OpenImageIO.

#include <engine/api.h>
#include <engine/math.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace engine {

// Largest image the engine allocates (per side and in pixels), checked before allocating.
inline constexpr int kMaxImageSide = 16384;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t(8192) * 8192;
// Most channels an image may have, and most values (pixels times channels) in all: four
// channels at the pixel limit, 1 GiB of floats.
inline constexpr int kMaxImageChannels = 64;
inline constexpr std::int64_t kMaxImageValues = kMaxImagePixels * 4;
// Throws engine::Error naming the limit if width x height is not allowed.
ENGINE_API void checkImageSize(int width, int height);
// The same, and channels in 1..kMaxImageChannels with width x height x channels at most
// kMaxImageValues.
ENGINE_API void checkImageSize(int width, int height, int channels);

// A rectangle of pixels, (x, y) its top-left corner, y down.
struct PixelRect {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;

    bool empty() const { return width <= 0 || height <= 0; }
    bool operator==(const PixelRect&) const = default;
};

// A linear-light image with `channels` floats per pixel, rows top to bottom.
struct ENGINE_API Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<float> pixels;
    std::vector<std::string> channelNames;  // e.g. R, G, B, A; Z; N.x, N.y, N.z

    Image() = default;
    Image(int width, int height, int channels);
    float* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * channels]; }
    const float* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * channels]; }
};

enum class PixelFormat { Auto, UInt8, UInt16, Half, Float };

struct WriteOptions {
    // Auto: 8-bit for PNG/JPEG, half for EXR. Integer formats are sRGB-encoded (colour
    // channels only), float formats stay linear.
    PixelFormat format = PixelFormat::Auto;
    bool srgb = true;  // false: write integer formats without the sRGB curve (masks, ids)
    // Where the image lies in a larger picture (a tile of a render farm, render --tile): the
    // EXR data window at (originX, originY) inside a display window of fullWidth x
    // fullHeight. Only EXR files hold it. fullWidth 0: the image is the whole picture.
    int originX = 0;
    int originY = 0;
    int fullWidth = 0;
    int fullHeight = 0;
    // Extra string attributes stored in the file's header (EXR), e.g. what a tile was rendered from.
    std::vector<std::pair<std::string, std::string>> attributes;
};

// Throws engine::Error if writeImage(path, ..., options) could not succeed because of the
// path: no writer for the extension, a pixel format the file type cannot hold, or a missing
// folder. Lets a renderer refuse a bad output name before spending minutes on the image.
ENGINE_API void checkImageOutput(const std::filesystem::path& path, const WriteOptions& options = {});
// Writes through a temporary file in the same folder and renames it into place, so a
// crash or Ctrl-C never leaves a half-written image. Throws engine::Error on failure.
ENGINE_API void writeImage(const std::filesystem::path& path, const Image& image, const WriteOptions& options = {});
// Animations: the frames of an animated image file, each shown 1 / fps seconds.
// A GIF stores a frame's time in whole hundredths of a second, int(100 / fps): at most
// 100 frames per second, and 24 plays at 25.
inline constexpr double kMaxAnimationFps = 100.0;
// Throws engine::Error if writeAnimation(path, ..., fps, ..., options) could not succeed
// because of the path or the frame rate: not a .gif name, fps not in (0, kMaxAnimationFps],
// or any reason of checkImageOutput.
ENGINE_API void checkAnimationOutput(const std::filesystem::path& path, double framesPerSecond, const WriteOptions& options = {});
// Writes render(0) ... render(frames - 1), all of one size, as the subimages of one animated
// GIF, 8-bit and encoded as writeImage encodes them (GIF quantises each frame to a palette
// of 256 colours, with dithering). Atomically, as writeImage: the file appears complete or
// not at all, also if render throws. Throws engine::Error.
ENGINE_API void writeAnimation(const std::filesystem::path& path, int frames, double framesPerSecond,
                               const std::function<Image(int frame)>& render, const WriteOptions& options = {});

// One tile of a larger picture as stored in an EXR file: its pixels (as floats), where they
// lie, and the header's string attributes.
struct ImageTile {
    Image image;
    PixelRect window;   // the data window, in the display window's pixels
    int fullWidth = 0;  // the display window
    int fullHeight = 0;
    std::vector<std::pair<std::string, std::string>> attributes;  // those named in the read call
};
ENGINE_API ImageTile readImageTile(const std::filesystem::path& path, const std::vector<std::string>& attributeNames = {});

// Reads any format OIIO knows, converted to linear float (8/16-bit sRGB files are decoded).
ENGINE_API Image readImage(const std::filesystem::path& path);
// Decodes an image file held in memory (an image embedded in another file: a glTF buffer view
// or data URI) as readImage(path) decodes a file: to linear float, 8/16-bit sRGB decoded, the
// header's size checked against the limits above before the pixels are allocated. `format` is
// the extension of the file type ("png", "jpg", "jpeg", "exr", ...): it picks the reader. `name`
// says in error messages where the bytes came from ("Fox.glb: image 0"). Throws engine::Error.
ENGINE_API Image readImageFromMemory(std::span<const unsigned char> encoded, const std::string& format, const std::string& name);
// Reads an image that holds data rather than colour (height maps, masks): the values as
// stored, integer formats scaled to [0, 1], whatever colour space the file claims.
ENGINE_API Image readDataImage(const std::filesystem::path& path);

// The result of comparing two images pixel by pixel, as `idiff -fail T -failpercent P` does.
struct ImageComparison {
    std::size_t failingPixels = 0;  // pixels where some channel differs by more than the threshold
    std::size_t pixels = 0;
    double maxError = 0.0;
    double meanError = 0.0;
    double failingFraction() const { return pixels ? double(failingPixels) / double(pixels) : 0.0; }
};
// Compares through OIIO's ImageBufAlgo::compare. Throws engine::Error if sizes or channel
// counts differ.
ENGINE_API ImageComparison compareImages(const Image& actual, const Image& reference, float failThreshold);
// |actual - reference| * scale per channel, for looking at where two images differ.
ENGINE_API Image differenceImage(const Image& actual, const Image& reference, float scale = 1.0f);

}  // namespace engine

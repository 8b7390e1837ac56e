// The OpenImageIO plugin fic.imageio.so (docs/fic.md, "OpenImageIO plugin"): .fic files read
// through OIIO as the fic decoder decodes them, at a requested size, broken files as OIIO
// errors, the OIIO tools reading them, and .fic image textures in scenes, decoded at the
// resolution the render needs.
//
// The OIIO-level tests name the plugin's folder in ImageInput::create's own search path and
// leave OIIO's global plugin_searchpath alone: that one is the engine's to set
// (PluginHost::loadSearchPath), which the scene test checks.

#include "fic_test_support.h"

#include <fic/decoder.h>
#include <fic/file_format.h>

#include <process_support.h>
#include <render_support.h>

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// .fic files of a grey and a colour test image, written once per process.
fs::path ficFile(bool colour) {
    const fs::path path = fic_test::outputFolder() / (colour ? "imageio_colour.fic" : "imageio_grey.fic");
    if (!fs::exists(path)) {
        const engine::Image source = colour ? fic_test::colourImage("camera_256.png") : fic_test::loadImage("camera_256.png");
        fic::writeFile(path, fic_test::encodeWithTolerance(source, 10.0).bytes);
    }
    return path;
}

std::unique_ptr<OIIO::ImageInput> openThroughPlugin(const fs::path& path, const OIIO::ImageSpec& config = {}) {
    return OIIO::ImageInput::create(path.string(), true, &config, nullptr, FIC_IMAGEIO_DIR);
}

// The decoder's output as an 8-bit file holds it.
std::vector<std::uint8_t> decodedBytes(const fs::path& path, const fic::DecodeOptions& options = {}) {
    const engine::Image image = fic::decode(fic::readFile(path), options).image;
    std::vector<std::uint8_t> bytes;
    for (float v : image.pixels) bytes.push_back(std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)));
    return bytes;
}

void expectReadsAsDecoded(bool colour, int channels) {
    const fs::path path = ficFile(colour);
    auto in = openThroughPlugin(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    const fic::EncodedImage encoded = fic::readFile(path);
    EXPECT_STREQ(in->format_name(), "fic");
    EXPECT_EQ(in->spec().width, encoded.width);
    EXPECT_EQ(in->spec().height, encoded.height);
    EXPECT_EQ(in->spec().nchannels, channels);
    std::vector<std::uint8_t> pixels(std::size_t(in->spec().image_pixels()) * std::size_t(channels));
    ASSERT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, pixels.data())) << in->geterror();
    EXPECT_EQ(pixels, decodedBytes(path));
}

fs::path brokenCopy(const fs::path& path, const std::string& name, std::vector<std::uint8_t> (*damage)(std::vector<std::uint8_t>)) {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const fs::path broken = fic_test::outputFolder() / name;
    std::ofstream out(broken, std::ios::binary);
    bytes = damage(std::move(bytes));
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return broken;
}

std::string openError(const fs::path& path, const OIIO::ImageSpec& config = {}) {
    auto in = openThroughPlugin(path, config);
    EXPECT_FALSE(in) << path << " opened";
    return OIIO::geterror();
}

}  // namespace

TEST(FicImageIO, GreyFileReadsAsTheDecoderDecodesIt) { expectReadsAsDecoded(false, 1); }

TEST(FicImageIO, ColourFileReadsAsTheDecoderDecodesIt) { expectReadsAsDecoded(true, 3); }

TEST(FicImageIO, WidthAndScaleHintsChooseTheDecodedSize) {
    const fs::path path = ficFile(false);
    OIIO::ImageSpec config;
    config.attribute("fic:width", 64);
    auto narrow = openThroughPlugin(path, config);
    ASSERT_TRUE(narrow) << OIIO::geterror();
    EXPECT_EQ(narrow->spec().width, 64);
    EXPECT_EQ(narrow->spec().height, 64);
    std::vector<std::uint8_t> pixels(64 * 64);
    ASSERT_TRUE(narrow->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, pixels.data()));
    fic::DecodeOptions options;
    options.width = 64;
    EXPECT_EQ(pixels, decodedBytes(path, options));

    OIIO::ImageSpec scaled;
    scaled.attribute("fic:scale", 0.5f);
    auto half = openThroughPlugin(path, scaled);
    ASSERT_TRUE(half) << OIIO::geterror();
    EXPECT_EQ(half->spec().width, 128);

    OIIO::ImageSpec negative;
    negative.attribute("fic:width", -3);
    EXPECT_NE(openError(path, negative).find("fic:width"), std::string::npos);
}

TEST(FicImageIO, TruncatedFileIsAnError) {
    const fs::path broken = brokenCopy(ficFile(false), "imageio_truncated.fic", [](std::vector<std::uint8_t> bytes) {
        bytes.resize(bytes.size() / 2);
        return bytes;
    });
    EXPECT_NE(openError(broken).find("truncated"), std::string::npos);
}

TEST(FicImageIO, CorruptFileIsAnError) {
    const fs::path broken = brokenCopy(ficFile(false), "imageio_corrupt.fic", [](std::vector<std::uint8_t> bytes) {
        bytes[fic::kHeaderBytes + 10] ^= 0x5a;
        return bytes;
    });
    const std::string error = openError(broken);
    EXPECT_NE(error.find("imageio_corrupt.fic"), std::string::npos) << error;
}

TEST(FicImageIO, SceneImageTextureMayBeAFicFile) {
    // A fresh copy: the engine's texture cache keys its converted copies by path, size and
    // modification time, and a cache hit would not read the .fic file at all.
    const fs::path fic = fic_test::outputFolder() / "imageio_texture.fic";
    fs::copy_file(ficFile(true), fic, fs::copy_options::overwrite_existing);
    // The same pixels as a PNG: the two renders must agree exactly.
    engine::Image decoded = fic::decode(fic::readFile(fic)).image;
    const fs::path png = fic_test::outputFolder() / "imageio_colour.png";
    // As the plugin reports them: the decoded (display) values as they are, tagged sRGB.
    engine::WriteOptions asDecoded;
    asDecoded.srgb = false;
    asDecoded.attributes = {{"oiio:ColorSpace", "sRGB"}};
    engine::writeImage(png, decoded, asDecoded);
    const auto render = [](const fs::path& texture, const std::string& name) {
        const auto scene = engine_test::loadSceneText(R"({
          "version": 1,
          "render": {"width": 12, "height": 12, "spp": 1, "max_depth": 1, "integrator": "path"},
          "textures": {"photo": {"type": "image", "file": ")" + texture.string() + R"("}},
          "materials": {"photo": {"type": "diffuse", "albedo": "photo"}},
          "geometries": {"card": {"type": "quad", "size": [2, 2]}},
          "cameras": [{"name": "main", "type": "perspective", "from": [0, 0, 3], "to": [0, 0, 0], "fov": 30}],
          "environment": {"type": "constant", "radiance": [1, 1, 1]},
          "nodes": [{"name": "card", "geometry": "card", "material": "photo"}]
        })", name);
        return engine_test::renderScene(*scene, scene->settings, {}, false, 1).color;
    };
    const engine::Image fromFic = render(fic, "fic_texture");
    // Loading the scene's plugins gave OIIO the plugin folder: the fic texture was read
    // through it, not through a search path a test set.
    const std::string searchPath(OIIO::get_string_attribute("plugin_searchpath"));
    EXPECT_NE(searchPath.find((fs::path(ENGINE_PLUGIN_DIR) / "imageio").string()), std::string::npos) << searchPath;
    const engine::Image fromPng = render(png, "png_texture");
    EXPECT_GT(engine_test::channelMean(fromFic, 0), 0.05);
    EXPECT_EQ(fromFic.pixels, fromPng.pixels);
}

namespace {

// A scene showing `texture` (an image texture object's JSON) emissive on a 2x2 quad that
// fills a square image of `side` pixels (a 30-degree camera at 1 / tan(15 degrees)), 16 box
// samples per pixel.
std::string quadScene(const std::string& texture, int side) {
    return R"({"version": 1,
      "render": {"width": )" + std::to_string(side) + R"(, "height": )" + std::to_string(side) +
           R"(, "spp": 16, "integrator": "whitted", "filter": "box", "filter_radius": 0.5},
      "textures": {"photo": )" + texture + R"(},
      "materials": {"photo": {"type": "emissive", "radiance": "photo"}},
      "geometries": {"card": {"type": "quad", "size": [2, 2]}},
      "cameras": [{"name": "main", "type": "perspective", "from": [0, 0, 3.7320508], "to": [0, 0, 0], "fov": 30}],
      "nodes": [{"name": "card", "geometry": "card", "material": "photo"}]})";
}

// PSNR of a render (linear) against an 8-bit grey original, in 8-bit display levels.
double renderPsnr(const engine::Image& render, const engine::Image& original) {
    double squared = 0.0;
    for (int y = 0; y < original.height; ++y)
        for (int x = 0; x < original.width; ++x) {
            const float linear = std::clamp(render.at(x, y)[0], 0.0f, 1.0f);
            const double display = linear <= 0.0031308f ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
            const double d = 255.0 * (display - original.at(x, y)[0]);
            squared += d * d;
        }
    return 10.0 * std::log10(255.0 * 255.0 / (squared / double(original.width * original.height)));
}

std::string sceneError(const std::string& text, const std::string& name) {
    try {
        engine_test::loadSceneText(text, name);
    } catch (const engine::SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << name << " loaded";
    return {};
}

}  // namespace

// camera_256 coded as .fic, on a quad that fills 512x512 pixels: the texture's footprint asks
// for twice the coded size, which the automatic decode gives (the same image as decode_scale 2),
// and that is closer to the real camera_512 than the coded size magnified by the texture
// lookups (decode_scale 1), as the fractal zoom is (FicDecoder.TwiceSizeDecodeAgainstBilinearMagnification).
// Seen smaller, the coded size is read; and the render is the same for any number of threads.
TEST(FicTexture, DecodesAtTheResolutionTheRenderNeeds) {
    const fs::path fic = fic_test::outputFolder() / "texture_zoom.fic";
    fic::writeFile(fic, fic_test::encodeWithTolerance(fic_test::loadImage("camera_256.png"), 4.0).bytes);
    // A fresh modification time: the texture cache must decode this file, not find an old copy.
    fs::last_write_time(fic, fs::file_time_type::clock::now());
    const auto renderFile = [&](const fs::path& texture, const std::string& keys, const std::string& name, int side, int threads) {
        const std::string object = "{\"type\": \"image\", \"file\": \"" + texture.string() + "\"" + keys + "}";
        const auto scene = engine_test::loadSceneText(quadScene(object, side), name);
        return engine_test::renderScene(*scene, scene->settings, {}, false, threads).color;
    };
    const auto render = [&](const std::string& keys, const std::string& name) { return renderFile(fic, keys, name, 512, 0); };
    const engine::Image automatic = render("", "fic_zoom_auto");
    const engine::Image twice = render(", \"decode_scale\": 2", "fic_zoom_2");
    const engine::Image coded = render(", \"decode_scale\": 1", "fic_zoom_1");
    EXPECT_EQ(automatic.pixels, twice.pixels);
    const engine::Image original = fic_test::loadImage("camera_512.png");
    const double zoomed = renderPsnr(automatic, original), magnified = renderPsnr(coded, original);
    std::cout << "camera_256.fic on 512x512 pixels against camera_512: decoded at 2x " << zoomed << " dB, at the coded size "
              << magnified << " dB\n";
    EXPECT_GT(zoomed, magnified + 0.2);
    // Seen at 256 pixels the coded size is enough, and the automatic texture reads it.
    EXPECT_EQ(renderFile(fic, "", "fic_small_auto", 256, 0).pixels, renderFile(fic, ", \"decode_scale\": 1", "fic_small_1", 256, 0).pixels);
    // A fresh file, its 2x copy made during a render on one thread: the same image as on all.
    const fs::path fresh = fic_test::outputFolder() / "texture_zoom_one_thread.fic";
    fs::copy_file(fic, fresh, fs::copy_options::overwrite_existing);
    fs::last_write_time(fresh, fs::file_time_type::clock::now());
    EXPECT_EQ(renderFile(fresh, "", "fic_zoom_one_thread", 512, 1).pixels, automatic.pixels);
}

TEST(FicTexture, DecodeScaleErrorsNameTheFileLineAndKey) {
    const fs::path fic = ficFile(false);
    const std::string png = (fs::path(FIC_TEST_IMAGES) / "camera_256.png").string();
    const auto texture = [](const std::string& path, const std::string& scale) {
        return "{\"type\": \"image\", \"file\": \"" + path + "\",\n \"decode_scale\": " + scale + "}";
    };
    const std::string tooLarge = sceneError(quadScene(texture(fic.string(), "100"), 8), "fic_scale_too_large");
    EXPECT_NE(tooLarge.find("fic_scale_too_large.json:4:"), std::string::npos) << tooLarge;
    EXPECT_NE(tooLarge.find("textures.photo.decode_scale: "), std::string::npos) << tooLarge;
    EXPECT_NE(tooLarge.find("25600x25600, beyond the limit of 16384 pixels per side"), std::string::npos) << tooLarge;
    const std::string notFic = sceneError(quadScene(texture(png, "2"), 8), "fic_scale_png");
    EXPECT_NE(notFic.find("fic_scale_png.json:4:"), std::string::npos) << notFic;
    EXPECT_NE(notFic.find("textures.photo.decode_scale: "), std::string::npos) << notFic;
    EXPECT_NE(notFic.find("only files that decode at any size (.fic)"), std::string::npos) << notFic;
    const std::string negative = sceneError(quadScene(texture(fic.string(), "-2"), 8), "fic_scale_negative");
    EXPECT_NE(negative.find("textures.photo.decode_scale: "), std::string::npos) << negative;
}

// OpenImageIO's own tools read .fic files through the plugin, at the coded size or the size
// -iconfig asks for.
TEST(FicImageIO, OiioToolsReadFicFiles) {
    const fs::path fic = ficFile(true);
    const fs::path png = fic_test::outputFolder() / "oiiotool_512.png";
    fs::remove(png);
    std::string env = "OIIO_LIBRARY_PATH=" + std::string(FIC_IMAGEIO_DIR) + " ";
    // A sanitized build's plugin needs the ASan runtime first in the tools' libraries; the
    // tools' own leaks at exit are not the plugin's.
    if (!std::string(FIC_TOOL_PRELOAD).empty()) env += "LD_PRELOAD=" + std::string(FIC_TOOL_PRELOAD) + " ASAN_OPTIONS=detect_leaks=0 ";
    const auto runs = engine_test::runTogether("env", {env + "iinfo -v " + fic.string(),
                                                      env + "oiiotool -iconfig fic:width 512 " + fic.string() + " -o " + png.string()});
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].status, 0) << runs[0].output;
    EXPECT_NE(runs[0].output.find("256 x  256, 3 channel, uint8 fic"), std::string::npos) << runs[0].output;
    EXPECT_NE(runs[0].output.find("fic:iterations"), std::string::npos) << runs[0].output;
    EXPECT_EQ(runs[1].status, 0) << runs[1].output;
    const engine::Image read = engine::readDataImage(png);
    EXPECT_EQ(read.width, 512);
    EXPECT_EQ(read.height, 512);
}

// The OpenImageIO plugin fic.imageio.so (docs/fic.md, "OpenImageIO plugin"): .fic files read
// through OIIO as the fic decoder decodes them, at a requested size, broken files as OIIO
// errors, and .fic image textures in scenes.
//
// The OIIO-level tests name the plugin's folder in ImageInput::create's own search path and
// leave OIIO's global plugin_searchpath alone: that one is the engine's to set
// (PluginHost::loadSearchPath), which the scene test checks.

#include "fic_test_support.h"

#include <fic/decoder.h>
#include <fic/file_format.h>

#include <render_support.h>

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cmath>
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

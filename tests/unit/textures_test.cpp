// Built-in textures: constant, checker (point and filtered lookups) and image (orientation,
// bilinear filtering, wrap modes, colour decoding, bad files).

#include "shading_test_support.h"

#include <engine/image.h>
#include <engine/texture.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>

using namespace engine;
using engine::test::blankImage;
using engine::test::make;
using engine::test::sceneErrorOf;
using engine::test::TempDir;

namespace {

TextureCoord at(float u, float v) {
    TextureCoord c;
    c.uv = {u, v};
    return c;
}

void expectNear(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.r, b.r, tolerance);
    EXPECT_NEAR(a.g, b.g, tolerance);
    EXPECT_NEAR(a.b, b.b, tolerance);
}

// 2 x 2 pixels, rows top to bottom: red, green / blue, white.
void writeQuadImage(const std::filesystem::path& path, PixelFormat format = PixelFormat::Float) {
    Image image = blankImage(2, 2, 3);
    const glm::vec3 colours[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    for (int i = 0; i < 4; ++i) {
        float* p = image.at(i % 2, i / 2);
        p[0] = colours[i].r, p[1] = colours[i].g, p[2] = colours[i].b;
    }
    writeImage(path, image, {format});
}

}  // namespace

TEST(ConstantTexture, ValueEverywhere) {
    const auto t = make<Texture>(R"({"type": "constant", "value": [0.1, 0.2, 0.3]})");
    EXPECT_EQ(t->eval(at(0.7f, -3.0f)), glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(t->average(), glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(make<Texture>(R"({"type": "constant", "value": 0.5})")->eval(at(0, 0)), glm::vec3(0.5f));
    EXPECT_CONTAINS(sceneErrorOf([] { make<Texture>(R"({"type": "constant"})"); }), "value");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Texture>(R"({"type": "constant", "value": -1})"); }), "value");
}

TEST(CheckerTexture, AlternatesPerCheck) {
    const auto t = make<Texture>(R"({"type": "checker", "color0": [1, 0, 0], "color1": [0, 0, 1], "scale": 4})");
    const glm::vec3 red(1, 0, 0), blue(0, 0, 1);
    EXPECT_EQ(t->eval(at(0.1f, 0.1f)), red);    // check (0, 0)
    EXPECT_EQ(t->eval(at(0.3f, 0.1f)), blue);   // (1, 0)
    EXPECT_EQ(t->eval(at(0.3f, 0.3f)), red);    // (1, 1)
    EXPECT_EQ(t->eval(at(0.1f, 0.6f)), red);    // (0, 2)
    EXPECT_EQ(t->eval(at(-0.1f, 0.1f)), blue);  // (-1, 0): continues past the unit square
    EXPECT_EQ(t->eval(at(1.1f, 0.1f)), red);    // (4, 0)
    expectNear(t->average(), glm::vec3(0.5f, 0.0f, 0.5f));
}

TEST(CheckerTexture, DefaultScaleIsEightChecksPerUnit) {
    const auto t = make<Texture>(R"({"type": "checker", "color0": 1, "color1": 0})");
    EXPECT_EQ(t->eval(at(0.06f, 0.06f)), glm::vec3(1.0f));
    EXPECT_EQ(t->eval(at(0.19f, 0.06f)), glm::vec3(0.0f));
}

TEST(CheckerTexture, WideFootprintsFilterTowardsTheMean) {
    const auto t = make<Texture>(R"({"type": "checker", "color0": 1, "color1": 0, "scale": 4})");
    TextureCoord c = at(0.1f, 0.1f);
    c.duvdx = {2.0f, 0.0f};  // the pixel covers many checks
    c.duvdy = {0.0f, 2.0f};
    expectNear(t->eval(c), glm::vec3(0.5f));
    // Half a check wide in u, centred on a border between a white and a black check: grey.
    c = at(0.25f, 0.1f);
    c.duvdx = {0.0625f, 0.0f};
    expectNear(t->eval(c), glm::vec3(0.5f), 1e-4f);
    // A footprint inside one check gives that check's colour exactly.
    c = at(0.125f, 0.125f);
    c.duvdx = {0.05f, 0.0f};
    c.duvdy = {0.0f, 0.05f};
    EXPECT_EQ(t->eval(c), glm::vec3(1.0f));
}

TEST(CheckerTexture, NestedTextures) {
    const auto t = make<Texture>(
        R"({"type": "checker", "scale": 1, "color0": {"type": "checker", "scale": 4, "color0": 1, "color1": 0.5},
            "color1": 0})");
    EXPECT_EQ(t->eval(at(0.1f, 0.1f)), glm::vec3(1.0f));
    EXPECT_EQ(t->eval(at(0.3f, 0.1f)), glm::vec3(0.5f));
    EXPECT_EQ(t->eval(at(1.3f, 0.1f)), glm::vec3(0.0f));
}

TEST(ImageTexture, VZeroIsTheBottomRow) {
    TempDir dir;
    writeQuadImage(dir.path() / "quad.exr");
    const auto t = make<Texture>(R"({"type": "image", "file": "quad.exr"})", dir.path());
    // Texel centres at u, v in {0.25, 0.75}.
    expectNear(t->eval(at(0.25f, 0.75f)), {1, 0, 0});  // top-left
    expectNear(t->eval(at(0.75f, 0.75f)), {0, 1, 0});  // top-right
    expectNear(t->eval(at(0.25f, 0.25f)), {0, 0, 1});  // bottom-left
    expectNear(t->eval(at(0.75f, 0.25f)), {1, 1, 1});  // bottom-right
    expectNear(t->eval(at(0.5f, 0.75f)), {0.5f, 0.5f, 0});  // bilinear between the top two
    expectNear(t->eval(at(0.5f, 0.5f)), {0.5f, 0.5f, 0.5f});
    expectNear(t->average(), {0.5f, 0.5f, 0.5f});
}

TEST(ImageTexture, WrapModes) {
    TempDir dir;
    writeQuadImage(dir.path() / "quad.exr");
    const auto repeat = make<Texture>(R"({"type": "image", "file": "quad.exr"})", dir.path());
    const auto clamp = make<Texture>(R"({"type": "image", "file": "quad.exr", "wrap": "clamp"})", dir.path());
    // At the left edge, repeat blends with the right column; clamp holds the left one.
    expectNear(repeat->eval(at(0.0f, 0.75f)), {0.5f, 0.5f, 0});
    expectNear(clamp->eval(at(0.0f, 0.75f)), {1, 0, 0});
    expectNear(repeat->eval(at(1.25f, 2.75f)), {1, 0, 0});  // a whole period away
    expectNear(repeat->eval(at(-0.75f, -0.25f)), {1, 0, 0});
    expectNear(clamp->eval(at(5.0f, -5.0f)), {1, 1, 1});
    EXPECT_CONTAINS(
        sceneErrorOf([&] { make<Texture>(R"({"type": "image", "file": "quad.exr", "wrap": "mirror"})", dir.path()); }),
        "wrap");
}

TEST(ImageTexture, EightBitFilesAreDecodedFromSrgb) {
    TempDir dir;
    Image image = blankImage(1, 1, 3);
    image.at(0, 0)[0] = 0.2f, image.at(0, 0)[1] = 0.5f, image.at(0, 0)[2] = 1.0f;
    writeImage(dir.path() / "pixel.png", image);  // sRGB-encoded 8-bit
    const auto t = make<Texture>(R"({"type": "image", "file": "pixel.png"})", dir.path());
    expectNear(t->eval(at(0.5f, 0.5f)), {0.2f, 0.5f, 1.0f}, 0.01f);
}

TEST(ImageTexture, GreyImagesAreGrey) {
    TempDir dir;
    Image image = blankImage(2, 1, 1);
    image.at(0, 0)[0] = 0.25f;
    image.at(1, 0)[0] = 0.75f;
    writeImage(dir.path() / "grey.exr", image, {PixelFormat::Float});
    const auto t = make<Texture>(R"({"type": "image", "file": "grey.exr", "wrap": "clamp"})", dir.path());
    expectNear(t->eval(at(0.25f, 0.5f)), glm::vec3(0.25f));
    expectNear(t->eval(at(0.75f, 0.5f)), glm::vec3(0.75f));
}

TEST(ImageTexture, BadFilesAreErrorsAtTheKey) {
    TempDir dir;
    EXPECT_CONTAINS(sceneErrorOf([&] { make<Texture>(R"({"type": "image", "file": "none.png"})", dir.path()); }),
                    "test.file");
    EXPECT_CONTAINS(sceneErrorOf([&] { make<Texture>(R"({"type": "image"})", dir.path()); }), "test.file");
    {
        std::ofstream out(dir.path() / "huge.pgm", std::ios::binary);
        out << "P5\n20000 20000\n255\n" << std::string(64, '\x10');
    }
    const std::string huge = sceneErrorOf([&] { make<Texture>(R"({"type": "image", "file": "huge.pgm"})", dir.path()); });
    EXPECT_CONTAINS(huge, "test.file");
    EXPECT_CONTAINS(huge, "exceeds the limit");
    {
        std::ofstream out(dir.path() / "garbage.png", std::ios::binary);
        out << "this is not a png";
    }
    EXPECT_CONTAINS(sceneErrorOf([&] { make<Texture>(R"({"type": "image", "file": "garbage.png"})", dir.path()); }),
                    "test.file");
}

TEST(ImageTexture, FootprintsSelectFilteredMipLevelsInLinearLight) {
    // A 64 x 64 8-bit board of single black and white texels: a point lookup sees one texel,
    // a footprint spanning many texels sees their linear mean (0.5, not the sRGB mean 0.21).
    TempDir dir;
    Image image = blankImage(64, 64, 3);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c) image.at(x, y)[c] = float((x + y) % 2);
    writeImage(dir.path() / "board.png", image);
    const auto t = make<Texture>(R"({"type": "image", "file": "board.png"})", dir.path());
    const float texel = 1.0f / 64.0f;
    const glm::vec3 point = t->eval(at(0.5f * texel, 1.0f - 0.5f * texel));  // top-left texel: black
    expectNear(point, {0, 0, 0}, 1e-3f);
    TextureCoord wide = at(0.5f, 0.5f);
    wide.duvdx = {8.0f * texel, 0.0f};
    wide.duvdy = {0.0f, 8.0f * texel};
    expectNear(t->eval(wide), {0.5f, 0.5f, 0.5f}, 0.02f);
    expectNear(t->average(), {0.5f, 0.5f, 0.5f}, 0.01f);
}

namespace {

// Integer files: colour channels are sRGB-encoded and tagged so; a single grey channel (a
// mask, a height map) is written as it is and tagged linear. readImage() gives back what was
// written either way; readDataImage() gives what is stored.
TEST(ImageFiles, IntegerFilesReadBackWhatWasWritten) {
    TempDir dir;
    Image grey(4, 1, 1), colour(4, 1, 3);
    for (int x = 0; x < 4; ++x) {
        *grey.at(x, 0) = 0.25f * float(x) + 0.1f;
        for (int c = 0; c < 3; ++c) colour.at(x, 0)[c] = 0.25f * float(x) + 0.1f;
    }
    writeImage(dir.path() / "grey.png", grey, {PixelFormat::UInt16, true});
    writeImage(dir.path() / "colour.png", colour, {PixelFormat::UInt16, true});
    const Image greyBack = readImage(dir.path() / "grey.png"), colourBack = readImage(dir.path() / "colour.png");
    const Image colourStored = readDataImage(dir.path() / "colour.png");
    for (int x = 0; x < 4; ++x) {
        const float v = 0.25f * float(x) + 0.1f;
        EXPECT_NEAR(*greyBack.at(x, 0), v, 2e-5f) << "grey " << x;
        EXPECT_NEAR(*readDataImage(dir.path() / "grey.png").at(x, 0), v, 2e-5f) << "grey stored " << x;
        EXPECT_NEAR(colourBack.at(x, 0)[1], v, 1e-4f) << "colour " << x;
        const float encoded = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
        EXPECT_NEAR(colourStored.at(x, 0)[1], encoded, 2e-5f) << "colour stored " << x;
    }
}

}  // namespace

namespace {

// The texture cache keeps at most $ENGINE_TEXTURE_CACHE_MB: converting a new image removes the
// least recently used conversions, and using one makes it recent.
TEST(ImageTexture, TheCacheDropsTheLeastRecentlyUsedTexturesPastItsLimit) {
    TempDir dir;
    const std::filesystem::path cache = dir.path() / "cache";
    const engine::test::ScopedEnvironment folder("ENGINE_TEXTURE_CACHE", cache.string());
    const auto convert = [&](const char* name) {
        Image image = blankImage(64, 64, 3);
        for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float((i * 2654435761u) % 1000u) / 1000.0f;
        writeImage(dir.path() / name, image, {PixelFormat::Float});
        make<Texture>(std::string(R"({"type": "image", "file": ")") + name + R"("})", dir.path());
    };
    const auto cached = [&] {
        std::vector<std::string> names;
        for (const auto& entry : std::filesystem::directory_iterator(cache)) names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    };
    convert("a.exr");
    ASSERT_EQ(cached().size(), 1u);
    const std::uintmax_t one = std::filesystem::file_size(cache / cached()[0]);
    // Room for two and a half conversions.
    const engine::test::ScopedEnvironment limit("ENGINE_TEXTURE_CACHE_MB", std::to_string(2.5 * double(one) / (1024.0 * 1024.0)));
    convert("b.exr");
    EXPECT_EQ(cached().size(), 2u);
    // a is used again (a cache hit), so b is now the least recently used.
    const auto past = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
    for (const std::string& name : cached()) std::filesystem::last_write_time(cache / name, past);
    make<Texture>(R"({"type": "image", "file": "a.exr"})", dir.path());
    convert("c.exr");
    const std::vector<std::string> kept = cached();
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].front(), 'a');
    EXPECT_EQ(kept[1].front(), 'c');
}

}  // namespace

namespace {

std::vector<unsigned char> bytesOf(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// CRC-32 (ISO-HDLC, as PNG chunks use it), bit by bit.
std::uint32_t crc32(const unsigned char* data, std::size_t size) {
    std::uint32_t crc = 0xffffffffu;
    for (std::size_t i = 0; i < size; ++i) {
        crc ^= data[i];
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

// An image embedded in another file decodes as the same bytes read from a file do, in PNG and
// JPEG; bytes that are no image, and a header past the size limits, are errors naming the source.
TEST(ImageFiles, DecodingFromMemoryMatchesReadingTheFile) {
    TempDir dir;
    Image colour(37, 21, 3);
    for (int y = 0; y < colour.height; ++y)
        for (int x = 0; x < colour.width; ++x)
            for (int c = 0; c < 3; ++c) colour.at(x, y)[c] = float((x * 7 + y * 13 + c * 29) % 64) / 63.0f;
    for (const char* extension : {"png", "jpg"}) {
        const std::filesystem::path file = dir.path() / (std::string("colour.") + extension);
        writeImage(file, colour);
        const Image fromFile = readImage(file);
        const Image fromMemory = readImageFromMemory(bytesOf(file), extension, "embedded");
        ASSERT_EQ(fromMemory.width, colour.width) << extension;
        ASSERT_EQ(fromMemory.height, colour.height) << extension;
        ASSERT_EQ(fromMemory.channels, fromFile.channels) << extension;
        EXPECT_EQ(fromMemory.pixels, fromFile.pixels) << extension;
        // The lossless 8-bit file gives back the linear values written, within its
        // quantisation: decoded from sRGB.
        if (std::string(extension) == "png") {
            for (int x = 0; x < colour.width; ++x) EXPECT_NEAR(fromMemory.at(x, 4)[1], colour.at(x, 4)[1], 4e-3f) << x;
        }
    }

    const std::string noImage = "not an image at all";
    const std::vector<unsigned char> garbage(noImage.begin(), noImage.end());
    try {
        readImageFromMemory(garbage, "png", "model.glb: image 3");
        ADD_FAILURE() << "garbage decoded";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("model.glb: image 3"), std::string::npos) << e.what();
    }

    // The same PNG with a header claiming 100000 x 100000 pixels (its CRC made right): refused
    // from the header, before the pixels are allocated.
    writeImage(dir.path() / "small.png", colour);
    std::vector<unsigned char> huge = bytesOf(dir.path() / "small.png");
    ASSERT_GT(huge.size(), 33u);
    for (const std::size_t at : {std::size_t(16), std::size_t(20)}) {  // IHDR width, height (big-endian)
        const std::uint32_t side = 100000;
        for (int i = 0; i < 4; ++i) huge[at + std::size_t(i)] = static_cast<unsigned char>(side >> (24 - 8 * i));
    }
    const std::uint32_t crc = crc32(huge.data() + 12, 17);  // chunk type and data
    for (int i = 0; i < 4; ++i) huge[29 + std::size_t(i)] = static_cast<unsigned char>(crc >> (24 - 8 * i));
    try {
        readImageFromMemory(huge, "png", "huge.glb: image 0");
        ADD_FAILURE() << "a 100000 x 100000 image was decoded";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("huge.glb: image 0"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("exceeds the limit"), std::string::npos) << e.what();
    }
}

}  // namespace

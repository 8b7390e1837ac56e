// glTF base colour textures: the materials of the "character" geometry look up the file's
// image times baseColorFactor. The expected texels come from the image as the test extracts it
// itself (its own base64 decoder for CesiumMan's data URI, its own .glb chunk reader for the
// Fox's buffer view), written to a file and read with engine::readImage; wrap modes against
// texel indices computed here; broken files are errors naming the glTF file and the element.

#include "character_test_support.h"

#include <gltf_import.h>

#include <engine/image.h>
#include <engine/material.h>
#include <engine/scene.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

namespace {

using json = nlohmann::json;

// A character geometry of the file, relative to the test data.
std::shared_ptr<engine::Geometry> characterOf(const std::string& file) {
    return character_test::createCharacter(R"({"type": "character", "file": ")" + file + "\"}");
}

std::vector<unsigned char> fileBytes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The bytes decoded as an image file of that extension, through a file on disk.
engine::Image readThroughFile(const std::vector<unsigned char>& bytes, const std::string& extension) {
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("character_texture_test_" + std::to_string(::getpid()) + "." + extension);
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    engine::Image image = engine::readImage(file);
    std::filesystem::remove(file);
    return image;
}

// The first material of the geometry's first frame, and the mesh it shades.
std::shared_ptr<const engine::Material> firstMaterial(const engine::Geometry& geometry, bool& hasUvs) {
    const auto shape = geometry.evaluate(0.0);
    hasUvs = shape->triangles() && !shape->triangles()->uvs.empty();
    return shape->materials.empty() ? nullptr : shape->materials.front();
}

// The albedo at uv, with a zero footprint (the full-resolution image).
glm::vec3 albedoAt(const engine::Material& material, glm::vec2 uv) {
    engine::SurfaceInteraction si;
    si.uv = uv;
    return material.albedo(si);
}

// uv of the centre of texel (x, y), rows top to bottom; engine uv (0, 0) is the bottom-left.
glm::vec2 texelCentre(const engine::Image& image, int x, int y) {
    return {(float(x) + 0.5f) / float(image.width), 1.0f - (float(y) + 0.5f) / float(image.height)};
}

glm::vec3 rgb(const engine::Image& image, int x, int y) {
    const float* p = image.at(x, y);
    return image.channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
}

// Every 7th texel of `expected` (times factor) against the material's albedo at its centre.
void expectTexels(const engine::Material& material, const engine::Image& expected, glm::vec3 factor, const std::string& what) {
    int compared = 0;
    glm::vec3 lowest(std::numeric_limits<float>::max()), highest(std::numeric_limits<float>::lowest());
    for (int y = 0; y < expected.height; y += 7)
        for (int x = 0; x < expected.width; x += 7) {
            const glm::vec3 want = factor * rgb(expected, x, y), got = albedoAt(material, texelCentre(expected, x, y));
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], want[c], 1e-5f) << what << " texel (" << x << ", " << y << ") channel " << c;
            lowest = glm::min(lowest, want);
            highest = glm::max(highest, want);
            ++compared;
        }
    EXPECT_GT(compared, 100) << what;
    // The texels vary, so a lookup that ignored uv could not pass.
    EXPECT_GT(highest.r - lowest.r, 0.2f * factor.r) << what;
}

// The message of the error creating a character of the file, or "" if it was created.
std::string errorOf(const std::string& file) {
    try {
        characterOf(file);
    } catch (const engine::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(GltfTextures, CesiumMansDataUriJpegIsTheAlbedo) {
    const std::filesystem::path file = std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/characters/CesiumMan/CesiumMan.gltf";
    std::ifstream in(file);
    const json gltf = json::parse(in);
    const std::string uri = gltf.at("images").at(0).at("uri");
    ASSERT_EQ(uri.rfind("data:image/jpeg;base64,", 0), 0u);
    const engine::Image expected = readThroughFile(character_test::decodeBase64(uri.substr(uri.find(',') + 1)), "jpg");
    ASSERT_GT(expected.width, 64);

    bool hasUvs = false;
    const auto material = firstMaterial(*characterOf(file.string()), hasUvs);
    ASSERT_NE(material, nullptr);
    EXPECT_TRUE(hasUvs);
    expectTexels(*material, expected, glm::vec3(1.0f), "CesiumMan");  // no baseColorFactor: white
}

TEST(GltfTextures, TheFoxsBufferViewPngIsTheAlbedo) {
    // A .glb: a 12-byte header, then chunks of (length, type, data): JSON first, then BIN.
    const std::vector<unsigned char> glb = fileBytes(character_test::dataFile("Fox/Fox.glb"));
    auto word = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, glb.data() + at, 4);
        return std::size_t(v);
    };
    const std::size_t jsonLength = word(12), binStart = 20 + jsonLength + 8;
    const json gltf = json::parse(glb.begin() + 20, glb.begin() + std::ptrdiff_t(20 + jsonLength));
    const json& image = gltf.at("images").at(0);
    ASSERT_EQ(image.at("mimeType"), "image/png");
    const json& view = gltf.at("bufferViews").at(image.at("bufferView").get<std::size_t>());
    const std::size_t offset = binStart + view.value("byteOffset", std::size_t(0)), length = view.at("byteLength");
    const engine::Image expected = readThroughFile({glb.begin() + std::ptrdiff_t(offset), glb.begin() + std::ptrdiff_t(offset + length)}, "png");

    bool hasUvs = false;
    const auto material = firstMaterial(*characterOf("Fox/Fox.glb"), hasUvs);
    ASSERT_NE(material, nullptr);
    EXPECT_TRUE(hasUvs);
    expectTexels(*material, expected, glm::vec3(1.0f), "Fox");
}

TEST(GltfTextures, AnExternalImageTimesTheFactorWithTheSamplersWrapModes) {
    // textured_quad.gltf: camera_256.png beside it, baseColorFactor (0.5, 0.25, 1),
    // wrapS MIRRORED_REPEAT, wrapT CLAMP_TO_EDGE.
    const engine::Image expected = engine::readImage(character_test::dataFile("textures/camera_256.png"));
    const glm::vec3 factor(0.5f, 0.25f, 1.0f);
    bool hasUvs = false;
    const auto material = firstMaterial(*characterOf("textures/textured_quad.gltf"), hasUvs);
    ASSERT_NE(material, nullptr);
    EXPECT_TRUE(hasUvs);
    expectTexels(*material, expected, factor, "textured_quad");

    const int w = expected.width, h = expected.height;
    for (const int x : {0, 3, 100, w - 1}) {
        for (const int y : {0, 5, 77, h - 1}) {
            const glm::vec2 uv = texelCentre(expected, x, y);
            // Mirrored in s: s in (1, 2) reads texel w - 1 - x, s in (-1, 0) texel x of the mirror image.
            const glm::vec3 mirroredRight = albedoAt(*material, {2.0f - uv.x, uv.y});
            const glm::vec3 mirroredLeft = albedoAt(*material, {-uv.x, uv.y});
            const glm::vec3 repeatedTwice = albedoAt(*material, {uv.x + 2.0f, uv.y});
            // Clamped in t: beyond the top (uv.y > 1) reads row 0, below the bottom the last row.
            const glm::vec3 above = albedoAt(*material, {uv.x, 1.7f});
            const glm::vec3 below = albedoAt(*material, {uv.x, -3.0f});
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(mirroredRight[c], factor[c] * rgb(expected, x, y)[c], 1e-5f) << x << ", " << y;
                EXPECT_NEAR(mirroredLeft[c], factor[c] * rgb(expected, x, y)[c], 1e-5f) << x << ", " << y;
                EXPECT_NEAR(repeatedTwice[c], factor[c] * rgb(expected, x, y)[c], 1e-5f) << x << ", " << y;
                EXPECT_NEAR(above[c], factor[c] * rgb(expected, x, 0)[c], 1e-5f) << x;
                EXPECT_NEAR(below[c], factor[c] * rgb(expected, x, h - 1)[c], 1e-5f) << x;
            }
        }
    }
}

TEST(GltfTextures, LargeFootprintsReadTheFilteredImage) {
    // A footprint as wide as the texture reads the top of the MIP pyramid: the image's mean.
    const engine::Image expected = engine::readImage(character_test::dataFile("textures/camera_256.png"));
    double mean = 0.0;
    for (int y = 0; y < expected.height; ++y)
        for (int x = 0; x < expected.width; ++x) mean += double(rgb(expected, x, y).r);
    mean /= double(expected.width) * double(expected.height);
    const character::GltfTextureImage source = character::readGltfTexture(character_test::dataFile("textures/textured_quad.gltf"), 0);
    const character::GltfTexture texture(source.image, glm::vec3(1.0f), source.wrapS, source.wrapT);
    engine::TextureCoord coord;
    coord.uv = {0.3f, 0.6f};
    coord.duvdx = {1.0f, 0.0f};
    coord.duvdy = {0.0f, 1.0f};
    EXPECT_NEAR(texture.eval(coord).r, mean, 1e-4);
    EXPECT_NEAR(texture.average().r, mean, 1e-5);
    // Half a texel's footprint reads the full-resolution image.
    coord.uv = texelCentre(expected, 40, 50);
    coord.duvdx = {0.5f / float(expected.width), 0.0f};
    coord.duvdy = {0.0f, 0.5f / float(expected.height)};
    EXPECT_NEAR(texture.eval(coord).r, rgb(expected, 40, 50).r, 1e-5f);
    EXPECT_EQ(texture.resolution(), glm::ivec2(expected.width, expected.height));
}

TEST(GltfTextures, BrokenTexturesAreErrorsNamingTheFileAndTheElement) {
    struct Case {
        const char* file;
        std::vector<const char*> parts;
    };
    for (const Case& c : {Case{"broken/texture_out_of_range.gltf", {"texture_out_of_range.gltf", "material 0 baseColorTexture", "texture 3 does not exist"}},
                          Case{"broken/missing_image.gltf", {"missing_image.gltf", "texture 0 image 0", "no_such_image.png", "file not found"}},
                          Case{"broken/undecodable_image.gltf", {"undecodable_image.gltf", "texture 0 image 0", "cannot decode"}}}) {
        const std::string message = errorOf(c.file);
        ASSERT_FALSE(message.empty()) << c.file;
        EXPECT_NE(message.find("test.json:1:"), std::string::npos) << message;
        for (const char* part : c.parts) EXPECT_NE(message.find(part), std::string::npos) << "\"" << part << "\" in: " << message;
    }
}

TEST(GltfTextures, TheGltfTextureTypeInAScene) {
    engine::BasicHostServices services(character_test::registry());
    auto create = [&](const std::string& json) {
        const engine::Properties properties(engine::parseJson(json, "scene.json"), "textures.t", CHARACTER_TEST_DATA);
        return std::static_pointer_cast<engine::Texture>(character_test::registry().create(engine::Category::Texture, properties, services));
    };
    const engine::Image expected = engine::readImage(character_test::dataFile("textures/camera_256.png"));
    const auto texture = create(R"({"type": "gltf_texture", "file": "textures/textured_quad.gltf", "factor": [2, 1, 0.5]})");
    engine::TextureCoord coord;
    coord.uv = texelCentre(expected, 17, 200);
    const glm::vec3 value = texture->eval(coord);
    EXPECT_NEAR(value.r, 2.0f * rgb(expected, 17, 200).r, 1e-5f);
    EXPECT_NEAR(value.b, 0.5f * rgb(expected, 17, 200).b, 1e-5f);
    EXPECT_EQ(texture->resolution(), glm::ivec2(256, 256));
    try {
        create(R"({"type": "gltf_texture", "file": "textures/textured_quad.gltf", "texture": 1})");
        ADD_FAILURE() << "texture 1 of 1 was made";
    } catch (const engine::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("scene.json:1:"), std::string::npos) << message;
        EXPECT_NE(message.find("textures.t.file"), std::string::npos) << message;
        EXPECT_NE(message.find("texture 1 does not exist"), std::string::npos) << message;
    }
}

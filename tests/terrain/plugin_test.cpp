// The terrain plugin as a scene sees it, loaded from build/plugins: the mesh it builds, the
// altitude material, and errors that name the key for every bad parameter.

#include "altitude_color.h"
#include "plugin_test_support.h"

#include <engine/image.h>
#include <engine/material.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace {

// OpenImageIO 2.4's PNG reader leaks the error message of a corrupt PNG (PNGInput::
// PngReadCallback hands png_chunk_error the c_str() of a temporary string, and libpng longjmps
// past its destructor). Under LeakSanitizer, what this thread allocates while one of these
// lives is not reported; everywhere else leaks are.
class IgnoringLibraryLeaks {
public:
    explicit IgnoringLibraryLeaks(bool ignore) : ignore_(ignore) {
#if defined(__SANITIZE_ADDRESS__)
        if (ignore_) __lsan_disable();
#endif
    }
    ~IgnoringLibraryLeaks() {
#if defined(__SANITIZE_ADDRESS__)
        if (ignore_) __lsan_enable();
#endif
    }
    IgnoringLibraryLeaks(const IgnoringLibraryLeaks&) = delete;
    IgnoringLibraryLeaks& operator=(const IgnoringLibraryLeaks&) = delete;

private:
    bool ignore_;
};

class TerrainPlugin : public plugintest::PluginTest {
protected:
    TerrainPlugin() : PluginTest("terrain") {}

    // The diagnostic of creating the geometry from an object built in code (for NaN, which
    // JSON cannot hold).
    engine::Diagnostic creationErrorFor(engine::Value object) {
        try {
            createGeometry(engine::Properties(std::move(object), "geometry", {}));
        } catch (const engine::SceneError& e) {
            EXPECT_EQ(e.diagnostics().size(), 1u) << e.what();
            return e.diagnostics().front();
        }
        ADD_FAILURE() << "no SceneError";
        return {};
    }
};

TEST_F(TerrainPlugin, BuildsAGridMeshWithUpwardTrianglesAndNormals) {
    const auto s = shape(R"({"type": "terrain.fractal", "size": 33, "extent": 32, "H": 1.0, "d": 4, "seed": 3})");
    ASSERT_TRUE(s && s->triangles());
    const engine::TriangleMesh& mesh = *s->triangles();
    EXPECT_EQ(mesh.positions.size(), 33u * 33u);
    EXPECT_EQ(mesh.triangleCount(), 2u * 32u * 32u);
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    EXPECT_NO_THROW(engine::validateMesh(mesh, "terrain"));
    // A height field is the graph of a function: every triangle faces up (counter-clockwise
    // seen from above), and so does every vertex normal.
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                        c = mesh.positions[mesh.indices[3 * t + 2]];
        ASSERT_GT(glm::cross(b - a, c - a).y, 0.0f) << "triangle " << t;
    }
    for (const glm::vec3& n : mesh.normals) {
        ASSERT_GT(n.y, 0.0f);
        ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
    }
    const engine::Bounds3 b = s->bounds();
    EXPECT_FLOAT_EQ(b.lower.x, -16.0f);
    EXPECT_FLOAT_EQ(b.upper.z, 16.0f);
    EXPECT_LT(b.lower.y, b.upper.y);
}

TEST_F(TerrainPlugin, SeaLevelFlattensTheWater) {
    const auto s = shape(R"({"type": "terrain.fractal", "size": 65, "d": 15, "seed": 7, "sea_level": 0})");
    ASSERT_TRUE(s && s->triangles());
    EXPECT_FLOAT_EQ(s->bounds().lower.y, 0.0f);
}

TEST_F(TerrainPlugin, BaseMapIsResampledAndScaled) {
    // A 16-bit linear PNG holding a ramp along x (33 x 17 pixels: bilinear resampling onto the
    // 65 x 65 grid reproduces a ramp exactly) and a bump in one corner.
    const std::filesystem::path folder = std::filesystem::path(TERRAIN_TEST_OUTPUT) / "base";
    std::filesystem::create_directories(folder);
    engine::Image ramp(33, 17, 1);
    for (int y = 0; y < ramp.height; ++y)
        for (int x = 0; x < ramp.width; ++x) *ramp.at(x, y) = float(x) / 32.0f;
    engine::writeImage(folder / "ramp.png", ramp, {engine::PixelFormat::UInt16, false});
    const auto s = shape(R"({"type": "terrain.fractal", "size": 65, "d": 0, "base": {"file": "ramp.png", "scale": 10}})", folder);
    ASSERT_TRUE(s && s->triangles());
    const engine::TriangleMesh& mesh = *s->triangles();
    for (int y = 0; y < 65; ++y) {
        for (int x = 0; x < 65; ++x) {
            ASSERT_NEAR(mesh.positions[std::size_t(y * 65 + x)].y, 10.0f * float(x) / 64.0f, 10.0f / 65535.0f + 1e-5f)
                << x << ", " << y;
        }
    }
    // With d > 0 the fractal adds detail around the map's shape.
    const auto detailed = shape(R"({"type": "terrain.fractal", "size": 65, "d": 0.5, "base": {"file": "ramp.png", "scale": 10}})", folder);
    double meanDifference = 0.0;
    for (int x = 0; x < 65; ++x) meanDifference += (detailed->triangles()->positions[std::size_t(32 * 65 + x)].y - 10.0f * float(x) / 64.0f) / 65.0;
    EXPECT_LT(std::fabs(meanDifference), 3.0);
    EXPECT_NE(detailed->triangles()->positions[32 * 65 + 7].y, mesh.positions[32 * 65 + 7].y);
}

// Height maps are data: a PNG tagged sRGB (as image editors and the engine's own colour output
// write them) gives its stored values, not sRGB-decoded ones.
TEST_F(TerrainPlugin, BaseMapsAreReadAsDataWhateverTheirColourSpace) {
    const std::filesystem::path folder = std::filesystem::path(TERRAIN_TEST_OUTPUT) / "base";
    std::filesystem::create_directories(folder);
    engine::Image ramp(33, 17, 3);
    for (int y = 0; y < ramp.height; ++y)
        for (int x = 0; x < ramp.width; ++x)
            for (int c = 0; c < 3; ++c) ramp.at(x, y)[c] = float(x) / 32.0f;
    // A grey RGB image written sRGB-encoded and tagged so: the file stores encode(x / 32).
    engine::writeImage(folder / "ramp-srgb.png", ramp, {engine::PixelFormat::UInt16, true});
    const engine::Image stored = engine::readDataImage(folder / "ramp-srgb.png");
    const auto encode = [](float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; };
    ASSERT_NEAR(*stored.at(16, 3), encode(0.5f), 2.0f / 65535.0f) << "readDataImage gives the stored values";
    EXPECT_NEAR(*engine::readImage(folder / "ramp-srgb.png").at(16, 3), 0.5f, 1e-3f) << "readImage decodes them";
    const auto s = shape(R"({"type": "terrain.fractal", "size": 65, "d": 0, "base": {"file": "ramp-srgb.png", "scale": 10}})", folder);
    ASSERT_TRUE(s && s->triangles());
    // Grid column 2k lies on pixel column k.
    for (int k = 0; k <= 32; k += 4)
        EXPECT_NEAR(s->triangles()->positions[std::size_t(5 * 65 + 2 * k)].y, 10.0f * *stored.at(k, 0), 1e-4f) << "column " << k;
}

// A base map that cannot serve as heights is a clear error at base.file naming the file:
// bytes that are no image, a pixel that is not a finite number (NaN or infinity in a float
// file would spread through the fractal and the BVH), and a header claiming a size past the
// engine's image limits (refused before the pixels are allocated).
TEST_F(TerrainPlugin, BadBaseMapsAreClearErrors) {
    const std::filesystem::path folder = std::filesystem::path(TERRAIN_TEST_OUTPUT) / "bad-base";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "corrupt.png", std::ios::binary) << "\x89PNG\r\n\x1a\nnot really a png";
    engine::Image heights(9, 9, 1);
    heights.at(4, 6)[0] = std::numeric_limits<float>::quiet_NaN();
    engine::writeImage(folder / "nan.exr", heights, {engine::PixelFormat::Float, false});
    heights.at(4, 6)[0] = std::numeric_limits<float>::infinity();
    engine::writeImage(folder / "infinite.exr", heights, {engine::PixelFormat::Float, false});
    // A binary PGM's header says 100000 x 100000 (10^10 pixels); the pixels are not there.
    std::ofstream(folder / "huge.pgm", std::ios::binary) << "P5\n100000 100000\n255\n";
    struct Case {
        const char* file;
        const char* message;
    };
    for (const Case& c : {Case{"corrupt.png", "cannot read image"}, Case{"nan.exr", "pixel (4, 6) is not a finite number"},
                          Case{"infinite.exr", "pixel (4, 6) is not a finite number"}, Case{"huge.pgm", "exceeds the limit"}}) {
        const IgnoringLibraryLeaks corruptPng(std::string(c.file) == "corrupt.png");
        const engine::Diagnostic d = creationError(
            std::string(R"({"type": "terrain.fractal", "size": 33, "base": {"file": ")") + c.file + R"("}})", folder);
        EXPECT_EQ(d.keyPath, "geometry.base.file") << d.toString();
        EXPECT_NE(d.message.find(c.file), std::string::npos) << c.file << ": " << d.toString();
        EXPECT_NE(d.message.find(c.message), std::string::npos) << d.toString();
    }
}

TEST_F(TerrainPlugin, ErrorsNameTheKey) {
    struct Case {
        const char* json;
        const char* key;
        const char* message;
    };
    const Case cases[] = {
        {R"({"type": "terrain.fractal", "size": 100})", "geometry.size", "2^n + 1"},
        {R"({"type": "terrain.fractal", "size": 64})", "geometry.size", "between 33 and 65"},
        {R"({"type": "terrain.fractal", "size": 65.5})", "geometry.size", "whole number"},
        {R"({"type": "terrain.fractal", "size": 16385})", "geometry.size", "memory limit"},
        {R"({"type": "terrain.fractal", "exponent": 14})", "geometry.exponent", "memory limit"},
        {R"({"type": "terrain.fractal", "exponent": 0})", "geometry.exponent", ">= 1"},
        {R"({"type": "terrain.fractal", "size": 65, "exponent": 6})", "geometry.exponent", "not both"},
        {R"({"type": "terrain.fractal", "H": 0})", "geometry.H", "> 0"},
        {R"({"type": "terrain.fractal", "H": -1.5})", "geometry.H", "> 0"},
        {R"({"type": "terrain.fractal", "d": -1})", "geometry.d", ">= 0"},
        {R"({"type": "terrain.fractal", "seed": 1.5})", "geometry.seed", "whole number"},
        {R"({"type": "terrain.fractal", "boundary": "mirror"})", "geometry.boundary", "wrap"},
        {R"({"type": "terrain.fractal", "method": "fbm", "boundary": "wrap", "lacunarity": 2.5})", "geometry.lacunarity", "whole number"},
        {R"({"type": "terrain.fractal", "octaves": 3})", "geometry.octaves", "unknown key"},
        {R"({"type": "terrain.fractal", "base": {"file": "missing.png"}})", "geometry.base.file", "missing.png"},
    };
    for (const Case& c : cases) {
        const engine::Diagnostic d = creationError(c.json);
        EXPECT_EQ(d.keyPath, c.key) << c.json << "\n" << d.toString();
        EXPECT_NE(d.message.find(c.message), std::string::npos) << c.json << "\n" << d.toString();
        EXPECT_GT(d.loc.line, 0) << d.toString();
    }
}

TEST_F(TerrainPlugin, NotANumberNamesTheKey) {
    for (const char* key : {"H", "d", "extent"}) {
        engine::Value object = engine::Value::makeObject({"built.json", 1, 1});
        object.set("type", engine::Value::makeString("terrain.fractal"));
        object.set(key, engine::Value::makeNumber(std::numeric_limits<double>::quiet_NaN(), {"built.json", 2, 5}));
        const engine::Diagnostic d = creationErrorFor(std::move(object));
        EXPECT_EQ(d.keyPath, std::string("geometry.") + key) << d.toString();
    }
}

TEST_F(TerrainPlugin, AltitudeMaterialColoursWaterSandGrassRockSnow) {
    const auto material = std::dynamic_pointer_cast<engine::Material>(registry_.create(
        engine::Category::Material, plugintest::parseProperties(R"({"type": "terrain.altitude", "sea_level": 0, "peak": 100})"),
        services_));
    ASSERT_TRUE(material);
    const terrain::AltitudePalette palette;  // the defaults the material uses for colours
    auto colourAt = [&](float altitude, glm::vec3 normal) {
        engine::SurfaceInteraction si;
        si.position = glm::vec3(3.0f, altitude, -2.0f);
        si.geometricNormal = si.shadingNormal = glm::normalize(normal);
        return material->albedo(si);
    };
    const glm::vec3 up(0.0f, 1.0f, 0.0f), cliff(1.0f, 0.3f, 0.0f);
    auto expectColour = [](glm::vec3 actual, glm::vec3 expected, const char* what) {
        EXPECT_LT(glm::length(actual - expected), 1e-4f) << what;
    };
    expectColour(colourAt(-50.0f, up), palette.deepWater, "deep water");
    expectColour(colourAt(1.0f, up), palette.sand, "beach");
    // A surface flattened to sea level, hit a rounding error above or below it, is water.
    expectColour(colourAt(0.0f, up), palette.shallowWater, "sea surface");
    expectColour(colourAt(1e-4f, up), palette.shallowWater, "sea surface hit a little high");
    expectColour(colourAt(0.01f, up), palette.sand, "the shore, a centimetre above the sea");
    expectColour(colourAt(20.0f, up), palette.grass, "meadow");
    expectColour(colourAt(20.0f, cliff), palette.rock, "cliff");
    expectColour(colourAt(60.0f, up), palette.rock, "rock band");
    expectColour(colourAt(95.0f, up), palette.snow, "snow");
    // The BSDF is Lambertian with that albedo: f cos / pdf is the albedo.
    engine::SurfaceInteraction si;
    si.position = glm::vec3(0.0f, 20.0f, 0.0f);
    const auto sample = material->sample(si, glm::vec3(0.0f, 0.0f, 1.0f), glm::vec2(0.3f, 0.7f), 0.5f);
    ASSERT_TRUE(sample);
    EXPECT_NEAR(sample->pdf, material->pdf(si, glm::vec3(0.0f, 0.0f, 1.0f), sample->wi), 1e-5f);
    const glm::vec3 f = material->eval(si, glm::vec3(0.0f, 0.0f, 1.0f), sample->wi);
    EXPECT_LT(glm::length(f / sample->pdf - sample->weight), 1e-4f);
}

TEST_F(TerrainPlugin, AltitudeMaterialRefusesPeakBelowSeaLevel) {
    try {
        registry_.create(engine::Category::Material,
                         plugintest::parseProperties(R"({"type": "terrain.altitude", "sea_level": 10, "peak": 5})"), services_);
        ADD_FAILURE() << "no error";
    } catch (const engine::SceneError& e) {
        EXPECT_EQ(e.diagnostics().front().keyPath, "geometry.peak");
    }
}

}  // namespace

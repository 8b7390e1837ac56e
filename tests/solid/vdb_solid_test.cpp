// The solid plugin's "solid.vdb" geometry: a .vdb level set read back as a solid. A CSG tree's
// level set is written with the library, rendered through "solid.vdb", and its mask compared
// with the exact ray-traced tree's; grids that are not level sets are refused at the key.

#include <solid/csg_brep.h>
#include <solid/level_set.h>

#include <render_support.h>

#include <csg/solid.h>

#include <engine/error.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace {

using csg::Affine;
using csg::Primitive;

// A sphere with a bore along y: curved, with a through hole that the mask must show.
const char* kTreeJson = R"({"op": "difference", "operands": [
    {"type": "sphere", "radius": 1}, {"type": "cylinder", "radius": 0.4, "height": 3}]})";

csg::Solid boredSphere() {
    csg::Solid s;
    const auto ball = s.addLeaf(Primitive::sphere(1.0), Affine{});
    const auto bore = s.addLeaf(Primitive::cylinder(0.4, 3.0), Affine{});
    s.finalize(s.addOperation(csg::Operation::Difference, ball, bore));
    return s;
}

std::string scene(const std::string& geometry) {
    return R"({"version": 1, "render": {"width": 120, "height": 90, "spp": 1, "max_depth": 1},
      "geometries": {"part": )" +
           geometry + R"(},
      "cameras": [{"name": "main", "type": "perspective", "from": [0.8, 3.6, 1.2], "to": [0, 0, 0], "fov": 45}],
      "environment": {"type": "constant", "radiance": [0.5, 0.5, 0.5]},
      "nodes": [{"name": "part", "geometry": "part"}]})";
}

engine::Image mask(const std::string& sceneText, const std::string& name) {
    const auto loaded = engine_test::loadSceneText(sceneText, name);
    return engine_test::renderScene(*loaded, loaded->settings, {}, true).mask;
}

// Writes the bored sphere's level set (grids "surface" and "density") once per test run.
std::filesystem::path vdbFile() {
    const std::filesystem::path dir = std::filesystem::path(SOLID_TEST_OUTPUT) / "vdb_solid";
    std::filesystem::create_directories(dir);
    const std::filesystem::path path = dir / "bored_sphere.vdb";
    static const bool written = [&] {
        solid::levelSetOf(boredSphere(), 0.02).write(path, solid::LevelSet::Grids::Both);
        return true;
    }();
    EXPECT_TRUE(written);
    return path;
}

TEST(VdbSolid, LevelSetReadBackRendersLikeTheTree) {
    const engine::Image exact = mask(scene(std::string(R"({"type": "csg", "solid": )") + kTreeJson + "}"), "vdb_exact");
    const engine::Image fromVdb =
        mask(scene(R"({"type": "solid.vdb", "file": ")" + vdbFile().string() + R"(", "grid": "surface"})"), "vdb_read");
    ASSERT_EQ(exact.width, fromVdb.width);
    std::size_t covered = 0, differ = 0;
    const std::size_t pixels = std::size_t(exact.width) * std::size_t(exact.height);
    for (int y = 0; y < exact.height; ++y)
        for (int x = 0; x < exact.width; ++x) {
            const bool a = exact.at(x, y)[0] > 0.5f, b = fromVdb.at(x, y)[0] > 0.5f;
            covered += a;
            differ += a != b;
        }
    EXPECT_GT(covered, pixels / 10);
    EXPECT_LE(double(differ), 0.005 * double(pixels)) << differ << " of " << pixels << " pixels differ";
}

TEST(VdbSolid, TheFirstLevelSetIsTheDefaultGrid) {
    const engine::Image m = mask(scene(R"({"type": "solid.vdb", "file": ")" + vdbFile().string() + R"("})"), "vdb_default");
    EXPECT_GT(engine_test::channelMean(m, 0), 0.1);
}

TEST(VdbSolid, GridsThatAreNotLevelSetsAreRefusedAtTheKey) {
    const auto expectError = [](const std::string& geometry, const std::string& key, const std::string& needle) {
        try {
            engine_test::loadSceneText(scene(geometry), "vdb_error");
            ADD_FAILURE() << "no error for " << geometry;
        } catch (const engine::SceneError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("geometries.part." + key + ":"), std::string::npos) << message;
            EXPECT_NE(message.find(needle), std::string::npos) << message;
        }
    };
    const std::string file = vdbFile().string();
    // The fog volume written beside the level set.
    expectError(R"({"type": "solid.vdb", "file": ")" + file + R"(", "grid": "density"})", "grid", "not a level set");
    expectError(R"({"type": "solid.vdb", "file": ")" + file + R"(", "grid": "nothing"})", "grid", "nothing");
    expectError(R"({"type": "solid.vdb", "file": "no-such-file.vdb"})", "file", "no-such-file.vdb");
    // A file with only a fog volume has no level set to default to.
    const std::filesystem::path fogOnly = vdbFile().parent_path() / "fog_only.vdb";
    solid::levelSetOf(boredSphere(), 0.05).write(fogOnly, solid::LevelSet::Grids::FogVolume);
    expectError(R"({"type": "solid.vdb", "file": ")" + fogOnly.string() + R"("})", "file", "fog_only.vdb");
    expectError(R"({"type": "solid.vdb", "file": ")" + file + R"(", "adaptivity": 2})", "adaptivity", "");
}

}  // namespace

// csg-info's B-rep report and exports, run as a process on a small scene.

#include <solid/level_set.h>

#include <render_support.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::string run(const std::string& command) {
    std::string out;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return out;
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    pclose(pipe);
    return out;
}

TEST(CsgInfo, ReportsAndExportsBreps) {
    const std::filesystem::path dir = std::filesystem::path(SOLID_TEST_OUTPUT) / "csg_info";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    // A polyhedral solid (exact) and a curved one (level set).
    std::ofstream(dir / "scene.json") << R"({
      "version": 1,
      "cameras": [{"name": "main", "type": "perspective", "from": [0, 0, 6], "to": [0, 0, 0], "fov": 40}],
      "geometries": {
        "cut_bar": {"type": "csg", "solid": {"op": "difference", "operands": [
          {"type": "box", "size": [2, 1, 1]}, {"type": "box", "size": [0.2, 2, 2]}]}},
        "ball": {"type": "csg", "solid": {"type": "sphere", "radius": 0.5}}
      },
      "nodes": [{"name": "a", "geometry": "cut_bar"}, {"name": "b", "geometry": "ball", "translate": [3, 0, 0]}]
    })";
    const std::string out = run(std::string(CSG_INFO_BINARY) + " " + (dir / "scene.json").string() +
                                " --resolution 64 --brep-resolution 24 --export-mesh " + (dir / "mesh").string() +
                                " --mesh-format ply --export-vdb " + (dir / "vdb").string());
    const nlohmann::json solids = nlohmann::json::parse(out, nullptr, false);
    ASSERT_TRUE(solids.is_array()) << out;
    ASSERT_EQ(solids.size(), 2u) << out;
    std::string ballVdb;
    for (const nlohmann::json& s : solids) {
        const nlohmann::json& b = s.at("brep");
        EXPECT_TRUE(b.at("valid").get<bool>()) << b.dump(2);
        const long long euler = b.at("V").get<long long>() - b.at("E").get<long long>() + b.at("F").get<long long>() -
                                b.at("H").get<long long>();
        EXPECT_EQ(euler, 2 * (b.at("B").get<long long>() - b.at("P").get<long long>()));
        EXPECT_TRUE(std::filesystem::exists(b.at("mesh_file").get<std::string>()));
        // The exported level set reads back.
        EXPECT_FALSE(solid::LevelSet::read(b.at("vdb_file").get<std::string>()).empty());
        if (s.at("name") == "cut_bar") {
            EXPECT_EQ(b.at("method"), "exact");
            EXPECT_EQ(b.at("B"), 2);
            EXPECT_EQ(b.at("F"), 12);
        } else {
            EXPECT_EQ(b.at("method"), "level-set");
            EXPECT_EQ(b.at("B"), 1);
            EXPECT_LT(b.at("deviation").at("max").get<double>(), b.at("voxel_size").get<double>());
            ballVdb = b.at("vdb_file").get<std::string>();
        }
    }

    // The exported level set renders as a solid ("solid.vdb") where the tree does.
    ASSERT_FALSE(ballVdb.empty());
    const auto maskOf = [](const std::string& geometry, const std::string& name) {
        const auto scene = engine_test::loadSceneText(R"({"version": 1,
          "render": {"width": 100, "height": 100, "spp": 1, "max_depth": 1},
          "cameras": [{"name": "main", "type": "perspective", "from": [0, 0, 3], "to": [0, 0, 0], "fov": 30}],
          "geometries": {"ball": )" + geometry + R"(}, "nodes": [{"name": "b", "geometry": "ball"}]})",
                                                      name);
        return engine_test::renderScene(*scene, scene->settings, {}, true).mask;
    };
    const engine::Image exact = maskOf(R"({"type": "csg", "solid": {"type": "sphere", "radius": 0.5}})", "csg_info_ball");
    const engine::Image fromVdb = maskOf(R"({"type": "solid.vdb", "file": ")" + ballVdb + R"("})", "csg_info_ball_vdb");
    std::size_t covered = 0, differ = 0;
    for (std::size_t i = 0; i < exact.pixels.size(); ++i) {
        covered += exact.pixels[i] > 0.5f;
        differ += (exact.pixels[i] > 0.5f) != (fromVdb.pixels[i] > 0.5f);
    }
    EXPECT_GT(covered, exact.pixels.size() / 10);
    // Within 0.5% of the pixels, as for the B-rep representation (24 voxels across the ball).
    EXPECT_LE(double(differ), 0.005 * double(exact.pixels.size())) << differ << " pixels differ";
}

// A solid's own brep_* keys decide its B-rep, as they do when the scene renders it; a
// command-line flag overrides them.
TEST(CsgInfo, UsesTheScenesBrepKeysUnlessAFlagOverridesThem) {
    const std::filesystem::path dir = std::filesystem::path(SOLID_TEST_OUTPUT) / "csg_info_keys";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "scene.json") << R"({
      "version": 1,
      "cameras": [{"name": "main", "type": "perspective", "from": [0, 0, 6], "to": [0, 0, 0], "fov": 40}],
      "geometries": {
        "ball": {"type": "csg", "solid": {"type": "sphere", "radius": 0.5}, "representation": "brep", "brep_resolution": 20}
      },
      "nodes": [{"name": "b", "geometry": "ball"}]
    })";
    const auto voxelSize = [&](const std::string& flags) {
        const std::string out = run(std::string(CSG_INFO_BINARY) + " " + (dir / "scene.json").string() + " --resolution 32" + flags);
        const nlohmann::json solids = nlohmann::json::parse(out, nullptr, false);
        return solids.is_array() && solids.size() == 1 ? solids[0].at("brep").at("voxel_size").get<double>() : -1.0;
    };
    // The ball's bounds are 1 across: a resolution of N gives voxels of about 1 / N.
    const double fromScene = voxelSize(""), fromFlag = voxelSize(" --brep-resolution 40");
    ASSERT_GT(fromScene, 0.0);
    ASSERT_GT(fromFlag, 0.0);
    EXPECT_NEAR(fromScene / fromFlag, 2.0, 0.1) << "brep_resolution 20 in the scene, 40 on the command line";
}

}  // namespace

// The "subdivision" key of the mesh and character geometries, through the plugins loaded from the
// build tree (MESH_PLUGIN, CHARACTER_PLUGIN): OBJ polygons and crease tags as the cage, the
// character subdivided after skinning with one topology id, and the key's errors at their place.

#include <subdivision/subdivision.h>

#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/registry.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

const engine::Registry& registry() {
    static engine::Registry registry;
    static engine::PluginHost host(registry);
    static const bool loaded = [] {
        engine::registerBuiltinTypes(registry);
        for (const char* library : {MESH_PLUGIN, CHARACTER_PLUGIN})
            if (const engine::LoadResult result = host.load(library); !result.ok()) throw engine::Error(result.message);
        return true;
    }();
    (void)loaded;
    return registry;
}

class SubdivisionGeometry : public testing::Test {
protected:
    void SetUp() override {
        if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
        folder_ = fs::temp_directory_path() / ("subdivision_geometry_" + std::to_string(::getpid()));
        fs::create_directories(folder_);
    }
    void TearDown() override {
        std::error_code ignored;
        if (!folder_.empty()) fs::remove_all(folder_, ignored);
    }

    void write(const std::string& name, const std::string& text) const { std::ofstream(folder_ / name) << text; }

    std::shared_ptr<engine::Geometry> create(const std::string& json, const fs::path& baseDir) const {
        engine::BasicHostServices services(registry());
        const engine::Properties properties(engine::parseJson(json, "test.json"), "geometry", baseDir);
        auto geometry = std::static_pointer_cast<engine::Geometry>(registry().create(engine::Category::Geometry, properties, services));
        properties.checkAllUsed();
        return geometry;
    }

    // The column of `text` in a one-line JSON text, 1-based, as in "test.json:1:<column>".
    static std::string at(const std::string& json, const std::string& text) {
        return "test.json:1:" + std::to_string(json.find(text) + 1) + ": ";
    }

    // The first diagnostic of creating the geometry: "location: message".
    std::string error(const std::string& json, const fs::path& baseDir) const {
        try {
            create(json, baseDir);
        } catch (const engine::SceneError& e) {
            return e.diagnostics().at(0).loc.toString() + ": " + e.diagnostics().at(0).message;
        }
        return "";
    }

    fs::path folder_;
};

// The cube [-1, 1]^3 as six quads, with the top face's edges creased and its corners sharp (the
// tags of OpenSubdiv's OBJ convention, 0-based), and uvs per face.
const char* const kCreasedCube = R"(v -1 -1 -1
v 1 -1 -1
v -1 1 -1
v 1 1 -1
v -1 -1 1
v 1 -1 1
v -1 1 1
v 1 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
f 1/1 3/2 4/3 2/4
f 5/1 6/2 8/3 7/4
f 1/1 2/2 6/3 5/4
f 3/1 7/2 8/3 4/4
f 1/1 5/2 7/3 3/4
f 2/1 4/2 8/3 6/4
t crease 5/1/0 4 5 7 6 4 10
t corner 4/1/0 4 5 6 7 10
)";

TEST_F(SubdivisionGeometry, ObjPolygonsAndCreaseTagsAreTheCage) {
    write("cube.obj", kCreasedCube);
    const int level = 3;
    const auto shape = create(R"({"type": "mesh", "file": "cube.obj", "subdivision": {"scheme": "catmull_clark", "level": 3}})", folder_)
                           ->evaluate(0.0);
    const engine::TriangleMesh& mesh = *shape->triangles();
    // Six quads (not twelve triangles) refined: 6 * 4^3 quads.
    EXPECT_EQ(mesh.triangleCount(), 2u * 6u << (2 * level));
    EXPECT_EQ(mesh.uvs.size(), mesh.positions.size());
    // The crease chain 4-5-7-6-4 with sharp corners is the top square's outline: 4 * 2^3 refined
    // vertices on it (uv seams may copy some; count places).
    std::vector<glm::vec3> onOutline;
    for (const glm::vec3& p : mesh.positions) {
        const bool top = std::abs(p.z - 1.0f) < 1e-5f;
        const bool side = std::abs(std::abs(p.x) - 1.0f) < 1e-5f || std::abs(std::abs(p.y) - 1.0f) < 1e-5f;
        if (!top || !side) continue;
        bool seen = false;
        for (const glm::vec3& q : onOutline) seen |= glm::length(q - p) < 1e-6f;
        if (!seen) onOutline.push_back(p);
    }
    EXPECT_EQ(onOutline.size(), 4u << level);
    // The bottom, uncreased, is pulled in: nothing of it stays at z = -1.
    for (const glm::vec3& p : mesh.positions) ASSERT_GT(p.z, -1.0f + 1e-3f);
}

TEST_F(SubdivisionGeometry, KeyAndCageErrorsNameTheirPlace) {
    write("cube.obj", kCreasedCube);
    const std::string level7 = R"({"type": "mesh", "file": "cube.obj", "subdivision": {"level": 7}})";
    EXPECT_EQ(error(level7, folder_).rfind(at(level7, "7}"), 0), 0u) << error(level7, folder_);
    EXPECT_NE(error(R"({"type": "mesh", "file": "cube.obj", "subdivision": {"scheme": "loop"}})", folder_).find("catmull_clark"),
              std::string::npos);
    EXPECT_NE(error(R"({"type": "mesh", "file": "cube.obj", "subdivision": {"levels": 2}})", folder_).find("levels"), std::string::npos);
    EXPECT_NE(error(R"({"type": "mesh", "file": "cube.obj", "subdivision": {"surface": "exact"}})", folder_).find("\"limit\""),
              std::string::npos);
    const std::string notObject = R"({"type": "mesh", "file": "cube.obj", "subdivision": 2})";
    EXPECT_EQ(error(notObject, folder_).rfind(at(notObject, "2}"), 0), 0u) << error(notObject, folder_);
    const std::string fraction = R"({"type": "mesh", "file": "cube.obj", "subdivision": {"level": 2.5}})";
    EXPECT_EQ(error(fraction, folder_).rfind(at(fraction, "2.5"), 0), 0u) << error(fraction, folder_);

    write("bad_tag.obj", std::string(kCreasedCube) + "t crease 2/1/0 0 7 10\n");
    const std::string badTag = R"({"type": "mesh", "file": "bad_tag.obj", "subdivision": {}})";
    const std::string notEdge = error(badTag, folder_);
    EXPECT_EQ(notEdge.rfind(at(badTag, "\"bad_tag"), 0), 0u) << notEdge;
    EXPECT_NE(notEdge.find("is not an edge of the cage"), std::string::npos) << notEdge;
    write("bad_count.obj", std::string(kCreasedCube) + "t crease 2/1/0 0 1\n");
    EXPECT_NE(error(R"({"type": "mesh", "file": "bad_count.obj", "subdivision": {}})", folder_).find("bad_count.obj: line 21: tag \"crease\": expected 1 real numbers"),
              std::string::npos);
    write("bad_counts.obj", std::string(kCreasedCube) + "t crease 2/x 0 1 10\n");
    EXPECT_NE(error(R"({"type": "mesh", "file": "bad_counts.obj", "subdivision": {}})", folder_).find("line 21: tag \"crease\": \"2/x\" is not a count"),
              std::string::npos);
    write("pair.obj", std::string(kCreasedCube) + "t crease 2/1 0 1 10\n");  // a count pair, no strings
    EXPECT_EQ(error(R"({"type": "mesh", "file": "pair.obj", "subdivision": {"level": 1}})", folder_), "");
    write("negative.obj", std::string(kCreasedCube) + "t crease 2/1/0 0 1 -2\n");
    EXPECT_NE(error(R"({"type": "mesh", "file": "negative.obj", "subdivision": {}})", folder_).find("line 21: tag \"crease\": a sharpness is not finite"),
              std::string::npos);
    write("other_tag.obj", std::string(kCreasedCube) + "t interpolateboundary 1/1/0 1 -0.5\n");  // skipped with a warning
    EXPECT_EQ(error(R"({"type": "mesh", "file": "other_tag.obj", "subdivision": {"level": 1}})", folder_), "");
    write("far_vertex.obj", std::string(kCreasedCube) + "t corner 1/1/0 8 10\n");
    EXPECT_NE(error(R"({"type": "mesh", "file": "far_vertex.obj", "subdivision": {}})", folder_).find("line 21: tag \"corner\": vertex 8"),
              std::string::npos);
    write("points.obj", "v 0 0 0\nv 1 0 0\n");
    EXPECT_NE(error(R"({"type": "mesh", "file": "points.obj", "subdivision": {}})", folder_).find("no faces to subdivide"), std::string::npos);

    // A cage too big for the level: refused at the level before anything is refined. Cubes of
    // 6 quads are 6 * 4^5 * 8 = 49152 triangles at level 6; 86 cubes' 516 quads pass 2^22.
    std::string many;
    for (int c = 0; c < 86; ++c) {
        for (int i = 0; i < 8; ++i)
            many += "v " + std::to_string((i & 1) + 3 * c) + " " + std::to_string((i >> 1) & 1) + " " + std::to_string((i >> 2) & 1) + "\n";
        const int b = 8 * c;
        for (const auto& face : {std::array{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}})
            many += "f " + std::to_string(b + face[0]) + " " + std::to_string(b + face[1]) + " " + std::to_string(b + face[2]) + " " +
                    std::to_string(b + face[3]) + "\n";
    }
    write("many.obj", many);
    const std::string level6 = R"({"type": "mesh", "file": "many.obj", "subdivision": {"level": 6}})";
    const std::string tooBig = error(level6, folder_);
    EXPECT_EQ(tooBig.rfind(at(level6, "6}"), 0), 0u) << tooBig;
    EXPECT_NE(tooBig.find("4227072 triangles"), std::string::npos) << tooBig;
    EXPECT_EQ(error(R"({"type": "mesh", "file": "many.obj", "subdivision": {"level": 2}})", folder_), "");
    // The limit surface is allowed a quarter: 4227072 / 4 triangles pass at level 5 (1056768) only
    // in the refined surface's budget.
    EXPECT_NE(error(R"({"type": "mesh", "file": "many.obj", "subdivision": {"level": 5, "surface": "limit"}})", folder_)
                  .find("1056768 triangles from this cage of 516 faces, more than the 1048576 allowed on the limit surface"),
              std::string::npos);
}

// The character subdivides its skinned triangles every frame: the same topology at every time,
// the surface of the frame's cage (inside its bounding box), moving with the animation.
TEST_F(SubdivisionGeometry, CharacterIsSubdividedAfterSkinning) {
    const fs::path data = fs::path(ENGINE_SOURCE_DIR) / "tests/character/data/RiggedSimple";
    const auto plain = create(R"({"type": "character", "file": "RiggedSimple.gltf"})", data);
    const auto smooth = create(R"({"type": "character", "file": "RiggedSimple.gltf", "subdivision": {"level": 2}})", data);
    ASSERT_TRUE(smooth->isAnimated());
    const auto cage0 = plain->evaluate(0.0), cage1 = plain->evaluate(1.0);
    const auto frame0 = smooth->evaluate(0.0), frame1 = smooth->evaluate(1.0);
    EXPECT_NE(frame0->topologyId(), 0u);
    EXPECT_EQ(frame0->topologyId(), frame1->topologyId());
    const engine::TriangleMesh &a = *frame0->triangles(), &b = *frame1->triangles();
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.triangleCount(), subdivision::refinedTriangleCount(subdivision::cageFromTriangles(*cage0->triangles()), 2));
    EXPECT_GT(a.triangleCount(), cage0->triangles()->triangleCount());
    // The convex hull property, frame by frame, against the unsubdivided character's frame.
    for (const auto& [frame, cage] : {std::pair{frame0, cage0}, {frame1, cage1}}) {
        const engine::Bounds3 hull = cage->bounds();
        for (const glm::vec3& p : frame->triangles()->positions)
            for (int axis = 0; axis < 3; ++axis) {
                ASSERT_GE(p[axis], hull.lower[axis] - 1e-4f);
                ASSERT_LE(p[axis], hull.upper[axis] + 1e-4f);
            }
    }
    float moved = 0.0f;
    for (std::size_t v = 0; v < a.positions.size(); ++v) moved = std::max(moved, glm::length(a.positions[v] - b.positions[v]));
    EXPECT_GT(moved, 1e-2f);

    // On the limit surface: the same topology, other positions, inside the same hull.
    const auto limit = create(R"({"type": "character", "file": "RiggedSimple.gltf", "subdivision": {"level": 2, "surface": "limit"}})", data);
    const auto limit1 = limit->evaluate(1.0);
    EXPECT_EQ(limit1->triangles()->indices, b.indices);
    EXPECT_NE(limit1->triangles()->positions, b.positions);
    const engine::Bounds3 hull = cage1->bounds();
    for (const glm::vec3& p : limit1->triangles()->positions)
        for (int axis = 0; axis < 3; ++axis) {
            ASSERT_GE(p[axis], hull.lower[axis] - 1e-4f);
            ASSERT_LE(p[axis], hull.upper[axis] + 1e-4f);
        }
}

TEST_F(SubdivisionGeometry, CharacterCageTooBigIsRefusedAtTheLevel) {
    const fs::path data = fs::path(ENGINE_SOURCE_DIR) / "scenes/characters/CesiumMan";
    const std::string json = R"({"type": "character", "file": "CesiumMan.gltf", "subdivision": {"level": 6}})";
    const std::string message = error(json, data);
    EXPECT_EQ(message.rfind(at(json, "6}"), 0), 0u) << message;
    EXPECT_NE(message.find("more than the 4194304 allowed"), std::string::npos) << message;
}

}  // namespace

// The csg geometry's "representation" option: the renderer draws either the exact CSG ray
// tracing or the solid's B-rep mesh, and the two images agree. For every CSG golden scene the
// masks (pixel-centre camera rays that hit the solids) of the two representations differ in at
// most 0.5% of the pixels, and where both hit, the B-rep's per-face materials show the same
// albedo as the tree's.

#include <render_support.h>

#include <csg/scene_solids.h>

#include <engine/error.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <ostream>
#include <set>
#include <utility>
#include <string>

namespace {

const std::filesystem::path kGoldenDir = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden";

// The golden scene with every csg geometry in the given representation, and only the nodes
// that place csg geometry (a backdrop would fill the mask whatever the solids look like).
std::string sceneWithRepresentation(const std::string& sceneName, const std::string& representation,
                                    int brepResolution) {
    std::ifstream file(kGoldenDir / (sceneName + ".json"));
    nlohmann::json scene = nlohmann::json::parse(file);
    std::set<std::string> csgGeometries;
    for (auto& [name, geometry] : scene["geometries"].items())
        if (geometry.value("type", "") == "csg") {
            geometry["representation"] = representation;
            if (representation == "brep") geometry["brep_resolution"] = brepResolution;
            csgGeometries.insert(name);
        }
    nlohmann::json nodes = nlohmann::json::array();
    for (const nlohmann::json& node : scene["nodes"])
        if (csgGeometries.count(node.value("geometry", ""))) nodes.push_back(node);
    scene["nodes"] = nodes;
    for (auto it = scene["geometries"].begin(); it != scene["geometries"].end();)
        it = csgGeometries.count(it.key()) ? std::next(it) : scene["geometries"].erase(it);
    return scene.dump();
}

struct Rendered {
    engine::Image mask;
    engine::Image albedo;
};

Rendered render(const std::string& sceneName, const std::string& representation, int brepResolution) {
    const auto scene = engine_test::loadSceneText(sceneWithRepresentation(sceneName, representation, brepResolution),
                                                  sceneName + "-" + representation);
    engine::RenderSettings settings = scene->settings;
    settings.samplesPerPixel = 1;  // the mask comes from pixel-centre rays; one sample is enough
    settings.integrator = engine::RenderObjectChoice("normals");  // the colour is not compared: the cheapest
    const engine::RenderResult result = engine_test::renderScene(*scene, settings, {engine::Aov::Albedo}, true);
    return {result.mask, result.aovs.at(0).second};
}

struct GoldenScene {
    std::string name;
    // The level-set resolution for the curved solids (voxels along the longest side): the
    // machined part's small holes and chamfers need finer voxels than the default 96 for its
    // silhouettes to stay within 0.5%.
    int brepResolution;
};

void PrintTo(const GoldenScene& scene, std::ostream* os) { *os << scene.name << " at brep_resolution " << scene.brepResolution; }

class CsgRepresentation : public testing::TestWithParam<GoldenScene> {};

// Whether the pixel and its four neighbours show the same albedo: away from material
// boundaries, where a sub-pixel shift of the boundary cannot change the pixel's material.
bool awayFromMaterialBoundary(const engine::Image& albedo, int x, int y) {
    const auto* centre = albedo.at(x, y);
    for (const auto& [dx, dy] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= albedo.width || ny >= albedo.height) return false;
        for (int c = 0; c < 3; ++c)
            if (std::abs(albedo.at(nx, ny)[c] - centre[c]) > 0.05f) return false;
    }
    return true;
}

TEST_P(CsgRepresentation, BrepMeshMaskAgreesWithExactRayTracing) {
    const Rendered exact = render(GetParam().name, "exact", GetParam().brepResolution);
    const Rendered brep = render(GetParam().name, "brep", GetParam().brepResolution);
    ASSERT_EQ(exact.mask.width, brep.mask.width);
    ASSERT_EQ(exact.mask.height, brep.mask.height);
    const std::size_t pixels = std::size_t(exact.mask.width) * std::size_t(exact.mask.height);
    std::size_t covered = 0, maskDiffers = 0, bothCovered = 0, albedoDiffers = 0;
    for (int y = 0; y < exact.mask.height; ++y)
        for (int x = 0; x < exact.mask.width; ++x) {
            const bool inExact = exact.mask.at(x, y)[0] > 0.5f;
            const bool inBrep = brep.mask.at(x, y)[0] > 0.5f;
            covered += inExact;
            maskDiffers += inExact != inBrep;
            if (!(inExact && inBrep && awayFromMaterialBoundary(exact.albedo, x, y))) continue;
            ++bothCovered;
            float difference = 0.0f;
            for (int c = 0; c < 3; ++c)
                difference = std::max(difference, std::abs(exact.albedo.at(x, y)[c] - brep.albedo.at(x, y)[c]));
            albedoDiffers += difference > 0.05f;
        }
    // The test means something only if the solids fill a fair part of the image.
    EXPECT_GT(covered, pixels / 20);
    EXPECT_LE(double(maskDiffers), 0.005 * double(pixels)) << maskDiffers << " of " << pixels << " pixels differ";
    // Materials, away from their boundaries (which the level set moves by a fraction of a voxel).
    EXPECT_LE(double(albedoDiffers), 0.01 * double(bothCovered))
        << albedoDiffers << " of " << bothCovered << " covered pixels away from material boundaries show another material";
}

INSTANTIATE_TEST_SUITE_P(GoldenScenes, CsgRepresentation,
                         testing::Values(GoldenScene{"csg-notes", 96}, GoldenScene{"csg-machined-part", 192},
                                         GoldenScene{"csg-glass-lens", 96}),
                         [](const testing::TestParamInfo<GoldenScene>& info) {
                             std::string name = info.param.name;
                             for (char& c : name)
                                 if (c == '-') c = '_';
                             return name;
                         });

// Mistakes in the option are scene errors at the key.
TEST(CsgRepresentationErrors, BadKeysAndFailedConversionsAreLocated) {
    const std::string prefix = R"({"version": 1, "geometries": {"part": {"type": "csg", )";
    const std::string suffix = R"(}}, "nodes": [{"name": "part", "geometry": "part"}]})";
    const auto expectError = [&](const std::string& keys, const std::string& needle) {
        try {
            engine_test::loadSceneText(prefix + keys + suffix, "csg_representation_error");
            ADD_FAILURE() << "no error for " << keys;
        } catch (const engine::SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    const std::string box = R"("solid": {"type": "box"})";
    expectError(box + R"(, "representation": "mesh")", "geometries.part.representation");
    expectError(box + R"(, "representation": "brep", "brep_resolution": 2)", "geometries.part.brep_resolution");
    expectError(box + R"(, "representation": "brep", "brep_adaptivity": 2)", "geometries.part.brep_adaptivity");
    // A B-rep option without the B-rep representation is a key nobody reads.
    expectError(box + R"(, "brep_resolution": 64)", "brep_resolution");
    // A box minus itself has no boundary.
    expectError(R"("solid": {"op": "difference", "operands": [{"type": "box"}, {"type": "box"}]},
                   "representation": "brep")",
                "geometries.part.representation: cannot build the B-rep");
    // The exact method cannot represent a sphere.
    expectError(R"("solid": {"type": "sphere"}, "representation": "brep", "brep_method": "exact")",
                "geometries.part.representation: cannot build the B-rep");
}

// Tools that read the trees of a scene (csg-info) accept the rendering keys.
TEST(CsgRepresentationErrors, SceneSolidsAcceptTheRenderingKeys) {
    const std::filesystem::path dir = engine_test::testOutputFolder("csg_representation_solids");
    const std::filesystem::path file = dir / "brep.json";
    std::ofstream(file) << R"({"version": 1, "geometries": {"part": {"type": "csg", "solid": {"type": "sphere"},
        "representation": "brep", "brep_method": "level_set", "brep_resolution": 32}},
        "nodes": [{"name": "part", "geometry": "part"}]})";
    const std::vector<csg::NamedSolid> solids = csg::loadSceneSolids(file);
    ASSERT_EQ(solids.size(), 1u);
    EXPECT_EQ(solids[0].name, "part");
}

}  // namespace

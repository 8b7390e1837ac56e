// The scene loader against fake types: what a valid file turns into, and the located,
// collected errors of broken ones. tests/scene_errors holds the data-driven error cases.

#include <engine/scene_loader.h>

#include "expect_contains.h"
#include "scene_fakes.h"

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace engine;
using namespace scene_fakes;

namespace {

// A scratch folder per test, removed afterwards.
class LoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / (std::string("engine_loader_") + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const std::string& text) {
        const fs::path path = dir_ / name;
        fs::create_directories(path.parent_path());
        std::ofstream(path) << text;
        return path;
    }
    std::unique_ptr<Scene> load(const std::string& text) { return loadScene(write("scene.json", text), registry_); }
    // The max_depth the (fake) integrator chosen by the settings was made with.
    int maxDepthOf(const RenderSettings& settings) {
        BasicHostServices services(registry_);
        const auto integrator = std::static_pointer_cast<FakeIntegrator>(
            registry_.create(Category::Integrator, settings.integrator.type, *settings.integrator.parameters, services));
        return integrator->maxDepth;
    }
    std::string errorOfFile(const fs::path& path) {
        try {
            loadScene(path, registry_);
        } catch (const SceneError& e) {
            return e.what();
        }
        ADD_FAILURE() << "no SceneError for " << path;
        return {};
    }
    std::string errorOf(const std::string& text) { return errorOfFile(write("scene.json", text)); }

    Registry registry_ = makeFakeRegistry();
    fs::path dir_;
};


const char* kFullScene = R"({
  "version": 1,
  "render": {"width": 320, "height": 200, "spp": 4, "integrator": {"type": "path", "max_depth": 3},
             "filter": "box", "filter_radius": 0.5, "camera": "side", "fps": 30, "frames": [2, 9]},
  "textures": {"tiles": {"type": "checker", "a": [1, 0, 0]}},
  "materials": {"red": {"type": "diffuse", "albedo": "tiles"},
                "shiny": {"type": "mirror"}},
  "geometries": {"ball": {"type": "sphere", "radius": 2}},
  "cameras": [{"name": "main", "type": "pinhole"},
              {"name": "side", "node": "rig", "type": "pinhole", "fov": 30}],
  "lights": [{"type": "point", "position": [0, 5, 0]}],
  "environment": {"type": "constant", "color": 0.1},
  "nodes": [
    {"name": "group", "translate": [1, 0, 0], "scale": 2, "children": [
      {"name": "a", "geometry": "ball", "material": "red", "rotate": [0, 90, 0]},
      {"name": "b", "geometry": {"type": "sphere"}, "material": [{"type": "mirror"}, "red"],
       "rotate": {"axis": [0, 0, 1], "angle": 180}, "visible": false}
    ]},
    {"name": "rig", "animation": {
      "translation": {"keys": [{"time": 0, "value": [0, 0, 0]}, {"time": 2, "value": [4, 0, 0]}]},
      "rotation": {"interpolation": "step", "keys": [{"time": 0, "value": [0, 0, 0]}, {"time": 1, "value": {"axis": [0, 1, 0], "angle": 90}}]},
      "scale": {"interpolation": "smooth", "keys": [{"time": 0, "value": 1}, {"time": 1, "value": [1, 2, 3]}]}
    }}
  ]
})";

}  // namespace

TEST_F(LoaderTest, LoadsEverySection) {
    auto scene = load(kFullScene);
    const RenderSettings& s = scene->settings;
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    EXPECT_EQ(s.samplesPerPixel, 4);
    EXPECT_EQ(s.integrator.type, "path");
    EXPECT_EQ(maxDepthOf(s), 3);
    EXPECT_EQ(s.filter, PixelFilter::Box);
    EXPECT_FLOAT_EQ(s.filterRadius, 0.5f);
    EXPECT_EQ(s.accelerator.type, "embree");
    EXPECT_EQ(s.camera, "side");
    EXPECT_DOUBLE_EQ(s.framesPerSecond, 30.0);
    EXPECT_EQ(s.frameStart, 2);
    EXPECT_EQ(s.frameEnd, 9);

    ASSERT_EQ(scene->nodes.size(), 4u);  // depth first: group, a, b, rig
    EXPECT_EQ(scene->roots, (std::vector<int>{0, 3}));
    EXPECT_EQ(scene->nodes[0].children, (std::vector<int>{1, 2}));
    EXPECT_EQ(scene->nodes[2].parent, 0);
    EXPECT_EQ(scene->nodes[0].transform.scale, glm::vec3(2.0f));
    EXPECT_FALSE(scene->nodes[2].visible);
    ASSERT_EQ(scene->geometries.size(), 2u);  // "ball" and b's inline sphere
    EXPECT_EQ(scene->geometryNames[0], "ball");
    EXPECT_EQ(scene->nodes[1].geometry, 0);
    EXPECT_EQ(scene->nodes[2].geometry, 1);
    EXPECT_FLOAT_EQ(static_cast<const FakeSphere&>(*scene->geometries[0]).radius, 2.0f);
    ASSERT_EQ(scene->nodes[2].materials.size(), 2u);
    EXPECT_EQ(scene->nodes[2].materials[1], scene->nodes[1].materials[0]);  // both "red"
    // "red" got the named texture.
    auto red = std::static_pointer_cast<const FakeMaterial>(scene->nodes[1].materials[0]);
    EXPECT_EQ(red->albedoTexture->average(), glm::vec3(1, 0, 0));
    ASSERT_NE(scene->defaultMaterial, nullptr);

    // Rotations: Euler degrees and axis/angle.
    const glm::vec3 x = scene->nodes[1].transform.rotation * glm::vec3(1, 0, 0);
    EXPECT_NEAR(x.z, -1.0f, 1e-6f);  // 90 degrees about y takes +x to -z
    const glm::vec3 y = scene->nodes[2].transform.rotation * glm::vec3(0, 1, 0);
    EXPECT_NEAR(y.y, -1.0f, 1e-6f);

    const auto& animation = scene->nodes[3].animation;
    ASSERT_EQ(animation.translation.keys.size(), 2u);
    EXPECT_EQ(animation.translation.evaluate(1.0), glm::vec3(2, 0, 0));
    EXPECT_EQ(animation.rotation.interpolation, Interpolation::Step);
    EXPECT_EQ(animation.scale.interpolation, Interpolation::Smooth);
    EXPECT_EQ(animation.scale.keys[1].value, glm::vec3(1, 2, 3));
    EXPECT_TRUE(scene->isAnimated());

    ASSERT_EQ(scene->cameras.size(), 2u);
    EXPECT_EQ(scene->cameras[1].name, "side");
    EXPECT_EQ(scene->cameras[1].node, 3);
    EXPECT_FLOAT_EQ(static_cast<const FakeCamera&>(*scene->cameras[1].camera).fov, 30.0f);
    ASSERT_EQ(scene->lights.size(), 1u);
    ASSERT_NE(scene->environment, nullptr);

    // The whole chain works: evaluate picks "side" and follows the rig's animation.
    const EvaluatedScene evaluated = scene->evaluate(1.0);
    EXPECT_EQ(evaluated.camera, scene->cameras[1].camera.get());
    EXPECT_EQ(glm::vec3(evaluated.worldFromCamera[3]), glm::vec3(2, 0, 0));
    ASSERT_EQ(evaluated.instances.size(), 1u);  // b is hidden
    EXPECT_EQ(evaluated.instances[0].objectId, 2u);
    EXPECT_EQ(evaluated.lights.size(), 2u);
}

TEST_F(LoaderTest, DefaultsForAMinimalFile) {
    auto scene = load(R"({"version": 1})");
    EXPECT_EQ(scene->settings.width, 640);
    EXPECT_EQ(scene->settings.height, 480);
    EXPECT_EQ(scene->settings.samplesPerPixel, 16);
    EXPECT_EQ(scene->settings.integrator.type, "path");
    EXPECT_FALSE(scene->settings.integrator.parameters);  // the defaults
    EXPECT_EQ(scene->settings.filter, PixelFilter::Gaussian);
    EXPECT_TRUE(scene->nodes.empty());
    EXPECT_EQ(scene->file, dir_ / "scene.json");
}

TEST_F(LoaderTest, IntegratorIsANameOrAnObjectOfItsOwnKeys) {
    const auto named = load(R"({"version": 1, "render": {"integrator": "normals"}})");
    EXPECT_EQ(named->settings.integrator.type, "normals");
    const auto object = load(R"({"version": 1, "render": {"integrator": {"type": "path", "max_depth": 2}}})");
    EXPECT_EQ(object->settings.integrator.type, "path");
    EXPECT_EQ(maxDepthOf(object->settings), 2);
    const auto accelerator = load(R"({"version": 1, "render": {"accelerator": {"type": "embree"}}})");
    EXPECT_EQ(accelerator->settings.accelerator.type, "embree");
}

TEST_F(LoaderTest, RenderMaxDepthIsAnAliasOfTheIntegratorsMaxDepth) {
    const auto named = load(R"({"version": 1, "render": {"max_depth": 5, "integrator": "path"}})");
    EXPECT_EQ(maxDepthOf(named->settings), 5);
    const auto object = load(R"({"version": 1, "render": {"max_depth": 6, "integrator": {"type": "path"}}})");
    EXPECT_EQ(maxDepthOf(object->settings), 6);
    const auto byDefault = load(R"({"version": 1, "render": {"max_depth": 7}})");
    EXPECT_EQ(byDefault->settings.integrator.type, "path");
    EXPECT_EQ(maxDepthOf(byDefault->settings), 7);
}

TEST_F(LoaderTest, IncludesAppendAndResolveAcrossFiles) {
    write("lib/materials.json", R"({"materials": {"blue": {"type": "diffuse", "albedo": [0, 0, 1]}},
                                   "include": ["shapes.json"]})");
    write("lib/shapes.json", R"({"geometries": {"pebble": {"type": "sphere", "radius": 0.1}},
                                "nodes": [{"name": "extra"}]})");
    auto scene = load(R"({"version": 1, "include": ["lib/materials.json", "lib/shapes.json"],
                          "nodes": [{"name": "n", "geometry": "pebble", "material": "blue"}]})");
    ASSERT_EQ(scene->nodes.size(), 2u);
    EXPECT_EQ(scene->nodes[0].name, "n");
    EXPECT_EQ(scene->nodes[1].name, "extra");  // included nodes are appended
    EXPECT_EQ(scene->nodes[0].geometry, 0);
    ASSERT_EQ(scene->nodes[0].materials.size(), 1u);
}

TEST_F(LoaderTest, DuplicateNameAcrossFilesNamesTheFirst) {
    write("other.json", "{\n  \"materials\": {\"red\": {\"type\": \"mirror\"}}\n}");
    const std::string message =
        errorOf("{\"version\": 1, \"include\": [\"other.json\"],\n \"materials\": {\"red\": {\"type\": \"mirror\"}}}");
    EXPECT_CONTAINS(message, "other.json:2:17: materials.red: duplicate name \"red\"; first defined at ");
    EXPECT_CONTAINS(message, "scene.json:2:16");
}

TEST_F(LoaderTest, RenderOnlyInMainFile) {
    write("other.json", R"({"render": {"spp": 2}})");
    EXPECT_CONTAINS(errorOf(R"({"version": 1, "include": ["other.json"]})"), "'render' is only allowed in the main scene file");
}

TEST_F(LoaderTest, InlineTextureAndTextureErrors) {
    auto scene = load(R"({"version": 1, "materials": {"m": {"type": "diffuse", "albedo": {"type": "checker", "a": 0.25}}}})");
    EXPECT_EQ(scene->defaultMaterial != nullptr, true);
    EXPECT_CONTAINS(errorOf(R"({"version": 1, "materials": {"m": {"type": "diffuse", "albedo": "tils"}},
                                "textures": {"tiles": {"type": "checker"}}})"),
                    "materials.m.albedo: unknown texture \"tils\"; the scene's textures are: tiles (did you mean 'tiles'?)");
    EXPECT_CONTAINS(errorOf(R"({"version": 1, "materials": {"m": {"type": "diffuse", "albedo": -1}}})"),
                    "materials.m.albedo: colour components must be >= 0, got -1");
    // A texture referring to itself through another one.
    EXPECT_CONTAINS(errorOf(R"({"version": 1, "textures": {"a": {"type": "mix", "of": "b"}, "b": {"type": "mix", "of": "a"}}})"),
                    "refers to itself");
}

TEST_F(LoaderTest, FailedEntryIsNotReportedAgainWhereUsed) {
    const std::string message = errorOf(R"({"version": 1,
        "materials": {"bad": {"type": "diffuse", "albdo": 1}},
        "nodes": [{"name": "n", "material": "bad"}]})");
    EXPECT_CONTAINS(message, "materials.bad.albdo: unknown key 'albdo' (did you mean 'albedo'?)");
    EXPECT_EQ(message.find("nodes[0]"), std::string::npos) << message;
}

TEST_F(LoaderTest, BadKeysInAnimationDoNotHideOtherErrors) {
    const std::string message = errorOf(R"({"version": 1, "nodes": [{"name": "n", "animation": {"translation": {
        "keys": [{"time": 0, "value": [0, 0]}, {"time": 1, "value": [1, 1, 1], "tim": 3}]}}}]})");
    EXPECT_CONTAINS(message, "nodes[0].animation.translation.keys[0].value: expected an array of 3 numbers");
    EXPECT_CONTAINS(message, "nodes[0].animation.translation.keys[1].tim: unknown key 'tim'");
}

TEST_F(LoaderTest, ErrorCapStopsAtFifty) {
    std::string nodes;
    for (int i = 0; i < 80; ++i) nodes += std::string(i ? "," : "") + "{\"name\": \"n" + std::to_string(i) + "\", \"scale\": 0}";
    try {
        load("{\"version\": 1, \"nodes\": [" + nodes + "]}");
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.diagnostics().size(), DiagnosticSink::kDefaultCap + 1);
        EXPECT_CONTAINS(e.diagnostics().back().message, "too many errors");
    }
}

TEST_F(LoaderTest, NoDiffuseTypeMeansNoDefaultMaterial) {
    Registry bare;
    addType(bare, Category::Integrator, "path", [](const Properties&, HostServices&) { return nullptr; });
    addType(bare, Category::Accelerator, "embree", [](const Properties&, HostServices&) { return nullptr; });
    auto scene = loadScene(write("scene.json", R"({"version": 1})"), bare);
    EXPECT_EQ(scene->defaultMaterial, nullptr);
}

TEST_F(LoaderTest, ReadsTheShutterInFramesAndTheMotionSteps) {
    const auto closed = load(R"({"version": 1})");
    EXPECT_FALSE(closed->settings.shutter.isOpen());
    EXPECT_EQ(closed->settings.motionSteps, 2);
    const auto open = load(R"({"version": 1, "render": {"shutter": [-0.25, 0.25], "motion_steps": 5}})");
    EXPECT_EQ(open->settings.shutter, (Shutter{-0.25, 0.25}));
    EXPECT_EQ(open->settings.motionSteps, 5);
}

// ---- tests/scene_errors: one malformed file per case, with the substrings its error must contain.

namespace {

fs::path errorCaseDir() { return fs::path(ENGINE_SOURCE_DIR) / "tests" / "scene_errors"; }

std::vector<std::string> errorCases() {
    std::vector<std::string> cases;
    for (const auto& entry : fs::directory_iterator(errorCaseDir()))
        if (entry.path().extension() == ".json") cases.push_back(entry.path().stem().string());
    std::sort(cases.begin(), cases.end());
    return cases;
}

class SceneErrorCase : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(SceneErrorCase, ReportsExpectedText) {
    const fs::path json = errorCaseDir() / (GetParam() + ".json");
    const fs::path expectedFile = errorCaseDir() / (GetParam() + ".expected");
    std::ifstream in(expectedFile);
    ASSERT_TRUE(in) << "missing " << expectedFile;
    std::vector<std::string> expected;
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) expected.push_back(line);
    ASSERT_FALSE(expected.empty()) << expectedFile << " lists nothing";

    Registry registry = makeFakeRegistry();
    try {
        loadScene(json, registry);
        FAIL() << json << " loaded without error";
    } catch (const SceneError& e) {
        for (const std::string& text : expected) EXPECT_CONTAINS(e.what(), text);
    }
}

INSTANTIATE_TEST_SUITE_P(Files, SceneErrorCase, ::testing::ValuesIn(errorCases()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(SceneErrorCases, ThereAreAtLeastTwentyFive) { EXPECT_GE(errorCases().size(), 25u); }

// The "character" geometry through the plugin: import of the three glTF containers, the broken
// files of data/broken (each an error naming the file and the element), weight normalisation,
// scene-key errors, blending of the Fox's clips, and rendering in Embree with a refit per frame.

#include "character_test_support.h"
#include "render_support.h"

#include <gltf_import.h>

#include <engine/render.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <fstream>

namespace {

std::string characterJson(const std::string& file, const std::string& extra = "") {
    return R"({"type": "character", "file": ")" + file + "\"" + extra + "}";
}

std::vector<glm::vec3> positionsAt(const engine::Geometry& geometry, double time) { return geometry.evaluate(time)->triangles()->positions; }

// The message of the error creating the geometry, or "" if it was created.
std::string creationError(const std::string& json) {
    try {
        character_test::createCharacter(json);
    } catch (const engine::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(CharacterImport, ReadsEmbeddedExternalAndBinaryGltf) {
    struct Case {
        const char* file;
        std::size_t vertices;
        bool animated;
    };
    for (const Case& c : {Case{"SimpleSkin/SimpleSkin.gltf", 10, true}, Case{"AnimatedMorphCube/AnimatedMorphCube.gltf", 24, true},
                          Case{"RiggedFigure/RiggedFigure.glb", 370, true}, Case{"Fox/Fox.glb", 1728, true}}) {
        const auto geometry = character_test::createCharacter(characterJson(c.file));
        const auto shape = geometry->evaluate(0.25);
        ASSERT_NE(shape->triangles(), nullptr) << c.file;
        EXPECT_EQ(shape->triangles()->positions.size(), c.vertices) << c.file;
        EXPECT_NO_THROW(engine::validateMesh(*shape->triangles(), c.file));
        EXPECT_EQ(geometry->isAnimated(), c.animated) << c.file;
        EXPECT_FALSE(shape->materials.empty()) << c.file;
    }
}

TEST(CharacterImport, BrokenFilesAreErrorsNamingTheFileAndTheElement) {
    struct Case {
        const char* file;
        const char* element;
    };
    for (const Case& c : {Case{"bad_json.gltf", "not a valid glTF"}, Case{"truncated_buffer.gltf", "truncated.bin"},
                          Case{"accessor_out_of_range.gltf", "POSITION (accessor 1): 100 elements"},
                          Case{"joint_past_skin.gltf", "JOINTS_0: vertex 0 names joint 1, past the skin's 1 joints"},
                          Case{"nan_key.gltf", "animation 0 sampler 0 input: key 3 has a time that is not finite"}}) {
        const std::string message = creationError(characterJson("broken/" + std::string(c.file)));
        EXPECT_NE(message.find(c.file), std::string::npos) << message;
        EXPECT_NE(message.find(c.element), std::string::npos) << message;
        EXPECT_NE(message.find("geometry.file"), std::string::npos) << "located at the scene key: " << message;
    }
}

TEST(CharacterImport, WeightsAreRenormalisedAndWeightlessVerticesFollowTheirNode) {
    const auto original = character_test::createCharacter(characterJson("SimpleSkin/SimpleSkin.gltf"));
    const auto quarter = character_test::createCharacter(characterJson("variants/quarter_weights.gltf"));
    const auto weightless = character_test::createCharacter(characterJson("variants/zero_weight_vertex.gltf"));
    for (double time : {0.0, 1.2, 2.4}) {
        const auto expected = positionsAt(*original, time), renormalised = positionsAt(*quarter, time), moved = positionsAt(*weightless, time);
        for (std::size_t v = 0; v < expected.size(); ++v) {
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(renormalised[v][c], expected[v][c], 1e-6f) << "vertex " << v;
            if (v > 0) {
                EXPECT_EQ(moved[v], expected[v]) << "vertex " << v;
            }
        }
        // Vertex 0 rests at (-0.5, 0, 0); its node is translated by (3, 0, 0) and not animated.
        EXPECT_EQ(moved[0], glm::vec3(2.5f, 0.0f, 0.0f)) << "t = " << time;
    }
}

TEST(CharacterGeometry, SceneKeyErrorsNameTheKeyAndTheChoices) {
    const std::string unknown = creationError(characterJson("Fox/Fox.glb", R"(, "animation": "Gallop")"));
    EXPECT_NE(unknown.find("geometry.animation"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("\"Survey\", \"Walk\", \"Run\""), std::string::npos) << unknown;
    EXPECT_NE(creationError(characterJson("Fox/Fox.glb", R"(, "animation": 3)")).find("no clip 3 in"), std::string::npos);
    EXPECT_NE(creationError(characterJson("Fox/Fox.glb", R"(, "animation": 1e300)")).find("geometry.animation"), std::string::npos);
    EXPECT_NE(creationError(characterJson("Fox/Fox.glb", R"(, "animation": "7")")).find("no clip \"7\""), std::string::npos);
    EXPECT_NE(creationError(characterJson("Fox/Fox.glb", R"(, "blend_with": "Run", "blend": 1.5)")).find("geometry.blend"), std::string::npos);
    EXPECT_NE(creationError(characterJson("Fox/Fox.glb", R"(, "speeed": 2)")).find("speed"), std::string::npos);
}

TEST(CharacterGeometry, ClipsPlayByNameOrIndexAndLoop) {
    const auto byName = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk")"));
    const auto byIndex = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": 1)"));
    const auto survey = character_test::createCharacter(characterJson("Fox/Fox.glb"));
    EXPECT_EQ(positionsAt(*byName, 0.3), positionsAt(*byIndex, 0.3));
    EXPECT_NE(positionsAt(*byName, 0.3), positionsAt(*survey, 0.3));
    EXPECT_NE(positionsAt(*byName, 0.3), positionsAt(*byName, 0.5));
    const auto slow = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk", "speed": 0.5)"));
    EXPECT_EQ(positionsAt(*slow, 0.6), positionsAt(*byName, 0.3));
}

TEST(CharacterGeometry, BlendEndsReproduceEachClipAndCrossFadesGoFromOneToTheOther) {
    const auto walk = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk")"));
    const auto run = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Run")"));
    // Unsynchronised ends are the clips bit for bit; synchronised ones sample the same cycle
    // through the phase, equal up to rounding of the time.
    const auto atZero = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk", "blend_with": "Run", "blend": 0, "sync": false)"));
    const auto atOne = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk", "blend_with": "Run", "blend": 1, "sync": false)"));
    const auto syncedOne = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk", "blend_with": "Run", "blend": 1)"));
    const auto fade = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk", "blend_with": "Run", "crossfade": [0.5, 0.4])"));
    const auto half = character_test::createCharacter(characterJson("Fox/Fox.glb", R"(, "animation": "Walk", "blend_with": "Run", "blend": 0.5)"));
    for (double t : {0.2, 0.45, 1.3}) {
        EXPECT_EQ(positionsAt(*atZero, t), positionsAt(*walk, t));
        EXPECT_EQ(positionsAt(*atOne, t), positionsAt(*run, t));
        const auto synced = positionsAt(*syncedOne, t), expected = positionsAt(*run, t);
        for (std::size_t v = 0; v < expected.size(); v += 97)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(synced[v][c], expected[v][c], 1e-3f) << "vertex " << v;
        const auto between = positionsAt(*half, t);
        EXPECT_NE(between, positionsAt(*walk, t));
        EXPECT_NE(between, expected);
    }
    EXPECT_EQ(positionsAt(*fade, 0.4), positionsAt(*walk, 0.4));
    EXPECT_EQ(positionsAt(*fade, 1.0), positionsAt(*run, 1.0));
    EXPECT_NE(positionsAt(*fade, 0.7), positionsAt(*walk, 0.7));
    EXPECT_NE(positionsAt(*fade, 0.7), positionsAt(*run, 0.7));
}

TEST(CharacterGeometry, RendersInEmbreeAndIsRefittedFromFrameToFrame) {
    const auto folder = engine_test::testOutputFolder("character");
    const std::filesystem::path scene = folder / "fox_frames.json";
    std::ofstream(scene) << R"({"version": 1,
      "render": {"width": 24, "height": 24, "spp": 1, "integrator": "normals", "fps": 10},
      "geometries": {"fox": {"type": "character", "file": ")"
                         << character_test::dataFile("Fox/Fox.glb").string() << R"(", "animation": "Run"}},
      "cameras": [{"name": "side", "type": "perspective", "from": [220, 40, -10], "to": [0, 40, -10], "fov": 40}],
      "nodes": [{"name": "fox", "geometry": "fox"}]})";
    const auto loaded = engine::loadScene(scene, character_test::registry());
    engine::Renderer renderer(*loaded, character_test::registry());
    engine::RenderRequest request;
    request.settings = loaded->settings;
    request.mask = true;
    double firstCoverage = 0.0;
    std::vector<float> firstMask;
    bool changed = false;
    for (int frame = 0; frame < 3; ++frame) {
        request.time = loaded->frameTime(frame);
        const engine::RenderResult result = renderer.render(request);
        ASSERT_TRUE(result.acceleratorBuilt);
        EXPECT_EQ(result.accelerator.deformingBuilt, frame == 0 ? 1u : 0u) << "frame " << frame;
        EXPECT_EQ(result.accelerator.deformingRefitted, frame == 0 ? 0u : 1u) << "frame " << frame;
        const double coverage = engine_test::channelMean(result.mask, 0);
        const std::vector<float>& mask = result.mask.pixels;
        if (frame == 0) {
            firstCoverage = coverage;
            firstMask = mask;
        } else {
            changed = changed || mask != firstMask;
        }
        EXPECT_GT(coverage, 0.05) << "the fox must be in view, frame " << frame;
    }
    EXPECT_GT(firstCoverage, 0.05);
    EXPECT_TRUE(changed) << "the running fox's silhouette must change between frames";
}

TEST(CharacterScenes, CesiumManRendersWithMotionBlurAndRenormalisedWeights) {
    const std::filesystem::path file = std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/cesium-man.json";
    const auto scene = engine::loadScene(file, character_test::registry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    request.settings.width = 32;
    request.settings.height = 24;
    request.settings.samplesPerPixel = 1;
    request.mask = true;
    request.time = scene->frameTime(3);
    engine::Renderer renderer(*scene, character_test::registry());
    const engine::RenderResult result = renderer.render(request);
    EXPECT_GT(engine_test::channelMean(result.mask, 0), 0.3) << "the floor, at least";
    const character::CharacterAsset asset = character::importGltf(std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/characters/CesiumMan/CesiumMan.gltf");
    ASSERT_EQ(asset.vertexCount(), 3273u);
    std::size_t triangles = 0;
    for (const character::SkinnedMesh& mesh : asset.meshes) triangles += mesh.indices.size() / 3;
    EXPECT_EQ(result.accelerator.triangleCount, triangles + 2) << "the man and the floor's quad";
    // CesiumMan has 210 vertices whose weights sum to less than 1 (down to 0.185).
    for (const character::SkinnedMesh& mesh : asset.meshes)
        for (const glm::vec4& w : mesh.weights) EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-6f);
}

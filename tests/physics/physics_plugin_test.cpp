// The "cloth", "particles" and "flock" geometries as scenes see them: build/plugins/physics.so loaded like the
// applications load it, every bad setting an error at its key, the shipped scenes loading
// and stepping, and a frame rendered from the baked cache bit for bit the frame rendered after
// simulating from the start.

#include "plugin_test_support.h"
#include "render_support.h"

#include <engine/image.h>
#include <engine/raster.h>
#include <engine/simulation.h>
#include <spheres/sphere_set.h>

#include <gtest/gtest.h>

#include <fstream>

namespace {

namespace fs = std::filesystem;

// A geometry that the plugin must refuse, and where and how.
struct ErrorCase {
    const char* json;
    const char* key;
    const char* message;
};

class PhysicsPlugin : public plugintest::PluginTest {
protected:
    PhysicsPlugin() : PluginTest("physics") {}

    void expectErrorsAtTheirKeys(std::initializer_list<ErrorCase> cases) {
        for (const ErrorCase& c : cases) {
            const engine::Diagnostic d = creationError(c.json);
            EXPECT_EQ(d.keyPath, c.key) << c.json << "\n" << d.toString();
            EXPECT_NE(d.message.find(c.message), std::string::npos) << c.json << "\n" << d.toString();
            EXPECT_GT(d.loc.line, 0) << d.toString();
        }
    }
};

TEST_F(PhysicsPlugin, IsASimulatedGeometryWithAMeshOfTheGridsSize) {
    const auto geometry = createGeometry(plugintest::parseProperties(
        R"({"type": "cloth", "resolution": [6, 5], "pinned": [[0, 4], [5, 4]]})"));
    auto* simulated = dynamic_cast<engine::SimulatedGeometry*>(geometry.get());
    ASSERT_NE(simulated, nullptr);
    EXPECT_EQ(simulated->simulation().stateFormat(), "physics.cloth/1");
    EXPECT_DOUBLE_EQ(simulated->simulation().timeStep(), 1.0 / 60.0);
    simulated->setThreads(1);
    const auto rest = geometry->evaluate(0.0);
    const auto later = geometry->evaluate(0.5);
    ASSERT_TRUE(rest->triangles() && later->triangles());
    EXPECT_EQ(rest->triangles()->positions.size(), 30u);
    // The pinned top corners stay, the free bottom corners fall.
    EXPECT_EQ(later->triangles()->positions[24], rest->triangles()->positions[24]);
    EXPECT_LT(later->triangles()->positions[0].y, rest->triangles()->positions[0].y - 0.05f);
}

TEST_F(PhysicsPlugin, AClothFromAMeshKeepsItsVerticesAndUvsAndImplicitEulerTakesOneSubstepAFrame) {
    const auto geometry = createGeometry(plugintest::parseProperties(
        R"({"type": "cloth", "integrator": "implicit_euler", "substeps": 1, "pinned": [0, 1],
            "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]], "triangles": [[0, 2, 1], [0, 3, 2]],
                     "uvs": [[0, 0], [1, 0], [1, 1], [0, 1]]}})"));
    auto* simulated = dynamic_cast<engine::SimulatedGeometry*>(geometry.get());
    ASSERT_NE(simulated, nullptr);
    simulated->setThreads(1);
    const auto rest = geometry->evaluate(0.0);
    const auto later = geometry->evaluate(0.5);
    ASSERT_TRUE(rest->triangles() && later->triangles());
    EXPECT_EQ(rest->triangles()->positions.size(), 4u);
    EXPECT_EQ(later->triangles()->uvs[2], glm::vec2(1.0f, 1.0f));
    EXPECT_EQ(later->triangles()->positions[1], glm::vec3(1.0f, 0.0f, 0.0f));  // pinned
    EXPECT_LT(later->triangles()->positions[2].y, -0.1f);                      // free, fallen
}

TEST_F(PhysicsPlugin, TerrainAndMeshCollidersHoldTheClothUp) {
    const auto geometry = createGeometry(plugintest::parseProperties(
        R"({"type": "cloth", "resolution": [8, 8], "center": [0, 3, 0],
            "colliders": [{"type": "terrain", "size": 9, "extent": 8, "d": 0.3, "seed": 4, "center": [0, -2, 0]},
                          {"type": "mesh", "positions": [[0, -1, 0], [1, 0, 0], [0, 0, 1], [-1, 0, 0], [0, 0, -1], [0, 1, 0]],
                           "triangles": [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1], [5, 2, 1], [5, 3, 2], [5, 4, 3], [5, 1, 4]]}]})"));
    auto* simulated = dynamic_cast<engine::SimulatedGeometry*>(geometry.get());
    ASSERT_NE(simulated, nullptr);
    simulated->setThreads(1);
    const auto later = geometry->evaluate(2.0);
    ASSERT_TRUE(later->triangles());
    // The octahedron (|x| + |y| + |z| < 1) holds the sheet's middle up, 2 m above the terrain.
    float highest = -1e9f;
    for (const glm::vec3& p : later->triangles()->positions) {
        highest = std::max(highest, p.y);
        EXPECT_GE(std::abs(p.x) + std::abs(p.y) + std::abs(p.z), 1.0f - 1e-4f);
    }
    EXPECT_GT(highest, 0.5f);
}

TEST_F(PhysicsPlugin, BadSettingsAreErrorsNamingTheKey) {
    expectErrorsAtTheirKeys({
        {R"({"type": "cloth", "mass": -0.2})", "geometry.mass", "> 0"},
        {R"({"type": "cloth", "size": [1, 0]})", "geometry.size[1]", "> 0"},
        {R"({"type": "cloth", "resolution": [4, 4], "pinned": [[0, 4]]})", "geometry.pinned", "off the grid of 4 x 4"},
        {R"({"type": "cloth", "pinned": [[0.5, 1]]})", "geometry.pinned", "not a vertex"},
        {R"({"type": "cloth", "pinned": [0, 1]})", "geometry.pinned", "[column, row]"},
        {R"({"type": "cloth", "resolution": [513, 2]})", "geometry.resolution[0]", "in [2, 512]"},
        {R"({"type": "cloth", "substeps": 1})", "geometry.substeps", "stability bound"},
        {R"({"type": "cloth", "integrator": "explicit_euler"})", "geometry.substeps", "stability bound"},
        {R"({"type": "cloth", "integrator": "verlet"})", "geometry.integrator", "symplectic_euler"},
        {R"({"type": "cloth", "integrator": "implicit_euler", "cg_tolerance": 0})", "geometry.cg_tolerance", "in (0, 1]"},
        {R"({"type": "cloth", "integrator": "implicit_euler", "cg_tolerance": 1})", "geometry.cg_tolerance", "(0, 1)"},
        {R"({"type": "cloth", "integrator": "implicit_euler", "cg_iterations": 0})", "geometry.cg_iterations", "in [1, 10000]"},
        {R"({"type": "cloth", "drag": 1000})", "geometry.drag", "more substeps"},
        {R"({"type": "cloth", "lift": 1000})", "geometry.lift", "more substeps"},
        {R"({"type": "cloth", "self_collision": true, "thickness": 0.05})", "geometry.thickness", "use a smaller thickness"},
        {R"({"type": "cloth", "self_collision": 1})", "geometry.self_collision", "true or false"},
        {R"({"type": "cloth", "lift": -1})", "geometry.lift", ">= 0"},
        {R"({"type": "cloth", "colliders": [{"type": "box"}]})", "geometry.colliders[0].type", "plane"},
        {R"({"type": "cloth", "colliders": [{"type": "terrain", "size": 66}]})", "geometry.colliders[0].size", "65"},
        {R"({"type": "cloth", "colliders": [{"type": "terrain", "extent": 0}]})", "geometry.colliders[0].extent", "> 0"},
        {R"({"type": "cloth", "colliders": [{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]]}]})",
         "geometry.colliders[0].triangles", "edge"},
        {R"({"type": "cloth", "colliders": [{"type": "mesh", "positions": [[0, 0, 0]], "triangles": [[0, 0, 7]]}]})",
         "geometry.colliders[0].triangles", "triangle 0 names"},
        {R"({"type": "cloth", "colliders": [{"type": "mesh", "positions": [[0, 0, 0]], "triangles": []}]})",
         "geometry.colliders[0].triangles", "at least one triangle"},
        {R"({"type": "cloth", "colliders": [{"type": "sphere", "radius": 0}]})", "geometry.colliders[0].radius", "> 0"},
        {R"({"type": "cloth", "colliders": [{"type": "plane", "normal": [0, 0, 0]}]})", "geometry.colliders[0].normal", "zero"},
        {R"({"type": "cloth", "stiffness": 3})", "geometry.stiffness", "unknown key"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 3]]}})",
         "geometry.mesh", "names a vertex that is not one of the mesh's 3 vertices"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "triangles": [[0, 1, 2]]}})",
         "geometry.mesh", "has no area"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], "triangles": [[0, 1, 2]]}})",
         "geometry.mesh", "vertex 3 is in no triangle"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]]}, "pinned": [3]})",
         "geometry.pinned", "not one of the mesh's 3 vertices (0..2)"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]]}, "pinned": [[0, 1]]})",
         "geometry.pinned", "vertex indices"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1.5, 2]]}})",
         "geometry.mesh.triangles", "item 0"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0]], "triangles": [[0, 1, 2]]}})",
         "geometry.mesh.positions", "item 1"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]], "uvs": [[0, 0]]}})",
         "geometry.mesh", "1 uvs for its 3 vertices"},
        {R"({"type": "cloth", "mesh": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]]}, "resolution": [4, 4]})",
         "geometry.resolution", "not used with a mesh"},
        {R"({"type": "cloth", "mesh": {"triangles": [[0, 1, 2]]}})", "geometry.mesh.positions", "expected a list of points"},
    });
}

TEST_F(PhysicsPlugin, ParticlesAreSimulatedSpheresAndBadSettingsNameTheirKey) {
    const auto geometry = createGeometry(plugintest::parseProperties(
        R"({"type": "particles", "emitter": "disk", "rate": 120, "radius": 0.05, "colliders": [{"type": "plane"}]})"));
    auto* simulated = dynamic_cast<engine::SimulatedGeometry*>(geometry.get());
    ASSERT_NE(simulated, nullptr);
    EXPECT_EQ(simulated->simulation().stateFormat(), "physics.particles/1");
    simulated->setThreads(1);
    const auto shape = geometry->evaluate(0.5);
    EXPECT_EQ(shape->primitiveCount(), 60u);  // 2 a step for 30 steps, none expired yet
    EXPECT_NE(engine::rasterShape(*shape), nullptr);
    EXPECT_EQ(engine::rasterShape(*shape)->tessellate(0.01f).triangleCount(), 60u * 8u);

    expectErrorsAtTheirKeys({
        {R"({"type": "particles", "max_particles": 2000000})", "geometry.max_particles", "in [0, 1000000]"},
        {R"({"type": "particles", "drag": 100})", "geometry.drag", "smaller time_step"},
        {R"({"type": "particles", "direction": [0, 0, 0]})", "geometry.direction", "zero"},
        {R"({"type": "particles", "restitution": 1.5})", "geometry.restitution", "in [0, 1]"},
        {R"({"type": "particles", "emitter": "cube"})", "geometry.emitter", "disk"},
        {R"({"type": "particles", "lifetime": 0})", "geometry.lifetime", "> 0"},
    });
}

TEST_F(PhysicsPlugin, ParticlesAreBornOnAnInlineGeometrysSurfaceOrInAnInlineSolid) {
    // Any geometry type the scene can make: here the plugin's own cloth, flat at time 0 (2 x 2 m
    // in the xz plane, facing +y).
    const auto onSheet = createGeometry(plugintest::parseProperties(R"({"type": "particles", "emitter": "mesh",
        "mesh": {"type": "cloth", "resolution": [3, 3], "size": [2, 2]}, "rate": 600, "speed": 1, "spread": 0,
        "gravity": [0, 0, 0], "time_step": 0.1})"));
    static_cast<engine::SimulatedGeometry&>(*onSheet).setThreads(1);
    const auto* sheet = dynamic_cast<const spheres::SphereSetShape*>(onSheet->evaluate(0.1).get());
    ASSERT_NE(sheet, nullptr);
    ASSERT_EQ(sheet->primitiveCount(), 60u);
    for (std::uint32_t i = 0; i < sheet->primitiveCount(); ++i) {
        // Born on the sheet, then a step of 0.1 s at 1 m/s along its normal.
        const engine::Bounds3 b = sheet->primitiveBounds(i);
        const glm::vec3 center = 0.5f * (b.lower + b.upper);
        EXPECT_NEAR(center.y, 0.1f, 1e-5f);
        EXPECT_LE(std::max(std::abs(center.x), std::abs(center.z)), 1.0f + 1e-5f);
    }
    const auto inBox = createGeometry(plugintest::parseProperties(R"({"type": "particles", "emitter": "solid",
        "solid": {"type": "box", "size": [1, 2, 3]}, "rate": 6000, "speed": 0, "gravity": [0, 0, 0]})"));
    static_cast<engine::SimulatedGeometry&>(*inBox).setThreads(1);
    const auto shape = inBox->evaluate(1.0 / 60.0);
    ASSERT_EQ(shape->primitiveCount(), 100u);
    const engine::Bounds3 bounds = shape->bounds();
    EXPECT_GE(bounds.lower.y, -1.0f - 0.02f - 1e-5f);  // the box's half-height and a particle's radius
    EXPECT_LE(bounds.upper.z, 1.5f + 0.02f + 1e-5f);

    expectErrorsAtTheirKeys({
        {R"({"type": "particles", "emitter": "mesh"})", "geometry.mesh", "missing"},
        {R"({"type": "particles", "emitter": "mesh", "mesh": {"type": "teapot"}})", "geometry.mesh.type", "teapot"},
        {R"({"type": "particles", "emitter": "solid"})", "geometry.solid", "missing"},
        {R"({"type": "particles", "mesh": {"type": "cloth"}})", "geometry.mesh", "unknown key"},
        {R"({"type": "particles", "vortex_axis": [0, 0, 0]})", "geometry.vortex_axis", "zero"},
        {R"({"type": "particles", "vortex_radius": 0})", "geometry.vortex_radius", "> 0"},
        {R"({"type": "particles", "turbulence": -1})", "geometry.turbulence", ">= 0"},
        {R"({"type": "particles", "turbulence_scale": 0})", "geometry.turbulence_scale", "> 0"},
        {R"({"type": "particles", "end_radius": 0})", "geometry.end_radius", "> 0"},
        {R"({"type": "particles", "end_color": [1, -1, 0]})", "geometry.end_color[1]", ">= 0"},
    });
}

TEST_F(PhysicsPlugin, FlocksAreSimulatedMeshesAndBadSettingsNameTheirKey) {
    const auto geometry = createGeometry(plugintest::parseProperties(
        R"({"type": "flock", "count": 30, "path": [[4, 0, 0], [0, 0, 4]], "colliders": [{"type": "sphere", "radius": 1}]})"));
    auto* simulated = dynamic_cast<engine::SimulatedGeometry*>(geometry.get());
    ASSERT_NE(simulated, nullptr);
    EXPECT_EQ(simulated->simulation().stateFormat(), "physics.flock/1");
    simulated->setThreads(1);
    const auto shape = geometry->evaluate(0.5);
    ASSERT_NE(shape->triangles(), nullptr);
    EXPECT_EQ(shape->triangles()->triangleCount(), 30u * 4u);

    expectErrorsAtTheirKeys({
        {R"({"type": "flock", "count": 0})", "geometry.count", "in [1, 100000]"},
        {R"({"type": "flock", "min_speed": 9})", "geometry.min_speed", "max_speed"},
        {R"({"type": "flock", "path": []})", "geometry.path", "non-empty list of points"},
        {R"({"type": "flock", "path": [[1, 2]]})", "geometry.path", "points [x, y, z]"},
        {R"({"type": "flock", "goal": [1, 2, 3], "path": [[1, 2, 3]]})", "geometry.goal", "one of goal and path"},
        {R"({"type": "flock", "bank_limit": 95})", "geometry.bank_limit", "in [0, 89]"},
        {R"({"type": "flock", "colliders": [{"type": "sphere", "radius": -1}]})", "geometry.colliders[0].radius", "> 0"},
        {R"({"type": "flock", "model": {"type": "teapot"}})", "geometry.model.type", "teapot"},
        {R"({"type": "flock", "count": 100000, "model": {"type": "cloth"}})", "geometry.model", "triangles"},  // 450 each
    });
    // A model per boid, any geometry the scene can make: a cloth of 2 x 2 vertices is 2 triangles.
    const auto modelled = createGeometry(plugintest::parseProperties(
        R"({"type": "flock", "count": 5, "model": {"type": "cloth", "resolution": [2, 2], "size": [0.3, 0.3]}})"));
    static_cast<engine::SimulatedGeometry&>(*modelled).setThreads(1);
    EXPECT_EQ(modelled->evaluate(0.1)->triangles()->triangleCount(), 5u * 2u);
}

TEST_F(PhysicsPlugin, ACsgColliderReadsTheCsgTreeFormat) {
    const auto geometry = createGeometry(plugintest::parseProperties(R"({"type": "cloth", "resolution": [4, 4],
        "center": [0, 0.3, 0], "colliders": [{"type": "csg", "solid": {"type": "box", "size": [2, 0.4, 2]}}]})"));
    auto* simulated = dynamic_cast<engine::SimulatedGeometry*>(geometry.get());
    ASSERT_NE(simulated, nullptr);
    simulated->setThreads(1);
    // The box's top is at y = 0.2: the sheet comes to rest a thickness (0.01 m) above it.
    for (const glm::vec3& p : geometry->evaluate(1.0)->triangles()->positions) EXPECT_NEAR(p.y, 0.21f, 1e-3f);
}

TEST_F(PhysicsPlugin, TheShippedScenesLoadAndStep) {
    for (const char* name : {"flag.json", "cloth-drape.json", "cloth-terrain.json", "fountain.json", "flock.json", "embers.json"}) {
        const fs::path file = fs::path(ENGINE_SOURCE_DIR) / "scenes" / name;
        const engine::Value scene = engine::parseJsonFile(file);
        const engine::Value* geometries = scene.find("geometries");
        ASSERT_NE(geometries, nullptr) << name;
        int simulated = 0;
        for (const auto& [key, value] : geometries->members()) {
            const engine::Value* type = value.find("type");
            if (!type || (type->asString() != "cloth" && type->asString() != "particles" && type->asString() != "flock")) continue;
            ++simulated;
            engine::Properties properties(value, "geometries." + key, file.parent_path());
            const auto geometry = createGeometry(properties);
            static_cast<engine::SimulatedGeometry&>(*geometry).setThreads(1);
            const auto shape = geometry->evaluate(2.0 / 24.0);
            ASSERT_TRUE(shape->triangles() || shape->primitiveCount() > 0) << name;
        }
        EXPECT_EQ(simulated, 1) << name;
    }
}

// ---- baking ------------------------------------------------------------------------------

const std::string kSheetScene = R"({"version": 1,
  "render": {"width": 40, "height": 30, "spp": 2, "fps": 20},
  "geometries": {"sheet": {"type": "cloth", "resolution": [8, 8], "size": [1.2, 1.2], "plane": "xy",
                           "pinned": [[0, 7], [7, 7]], "wind": [0, 0, 2], "time_step": 0.025, "substeps": 12,
                           "colliders": [{"type": "sphere", "center": [0, -0.3, 0.3], "radius": 0.3}]}},
  "cameras": [{"name": "c", "type": "perspective", "from": [2, 0, 3], "to": [0, -0.2, 0]}],
  "environment": {"type": "constant", "radiance": 0.8},
  "lights": [{"type": "directional", "direction": [-0.3, -1, -0.5], "irradiance": 2}],
  "nodes": [{"name": "sheet", "geometry": "sheet"}]})";

std::vector<float> renderFrame(const engine::Scene& scene, int frame) {
    return engine_test::renderScene(scene, scene.settings, {}, false, 1, frame / scene.settings.framesPerSecond).color.pixels;
}

TEST(ClothBake, AFrameFromTheBakedCacheEqualsOneSimulatedFromTheStart) {
    const fs::path cache = engine_test::testOutputFolder("physics-bake") / "cache";
    const auto baking = engine_test::loadSceneText(kSheetScene, "physics-bake-sheet");
    engine::configureSimulations(*baking, {1});
    ASSERT_EQ(engine::bakeSimulations(*baking, {0, 8, 4}, cache).framesWritten, 3);

    const auto cached = engine_test::loadSceneText(kSheetScene, "physics-bake-sheet");
    engine::SimulationSettings fromCache{1};
    fromCache.cacheFolder = cache;
    engine::configureSimulations(*cached, fromCache);
    const auto simulated = engine_test::loadSceneText(kSheetScene, "physics-bake-sheet");
    engine::configureSimulations(*simulated, {1});

    const std::vector<float> fromTheCache = renderFrame(*cached, 8);
    const auto* geometry = engine::simulatedGeometries(*cached).front().second;
    EXPECT_EQ(geometry->stats().steps, 0);
    EXPECT_EQ(geometry->stats().statesRead, 1);
    const std::vector<float> fromTheStart = renderFrame(*simulated, 8);
    // fps 20 and a step of 1/40 s: two steps a frame.
    EXPECT_EQ(engine::simulatedGeometries(*simulated).front().second->stats().steps, 16);
    EXPECT_EQ(fromTheCache, fromTheStart);
    // The sheet moves: frame 0 looks different.
    EXPECT_NE(renderFrame(*simulated, 0), fromTheStart);
}

}  // namespace

// Tests of the accel plugin (docs/acceleration.md). The oracle is the Embree accelerator:
// over the golden scenes (triangles, CSG, terrain meshes and height-field tiles, shared
// meshes), a scene of many instances and moving and deforming geometry under an open
// shutter, camera rays and random rays must give the same nearest hit (distance within 1e-5
// relative, same instance and primitive) and the same occlusion answers; an image rendered
// with the kd-tree must match Embree's golden reference. The kd-tree itself is checked
// and the octree are checked against brute force (every box a ray crosses is visited, front to
// back) and their limits against their keys.

#include "kdtree.h"
#include "octree.h"

#include "golden_limits.h"
#include "golden_support.h"

#include <engine/accelerator.h>
#include <engine/document.h>
#include <engine/error.h>
#include <engine/integrator.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/render.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <tuple>
#include <vector>

namespace {

// One ray at a time: an accelerator and an integrator wrapping the registry's, which leave
// Accelerator::intersectBatch, occludedBatch and Integrator::radianceBatch to their defaults, so
// that a render through them traces every ray alone (the batch tests below compare with them).
class SingleRayAccelerator final : public engine::Accelerator {
public:
    explicit SingleRayAccelerator(std::shared_ptr<engine::Accelerator> inner) : inner_(std::move(inner)) {}
    void build(const engine::EvaluatedScene& scene) override { inner_->build(scene); }
    bool intersect(const engine::Ray& ray, engine::Hit& hit) const override { return inner_->intersect(ray, hit); }
    bool occluded(const engine::Ray& ray) const override { return inner_->occluded(ray); }
    engine::AcceleratorStats stats() const override { return inner_->stats(); }

private:
    std::shared_ptr<engine::Accelerator> inner_;
};

class SingleRayIntegrator final : public engine::Integrator {
public:
    explicit SingleRayIntegrator(std::shared_ptr<engine::Integrator> inner) : inner_(std::move(inner)) {}
    glm::vec3 radiance(const engine::Ray& ray, const engine::RenderContext& context, engine::Rng& rng) const override {
        return inner_->radiance(ray, context, rng);
    }

private:
    std::shared_ptr<engine::Integrator> inner_;
};

// The built-in types, every plugin of the build, the deforming test grid (tests/motion) and
// the single-ray wrappers: "single_ray_embree", and "single_ray_" + each built-in integrator.
const engine::Registry& accelRegistry() {
    static engine::Registry registry;
    static engine::PluginHost host(registry);
    static const bool loaded = [] {
        engine::registerBuiltinTypes(registry);
        host.loadSearchPath({ENGINE_PLUGIN_DIR});
        if (const engine::LoadResult result = host.load(DEFORMING_PLUGIN); !result.ok()) throw engine::Error(result.message);
        engine::Registrar registrar("accel_tests");
        registrar.add<engine::Accelerator>("single_ray_embree", "embree, one ray at a time",
                                           [](const engine::Properties& properties, engine::HostServices& services) {
                                               return std::make_shared<SingleRayAccelerator>(
                                                   services.create<engine::Accelerator>("embree", properties));
                                           });
        for (const char* type : {"path", "whitted", "normals"})
            registrar.add<engine::Integrator>(std::string("single_ray_") + type, "one ray at a time",
                                              [type](const engine::Properties& properties, engine::HostServices& services) {
                                                  return std::make_shared<SingleRayIntegrator>(
                                                      services.create<engine::Integrator>(type, properties));
                                              });
        for (engine::TypeInfo& info : registrar.takeStaged()) registry.add(std::move(info));
        return true;
    }();
    (void)loaded;
    return registry;
}

// An accelerator as "render.accelerator" would give it: `json` is the object.
std::shared_ptr<engine::Accelerator> newAccelerator(const std::string& json) {
    engine::BasicHostServices services(accelRegistry());
    const engine::Properties properties(engine::parseJson(json, "accelerator.json"), "render.accelerator", {});
    return std::static_pointer_cast<engine::Accelerator>(
        accelRegistry().create(engine::Category::Accelerator, properties, services));
}

std::unique_ptr<engine::Scene> loadText(const std::string& text, const std::string& name) {
    const auto file = engine_test::testOutputFolder("accel") / (name + ".json");
    std::ofstream(file) << text;
    return engine::loadScene(file, accelRegistry());
}

// Camera rays on a grid over the image, then random rays from points of the scene's box
// (grown by a tenth) in uniform directions, at random shutter times if the shutter is open.
std::vector<engine::Ray> testRays(const engine::EvaluatedScene& scene, int cameraGrid, int randomCount) {
    std::vector<engine::Ray> rays;
    std::mt19937 random(13);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const bool blurs = scene.shutter.blurs();
    for (int j = 0; j < cameraGrid; ++j)
        for (int i = 0; i < cameraGrid; ++i) {
            const glm::vec2 film((float(i) + 0.5f) / float(cameraGrid), (float(j) + 0.5f) / float(cameraGrid));
            engine::Ray ray = scene.camera->generateRay({film, glm::vec2(0.5f)}, 4.0f / 3.0f);
            ray.origin = glm::vec3(scene.worldFromCamera * glm::vec4(ray.origin, 1.0f));
            ray.direction = glm::mat3(scene.worldFromCamera) * ray.direction;
            ray.time = blurs ? unit(random) : 0.0f;
            rays.push_back(ray);
        }
    const glm::vec3 margin = 0.1f * scene.bounds.extent();
    const glm::vec3 lower = scene.bounds.lower - margin, size = scene.bounds.extent() + 2.0f * margin;
    for (int k = 0; k < randomCount; ++k) {
        engine::Ray ray;
        ray.origin = lower + size * glm::vec3(unit(random), unit(random), unit(random));
        const float z = 2.0f * unit(random) - 1.0f, phi = 2.0f * engine::kPi * unit(random);
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        ray.direction = {r * std::cos(phi), r * std::sin(phi), z};
        ray.time = blurs ? unit(random) : 0.0f;
        rays.push_back(ray);
    }
    return rays;
}

// The tested accelerator's nearest hits and occlusion answers are Embree's on every ray.
// Shadow rays end at a random fraction (0.5 to 1.5) of Embree's hit distance, or at the far
// side of the scene's box when Embree misses; those ending within 1e-4 of a hit are skipped,
// where rounding may put the hit on either side of the end.
void expectSameAnswers(const engine::EvaluatedScene& scene, const engine::Accelerator& tested, const std::string& what,
                       int cameraGrid = 24, int randomCount = 1500) {
    const auto embree = newAccelerator(R"({"type": "embree"})");
    embree->build(scene);
    std::mt19937 random(7);
    std::uniform_real_distribution<float> fraction(0.5f, 1.5f);
    const float sceneSize = glm::length(scene.bounds.extent());
    int hits = 0, ties = 0, rayIndex = 0, occludedChecked = 0, blocked = 0;
    for (const engine::Ray& ray : testRays(scene, cameraGrid, randomCount)) {
        SCOPED_TRACE(what + ", ray " + std::to_string(rayIndex++));
        engine::Hit expected, actual;
        const bool expectHit = embree->intersect(ray, expected);
        ASSERT_EQ(tested.intersect(ray, actual), expectHit);
        if (expectHit) {
            ++hits;
            // Rounding of a ray from a point p is at least |p| float epsilons: the tolerance is
            // relative to t or, for a hit near the origin of a ray far from the world's origin, to |p|.
            const float scale = std::max(expected.t, glm::length(ray.origin) / glm::length(ray.direction));
            ASSERT_NEAR(actual.t, expected.t, 1e-5f * scale);
            // Equal distances to two primitives (a box standing on the floor: coplanar faces)
            // are a tie either may win.
            if (actual.instance != expected.instance || actual.primitive != expected.primitive) ++ties;
        }
        engine::Ray shadow = ray;
        shadow.tMax = expectHit ? expected.t * fraction(random) : 2.0f * sceneSize / glm::length(ray.direction);
        if (expectHit && std::abs(shadow.tMax - expected.t) < 1e-4f * expected.t) continue;
        ++occludedChecked;
        const bool expectBlocked = embree->occluded(shadow);
        blocked += expectBlocked ? 1 : 0;
        ASSERT_EQ(tested.occluded(shadow), expectBlocked);
    }
    // The comparison means something only if many rays hit and many shadow rays are blocked and many are not.
    EXPECT_GT(hits, (cameraGrid * cameraGrid + randomCount) / 10) << what;
    EXPECT_LE(ties, hits / 50) << what << ": too many hits on other primitives at the same distance";
    std::printf("%s: %d hits, %d ties\n", what.c_str(), hits, ties);
    EXPECT_GT(blocked, occludedChecked / 20) << what;
    EXPECT_LT(blocked, occludedChecked - occludedChecked / 20) << what;
}

// The accelerators of the plugin as a scene names them: with their defaults (on the golden
// scenes), and with keys away from them (on the smaller scenes further down as well).
const std::vector<std::string> kDefaultAccelerators = {R"({"type": "kdtree"})", R"({"type": "octree"})"};
const std::vector<std::string> kTestedAccelerators = {R"({"type": "kdtree"})", R"({"type": "octree"})",
                                                      R"({"type": "kdtree", "leaf_size": 1, "intersection_cost": 3})",
                                                      R"({"type": "octree", "leaf_size": 1, "max_depth": 14})"};

using SceneAndAccelerator = std::tuple<std::string, std::string>;
class GoldenSceneHits : public testing::TestWithParam<SceneAndAccelerator> {};

TEST_P(GoldenSceneHits, FindEmbreesNearestHits) {
    const auto& [name, accelerator] = GetParam();
    const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (name + ".json"), accelRegistry());
    const engine::EvaluatedScene evaluated = scene->evaluate(scene->frameTime(scene->settings.frameStart));
    const auto tested = newAccelerator(accelerator);
    tested->build(evaluated);
    expectSameAnswers(evaluated, *tested, name + " " + accelerator);
}

std::string sceneAndAcceleratorName(const testing::TestParamInfo<SceneAndAccelerator>& info) {
    std::string id = std::get<0>(info.param) + "_" + std::to_string(info.index % kDefaultAccelerators.size());
    std::replace_if(id.begin(), id.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    return id;
}

// Triangles (mesh, the Cornell boxes' quads), CSG (two trees), terrain as a mesh and as
// height-field tiles, an animated character pose; terrain-planet is left out for time (a
// mesh like terrain-notes, three times the triangles).
INSTANTIATE_TEST_SUITE_P(Scenes, GoldenSceneHits,
                         testing::Combine(testing::Values("mesh-obj", "cornell-whitted", "csg-notes", "csg-machined-part",
                                                          "terrain-notes", "terrain-notes-heightfield", "animated-frame5",
                                                          "materials"),
                                          testing::ValuesIn(kDefaultAccelerators)),
                         sceneAndAcceleratorName);

// Many instances of one mesh and one sphere (shared, so instanced in both accelerators), a
// CSG solid and an unshared mesh, in a ring.
std::string instancesScene() {
    std::string nodes;
    for (int i = 0; i < 200; ++i) {
        const float angle = 0.0314159f * float(i), radius = 4.0f + 0.01f * float(i);
        const char* geometry = i % 3 == 0 ? "ball" : "box";
        nodes += R"({"name": "n)" + std::to_string(i) + R"(", "geometry": ")" + geometry + R"(", "translate": [)" +
                 std::to_string(radius * std::cos(angle)) + ", " + std::to_string(0.02f * float(i)) + ", " +
                 std::to_string(radius * std::sin(angle)) + R"(], "rotate": [)" + std::to_string(i) + ", " +
                 std::to_string(2 * i) + R"(, 0], "scale": 0.4},)";
    }
    nodes += R"({"name": "solid", "geometry": "solid"}, {"name": "floor", "geometry": "floor", "translate": [0, -1, 0]})";
    return R"({"version": 1,
      "render": {"width": 64, "height": 48, "spp": 1},
      "geometries": {
        "ball": {"type": "sphere", "radius": 1},
        "box": {"type": "box", "size": [1.5, 1.5, 1.5]},
        "floor": {"type": "box", "size": [20, 0.1, 20]},
        "solid": {"type": "csg", "solid": {"op": "difference", "operands": [
          {"type": "box", "size": 2}, {"type": "sphere", "radius": 1.3}]}}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 6, 9], "to": [0, 0, 0], "fov": 60}],
      "nodes": [)" + nodes + "]}";
}

TEST(InstancedScene, AcceleratorsFindEmbreesNearestHits) {
    const auto scene = loadText(instancesScene(), "instances");
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    for (const std::string& accelerator : kTestedAccelerators) {
        const auto tested = newAccelerator(accelerator);
        tested->build(evaluated);
        expectSameAnswers(evaluated, *tested, "instances " + accelerator);
    }
}

// A sphere moving across the view and a grid deforming under an open shutter: rays at random
// shutter times see them where Embree does.
TEST(MotionBlur, MovingAndDeformingShapesGiveEmbreesHits) {
    const auto scene = loadText(R"({"version": 1,
      "render": {"width": 64, "height": 48, "spp": 1, "fps": 1, "shutter": [0, 0.5], "motion_steps": 3},
      "geometries": {"ball": {"type": "sphere", "radius": 1},
                     "wave": {"type": "test_deforming_grid", "size": 3, "divisions": 16, "wave": 0.4, "velocity": [1, 0, 0]},
                     "box": {"type": "box", "size": [1, 1, 1]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 2, 8], "to": [0, 0, 0], "fov": 50}],
      "nodes": [{"name": "ball", "geometry": "ball", "animation": {"translation": {"interpolation": "linear", "keys": [
                  {"time": 0, "value": [-3, 0, 0]}, {"time": 1, "value": [3, 1, 0]}]}}},
                {"name": "spinning", "geometry": "box", "translate": [0, 2, 0], "animation": {"rotation": {"interpolation": "linear", "keys": [
                  {"time": 0, "value": [0, 0, 0]}, {"time": 1, "value": [0, 90, 0]}]}}},
                {"name": "wave", "geometry": "wave", "rotate": [-60, 0, 0], "translate": [0, -1, 0]}]})",
                                "motion");
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0, {}, {0.0, 0.5, 3});
    ASSERT_TRUE(evaluated.shutter.blurs());
    for (const std::string& accelerator : kTestedAccelerators) {
        const auto tested = newAccelerator(accelerator);
        tested->build(evaluated);
        EXPECT_EQ(tested->stats().deformingBuilt, 1u);
        expectSameAnswers(evaluated, *tested, "motion " + accelerator);
    }
}

// Accelerator::intersectBatch and occludedBatch give exactly what intersect and occluded give
// for each ray (Embree traces packets of the CPU's native width, 16, 8 or 4; the plugin's
// accelerators keep the default loop): the same hit record, bit for bit, on the camera and
// random rays of testRays, in batches of 37 (two whole packets and a part of one). The shadow rays end
// at a random fraction of the hit distance as in expectSameAnswers.
void expectBatchesAnswerAsSingleRays(const engine::EvaluatedScene& scene, const engine::Accelerator& accelerator,
                                     const std::string& what) {
    const std::vector<engine::Ray> rays = testRays(scene, 24, 1500);
    std::mt19937 random(3);
    std::uniform_real_distribution<float> fraction(0.5f, 1.5f);
    const float sceneSize = glm::length(scene.bounds.extent());
    constexpr std::size_t kBatch = 37;
    int hits = 0, blocked = 0, procedural = 0;
    for (std::size_t first = 0; first < rays.size(); first += kBatch) {
        const std::span<const engine::Ray> batch(rays.data() + first, std::min(kBatch, rays.size() - first));
        std::vector<engine::Hit> batchHits(batch.size());
        for (engine::Hit& hit : batchHits) hit.t = -1.0f;  // every record must be written
        accelerator.intersectBatch(batch, batchHits);
        std::vector<engine::Ray> shadows(batch.begin(), batch.end());
        for (std::size_t i = 0; i < batch.size(); ++i) {
            SCOPED_TRACE(what + ", ray " + std::to_string(first + i));
            engine::Hit expected;
            const bool isHit = accelerator.intersect(batch[i], expected);
            const engine::Hit& actual = batchHits[i];
            ASSERT_EQ(actual.t != engine::kInfinity, isHit);
            shadows[i].tMax = isHit ? expected.t * fraction(random) : 2.0f * sceneSize / glm::length(batch[i].direction);
            if (!isHit) continue;
            ++hits;
            ASSERT_EQ(actual.t, expected.t);
            ASSERT_EQ(actual.instance, expected.instance);
            ASSERT_EQ(actual.primitive, expected.primitive);
            ASSERT_EQ(actual.barycentric, expected.barycentric);
            ASSERT_EQ(actual.geometricNormal, expected.geometricNormal);
            // What a procedural shape filled (a triangle hit leaves it unread).
            if (scene.instances[expected.instance].shape->triangles()) continue;
            ++procedural;
            ASSERT_EQ(actual.shapeHit.t, expected.shapeHit.t);
            ASSERT_EQ(actual.shapeHit.geometricNormal, expected.shapeHit.geometricNormal);
            ASSERT_EQ(actual.shapeHit.shadingNormal, expected.shapeHit.shadingNormal);
            ASSERT_EQ(actual.shapeHit.uv, expected.shapeHit.uv);
            ASSERT_EQ(actual.shapeHit.materialSlot, expected.shapeHit.materialSlot);
        }
        const auto batchBlocked = std::make_unique<bool[]>(batch.size());
        accelerator.occludedBatch(shadows, std::span<bool>(batchBlocked.get(), batch.size()));
        for (std::size_t i = 0; i < batch.size(); ++i) {
            ASSERT_EQ(batchBlocked[i], accelerator.occluded(shadows[i])) << what << ", shadow ray " << first + i;
            blocked += batchBlocked[i] ? 1 : 0;
        }
    }
    std::printf("%s: %d hits (%d procedural), %d of %zu shadow rays blocked\n", what.c_str(), hits, procedural, blocked,
                rays.size());
    EXPECT_GT(hits, int(rays.size()) / 10) << what;
    EXPECT_GT(blocked, int(rays.size()) / 20) << what;
}

class GoldenSceneBatches : public testing::TestWithParam<std::string> {};

TEST_P(GoldenSceneBatches, AnswerAsSingleRays) {
    const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (GetParam() + ".json"), accelRegistry());
    const engine::EvaluatedScene evaluated = scene->evaluate(scene->frameTime(scene->settings.frameStart));
    const auto embree = newAccelerator(R"({"type": "embree"})");
    embree->build(evaluated);
    expectBatchesAnswerAsSingleRays(evaluated, *embree, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenSceneBatches,
                         testing::Values("mesh-obj", "cornell-whitted", "csg-notes", "csg-machined-part", "terrain-notes",
                                         "terrain-notes-heightfield", "animated-frame5", "materials"),
                         engine_test::goldenTestName);

TEST(InstancedScene, BatchesAnswerAsSingleRays) {
    const auto scene = loadText(instancesScene(), "instances_batches");
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    for (const std::string& accelerator : {std::string(R"({"type": "embree"})"), kDefaultAccelerators[0]}) {
        const auto tested = newAccelerator(accelerator);
        tested->build(evaluated);
        expectBatchesAnswerAsSingleRays(evaluated, *tested, "instances " + accelerator);
    }
}

// Embree's packets of 16 part into halves of 8, and Embree 3.13.5 once passed the padding
// lanes of a partly valid half to the user-geometry callback as valid: a batch of 9 rays on a
// procedural sphere wrote a hit record past the 9 it was given (what crashed the render of a
// 1-pixel-wide region). Records beyond the batch must stay as they were.
TEST(ProceduralBatches, APartlyValidPacketWritesOnlyItsOwnHits) {
    const auto scene = loadText(R"({"version": 1, "geometries": {"ball": {"type": "sphere", "radius": 1}},
        "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0]}],
        "nodes": [{"name": "ball", "geometry": "ball"}]})", "procedural_batches");
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    const auto embree = newAccelerator(R"({"type": "embree"})");
    embree->build(evaluated);
    for (std::size_t count = 1; count <= 16; ++count) {
        // Every ray of the batch hits the ball.
        std::vector<engine::Ray> rays(count);
        for (std::size_t i = 0; i < count; ++i)
            rays[i] = {{0.05f * float(i), 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f}, 0.0f, engine::kInfinity, 0.0f};
        std::vector<engine::Hit> hits(16);
        for (engine::Hit& hit : hits) hit.shapeHit.t = -2.0f;  // a mark no hit writes
        embree->intersectBatch(rays, std::span<engine::Hit>(hits.data(), count));
        for (std::size_t i = 0; i < 16; ++i) {
            const float x = 0.05f * float(i);  // the ray's offset from the ball's centre
            if (i < count) EXPECT_NEAR(hits[i].t, 5.0f - std::sqrt(1.0f - x * x), 1e-4f) << count << " rays, ray " << i;
            else EXPECT_EQ(hits[i].shapeHit.t, -2.0f) << count << " rays: record " << i << " was written";
        }
    }
}

const char* const kMotionScene = R"({"version": 1,
      "render": {"width": 64, "height": 48, "spp": 1, "fps": 1, "shutter": [0, 0.5], "motion_steps": 3},
      "geometries": {"ball": {"type": "sphere", "radius": 1},
                     "wave": {"type": "test_deforming_grid", "size": 3, "divisions": 16, "wave": 0.4, "velocity": [1, 0, 0]},
                     "box": {"type": "box", "size": [1, 1, 1]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 2, 8], "to": [0, 0, 0], "fov": 50}],
      "lights": [{"type": "quad", "center": [0, 4, 2], "u": [1, 0, 0], "v": [0, 0, 1], "radiance": 8},
                 {"type": "point", "position": [3, 3, 3], "intensity": 20}],
      "environment": {"type": "constant", "radiance": 0.1},
      "nodes": [{"name": "ball", "geometry": "ball", "animation": {"translation": {"interpolation": "linear", "keys": [
                  {"time": 0, "value": [-3, 0, 0]}, {"time": 1, "value": [3, 1, 0]}]}}},
                {"name": "spinning", "geometry": "box", "translate": [0, 2, 0], "animation": {"rotation": {"interpolation": "linear", "keys": [
                  {"time": 0, "value": [0, 0, 0]}, {"time": 1, "value": [0, 90, 0]}]}}},
                {"name": "wave", "geometry": "wave", "rotate": [-60, 0, 0], "translate": [0, -1, 0]}]})";

TEST(MotionBlur, BatchesAnswerAsSingleRays) {
    const auto scene = loadText(kMotionScene, "motion_batches");
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0, {}, {0.0, 0.5, 3});
    ASSERT_TRUE(evaluated.shutter.blurs());
    const auto embree = newAccelerator(R"({"type": "embree"})");
    embree->build(evaluated);
    expectBatchesAnswerAsSingleRays(evaluated, *embree, "motion");
}

// A render is the same, bit for bit, whether its rays go one at a time (single_ray_embree and
// single_ray_<integrator>), through the integrators' batches (the renderer's tiles of camera
// rays, the path and whitted integrators' rounds of bounces and shadow rays) with single rays
// underneath (single_ray_embree), or through those batches and Embree's packets (the default),
// coverage AOV included.
void expectBatchedRenderIsSingleRayRender(engine::Scene& scene, const std::string& what) {
    auto render = [&](bool singleRayAccelerator, bool singleRayIntegrator) {
        engine::RenderRequest request;
        request.settings = scene.settings;
        if (singleRayAccelerator) request.settings.accelerator = engine::RenderObjectChoice("single_ray_embree");
        if (singleRayIntegrator) request.settings.integrator.type = "single_ray_" + request.settings.integrator.type;
        request.time = scene.frameTime(scene.settings.frameStart);
        request.aovs = {engine::Aov::Coverage};
        engine::Renderer renderer(scene, accelRegistry());
        return renderer.render(request);
    };
    const engine::RenderResult single = render(true, true), batched = render(true, false), packets = render(false, false);
    ASSERT_EQ(batched.color.pixels.size(), single.color.pixels.size());
    EXPECT_EQ(std::memcmp(batched.color.pixels.data(), single.color.pixels.data(), batched.color.pixels.size() * sizeof(float)), 0)
        << what << ": the batched render differs from the single-ray one";
    EXPECT_EQ(batched.aovs.at(0).second.pixels, single.aovs.at(0).second.pixels) << what << ": coverage";
    EXPECT_GT(engine_test::channelMean(batched.color, 0), 0.0) << what << ": a black image proves nothing";
    EXPECT_EQ(std::memcmp(packets.color.pixels.data(), single.color.pixels.data(), packets.color.pixels.size() * sizeof(float)), 0)
        << what << ": the render through Embree's packets differs from the single-ray one";
    EXPECT_EQ(packets.aovs.at(0).second.pixels, single.aovs.at(0).second.pixels) << what << ": coverage with packets";
}

class GoldenSceneBatchedRender : public testing::TestWithParam<std::string> {};

TEST_P(GoldenSceneBatchedRender, IsTheSingleRayRender) {
    const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (GetParam() + ".json"), accelRegistry());
    expectBatchedRenderIsSingleRayRender(*scene, GetParam());
}

// Path (Cornell box, materials, terrain), Whitted (Cornell box, CSG, glass), instances of a mesh.
INSTANTIATE_TEST_SUITE_P(Scenes, GoldenSceneBatchedRender,
                         testing::Values("cornell-path", "cornell-whitted", "csg-notes", "csg-glass-lens", "materials",
                                         "terrain-notes-heightfield", "mesh-obj", "animated-frame5"),
                         engine_test::goldenTestName);

TEST(MotionBlur, BatchedRenderIsTheSingleRayRender) {
    const auto scene = loadText(kMotionScene, "motion_render");
    for (const char* integrator : {"path", "whitted", "normals"}) {
        scene->settings.integrator = engine::RenderObjectChoice(integrator);
        scene->settings.samplesPerPixel = 4;
        expectBatchedRenderIsSingleRayRender(*scene, std::string("motion ") + integrator);
    }
}

TEST(InstancedScene, BatchedRenderIsTheSingleRayRender) {
    std::string text = instancesScene();
    text.replace(text.find(R"("nodes": [)"), 0,
                 R"("lights": [{"type": "quad", "center": [0, 5, 3], "u": [1, 0, 0], "v": [0, 0, 1], "radiance": 8}],
                    "environment": {"type": "constant", "radiance": 0.1}, )");
    const auto scene = loadText(text, "instances_render");
    scene->settings.samplesPerPixel = 4;
    expectBatchedRenderIsSingleRayRender(*scene, "instances");
}

// docs/acceleration.md: the accelerators render the golden scenes as Embree does, within their
// golden limits (a CSG scene with the kd-tree, a mesh with the octree; the hit tests above
// cover the other scenes).
using SceneAndType = std::tuple<std::string, std::string>;
class GoldenSceneImage : public testing::TestWithParam<SceneAndType> {};

TEST_P(GoldenSceneImage, RendersEmbreesReference) {
    const auto& [name, type] = GetParam();
    const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (name + ".json"), engine_test::fullRegistry());
    scene->settings.accelerator = engine::RenderObjectChoice(type);
    engine_test::expectMatchesReference(engine_test::renderGoldenFrame(*scene),
                                        engine_test::kGoldenSceneFolder / "references" / (name + ".png"), name + "-" + type,
                                        "accel", "(nothing: the accelerators must agree with Embree)",
                                        engine_test::limitsFor(engine_test::kGoldenLimits, name));
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenSceneImage,
                         testing::Values(SceneAndType{"csg-notes", "kdtree"}, SceneAndType{"mesh-obj", "octree"}),
                         [](const testing::TestParamInfo<SceneAndType>& info) {
                             std::string id = std::get<0>(info.param) + "_" + std::get<1>(info.param);
                             std::replace(id.begin(), id.end(), '-', '_');
                             return id;
                         });

// The error a scene gets for `accelerator`, or "" if it loads.
std::string acceleratorError(const std::string& accelerator) {
    try {
        newAccelerator(accelerator);
    } catch (const std::exception& error) {
        return error.what();
    }
    return {};
}

TEST(KdTreeParameters, BadValuesAreErrorsNamingTheKey) {
    for (const char* key : {"leaf_size\": 0", "leaf_size\": 1025", "max_depth\": 0", "max_depth\": 65",
                            "intersection_cost\": 0", "traversal_cost\": -1", "empty_bonus\": 0.95"}) {
        const std::string message = acceleratorError(std::string(R"({"type": "kdtree", ")") + key + "}");
        const std::string name = std::string(key).substr(0, std::string(key).find('"'));
        EXPECT_NE(message.find("render.accelerator." + name), std::string::npos) << key << ": " << message;
    }
    EXPECT_NE(acceleratorError(R"({"type": "kdtree", "leafsize": 4})").find("leafsize"), std::string::npos);
    EXPECT_EQ(acceleratorError(R"({"type": "kdtree", "leaf_size": 1, "max_depth": 64, "empty_bonus": 0})"), "");
}

// In a scene file, the error names the file, line and column of the key (when the scene is
// loaded or, at the latest, when the render creates the accelerator).
TEST(KdTreeParameters, BadValueInASceneFileNamesItsPlace) {
    const std::string text = R"({"version": 1,
      "render": {"width": 8, "height": 8, "spp": 1,
                 "accelerator": {"type": "kdtree", "leaf_size": 0}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0], "fov": 40}],
      "nodes": []})";
    std::string message;
    try {
        const auto scene = loadText(text, "bad_leaf_size");
        engine::Renderer renderer(*scene, accelRegistry());
        engine::RenderRequest request;
        request.settings = scene->settings;
        renderer.render(request);
    } catch (const std::exception& error) {
        message = error.what();
    }
    EXPECT_NE(message.find("bad_leaf_size.json:3:"), std::string::npos) << message;
    EXPECT_NE(message.find("render.accelerator.leaf_size"), std::string::npos) << message;
}

TEST(OctreeParameters, BadValuesAreErrorsNamingTheKey) {
    for (const char* key : {"leaf_size\": 0", "leaf_size\": 1025", "max_depth\": 0", "max_depth\": 17"}) {
        const std::string message = acceleratorError(std::string(R"({"type": "octree", ")") + key + "}");
        const std::string name = std::string(key).substr(0, std::string(key).find('"'));
        EXPECT_NE(message.find("render.accelerator." + name), std::string::npos) << key << ": " << message;
    }
    EXPECT_NE(acceleratorError(R"({"type": "octree", "empty_bonus": 0.5})").find("empty_bonus"), std::string::npos);
    EXPECT_EQ(acceleratorError(R"({"type": "octree", "leaf_size": 1024, "max_depth": 16})"), "");
}

// Boxes in a unit cube, some flat (lying in a plane), some long.
std::vector<engine::Bounds3> randomBoxes(int count, std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<engine::Bounds3> boxes(count);
    for (int i = 0; i < count; ++i) {
        const glm::vec3 p(unit(random), unit(random), unit(random));
        glm::vec3 size = 0.05f * glm::vec3(unit(random), unit(random), unit(random));
        if (i % 7 == 0) size[i % 3] = 0.0f;
        if (i % 11 == 0) size[(i + 1) % 3] = 0.8f;
        boxes[i].extend(p);
        boxes[i].extend(p + size);
    }
    return boxes;
}

// The two spatial indices have one interface (build, traverse): the same tests check both.
template <class Index>
class SpatialIndex : public testing::Test {};
using Indices = testing::Types<accel::KdTree, accel::Octree>;
TYPED_TEST_SUITE(SpatialIndex, Indices);

// A random ray from around the unit cube towards a point of it; every fifth is parallel to
// one family of planes.
engine::Ray randomRay(std::mt19937& random, int k) {
    std::uniform_real_distribution<float> unit(-0.2f, 1.2f);
    engine::Ray ray;
    ray.origin = {unit(random), unit(random), unit(random)};
    ray.direction = glm::vec3(unit(random), unit(random), unit(random)) - ray.origin;
    if (k % 5 == 0) ray.direction[k % 3] = 0.0f;
    return ray;
}

// Brute force: a ray that crosses a box within (tMin, tMax) meets that box in a leaf; and the
// leaves come front to back, so that a search for the nearest box the ray enters may stop at
// the first leaf holding one nearer than the leaves to come, and still find the nearest.
TYPED_TEST(SpatialIndex, VisitsEveryBoxARayCrossesFrontToBackAndFewOthers) {
    const std::vector<engine::Bounds3> boxes = randomBoxes(3000, 5);
    TypeParam index;
    index.build(boxes, {});
    std::mt19937 random(9);
    std::size_t visitedTotal = 0, crossedTotal = 0;
    for (int k = 0; k < 400; ++k) {
        const engine::Ray ray = randomRay(random, k);
        std::vector<char> visited(boxes.size(), 0);
        index.traverse(ray, 0.0f, 2.0f, [&](std::span<const std::uint32_t> primitives) {
            for (const std::uint32_t primitive : primitives) visited[primitive] = 1;
            return 2.0f;
        });
        float nearestEntry = 2.0f;
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            float tMin = 0.0f, tMax = 2.0f;
            const bool crosses = accel::clipToBox(ray, boxes[i], tMin, tMax);
            if (crosses && tMax - tMin > 1e-6f) {
                EXPECT_TRUE(visited[i]) << "ray " << k << ", box " << i;
                nearestEntry = std::min(nearestEntry, tMin);
            }
            crossedTotal += crosses;
            visitedTotal += visited[i];
        }
        float found = 2.0f;
        index.traverse(ray, 0.0f, 2.0f, [&](std::span<const std::uint32_t> primitives) {
            for (const std::uint32_t primitive : primitives) {
                float tMin = 0.0f, tMax = 2.0f;
                if (accel::clipToBox(ray, boxes[primitive], tMin, tMax) && tMax - tMin > 1e-6f) found = std::min(found, tMin);
            }
            return found;
        });
        EXPECT_EQ(found, nearestEntry) << "ray " << k;
    }
    // The index visits a small multiple of the boxes crossed, far from all of them.
    EXPECT_LT(visitedTotal, 8 * crossedTotal);
    EXPECT_LT(visitedTotal, 400 * boxes.size() / 10);
}

TYPED_TEST(SpatialIndex, StopsAtTheDepthLimitAndAtAHitBeforeFartherLeaves) {
    const std::vector<engine::Bounds3> boxes = randomBoxes(2000, 6);
    TypeParam index;
    typename TypeParam::Parameters parameters;
    parameters.maxDepth = 2;
    index.build(boxes, parameters);
    EXPECT_EQ(index.depth(), 2);
    parameters.maxDepth = 12;
    index.build(boxes, parameters);
    EXPECT_GT(index.depth(), 2);
    EXPECT_LE(index.depth(), 12);
    // Returning a bound stops the walk before leaves beyond it.
    engine::Ray ray;
    ray.origin = {-0.5f, 0.5f, 0.5f};
    ray.direction = {1.0f, 0.0f, 0.0f};
    int leaves = 0, leavesToEnd = 0;
    index.traverse(ray, 0.0f, 10.0f, [&](std::span<const std::uint32_t>) { return ++leaves, 0.6f; });
    index.traverse(ray, 0.0f, 10.0f, [&](std::span<const std::uint32_t>) { return ++leavesToEnd, 10.0f; });
    EXPECT_LT(leaves, leavesToEnd);
    EXPECT_GT(leaves, 0);
}

// Deterministic: two builds over the same boxes give the same leaves in the same order.
TYPED_TEST(SpatialIndex, IsTheSameForTheSameBoxes) {
    const std::vector<engine::Bounds3> boxes = randomBoxes(1500, 8);
    TypeParam a, b;
    a.build(boxes, {});
    b.build(boxes, {});
    EXPECT_EQ(a.nodeCount(), b.nodeCount());
    EXPECT_EQ(a.depth(), b.depth());
    auto leafSequence = [](const TypeParam& index, const engine::Ray& ray) {
        std::vector<std::uint32_t> sequence;
        index.traverse(ray, 0.0f, 10.0f, [&](std::span<const std::uint32_t> primitives) {
            sequence.insert(sequence.end(), primitives.begin(), primitives.end());
            return 10.0f;
        });
        return sequence;
    };
    std::mt19937 random(10);
    for (int k = 0; k < 20; ++k) {
        const engine::Ray ray = randomRay(random, k);
        const std::vector<std::uint32_t> sequence = leafSequence(a, ray);
        EXPECT_EQ(sequence, leafSequence(b, ray)) << "ray " << k;
    }
}

}  // namespace

// Scene evaluation: parent chains, animation at t, material resolution, lights and cameras.

#include <engine/scene.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <memory>

using namespace engine;

namespace {

struct StubMaterial : Material {
    glm::vec3 eval(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return {}; }
    float pdf(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceInteraction&, const glm::vec3&, glm::vec2, float) const override {
        return std::nullopt;
    }
    glm::vec3 albedo(const SurfaceInteraction&) const override { return {}; }
};

struct StubCamera : Camera {
    Ray generateRay(const CameraSample&, float) const override { return {}; }
    float pixelSpreadAngle(int, int) const override { return 0; }
};

// A light with a unit-square surface that records the bounds it was prepared with.
struct FakeAreaLight : Light {
    std::optional<LightSample> sample(const glm::vec3&, glm::vec2) const override { return std::nullopt; }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    std::shared_ptr<const Shape> shape() const override { return surface; }
    void preprocess(const Bounds3& bounds) override { prepared = bounds; }
    std::shared_ptr<const Shape> surface;
    Bounds3 prepared;
};

struct StubEnvironment : Environment {
    std::optional<LightSample> sample(const glm::vec3&, glm::vec2) const override { return std::nullopt; }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0; }
};

// A triangle whose faces use slots 0 and 2.
std::shared_ptr<const Shape> twoTriangles(std::vector<std::shared_ptr<const Material>> own = {}) {
    TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.indices = {0, 1, 2, 0, 2, 1};
    mesh.faceMaterials = {0, 2};
    auto shape = std::make_shared<MeshShape>(mesh);
    shape->materials = std::move(own);
    return shape;
}

struct SceneFixture : ::testing::Test {
    Scene scene;
    std::shared_ptr<StubMaterial> fallback = std::make_shared<StubMaterial>();
    std::shared_ptr<StubMaterial> red = std::make_shared<StubMaterial>();
    std::shared_ptr<StubMaterial> blue = std::make_shared<StubMaterial>();

    void SetUp() override {
        scene.defaultMaterial = fallback;
        scene.cameras.push_back({"main", std::make_shared<StubCamera>(), -1});
        scene.geometries.push_back(std::make_shared<StaticGeometry>(twoTriangles({nullptr, blue})));
        scene.geometryNames.push_back("tris");
    }
    int addNode(const std::string& name, int parent, glm::vec3 translation, int geometry = -1) {
        SceneNode node;
        node.name = name;
        node.parent = parent;
        node.transform.translation = translation;
        node.geometry = geometry;
        scene.nodes.push_back(node);
        const int index = static_cast<int>(scene.nodes.size()) - 1;
        if (parent >= 0) scene.nodes[static_cast<std::size_t>(parent)].children.push_back(index);
        else scene.roots.push_back(index);
        return index;
    }
};

}  // namespace

TEST_F(SceneFixture, WorldFromNodeFollowsParentsAndAnimation) {
    const int root = addNode("root", -1, {1, 0, 0});
    const int child = addNode("child", root, {0, 2, 0});
    scene.nodes[0].animation.translation.keys = {{0.0, {0, 0, 0}}, {2.0, {10, 0, 0}}};
    EXPECT_TRUE(scene.isAnimated());
    EXPECT_EQ(scene.findNode("child"), child);
    EXPECT_EQ(scene.findNode("nope"), -1);
    const glm::vec4 origin = scene.worldFromNode(child, 1.0) * glm::vec4(0, 0, 0, 1);
    EXPECT_EQ(glm::vec3(origin), glm::vec3(5, 2, 0));
    EXPECT_THROW(scene.worldFromNode(7, 0.0), Error);
}

TEST_F(SceneFixture, InstancesResolveMaterialsPerSlot) {
    const int a = addNode("a", -1, {0, 0, 0}, 0);
    addNode("b", a, {3, 0, 0}, 0);
    scene.nodes[1].materials = {red};  // one entry overrides every slot
    EXPECT_FALSE(scene.isAnimated());
    const EvaluatedScene evaluated = scene.evaluate(0.0);
    ASSERT_EQ(evaluated.instances.size(), 2u);
    const Instance& first = evaluated.instances[0];
    // Slot 0: the shape has none -> default; slot 1: the shape's blue; slot 2: default.
    ASSERT_EQ(first.materialBySlot.size(), 3u);
    EXPECT_EQ(first.materialBySlot[0], fallback.get());
    EXPECT_EQ(first.materialBySlot[1], blue.get());
    EXPECT_EQ(first.materialBySlot[2], fallback.get());
    EXPECT_EQ(first.objectId, 1u);
    const Instance& second = evaluated.instances[1];
    EXPECT_EQ(second.objectId, 2u);
    for (const Material* m : second.materialBySlot) EXPECT_EQ(m, red.get());
    EXPECT_EQ(glm::vec3(second.worldFromLocal[3]), glm::vec3(3, 0, 0));
    EXPECT_EQ(evaluated.bounds.upper, glm::vec3(4, 1, 0));
    EXPECT_EQ(evaluated.instances[0].shape, evaluated.instances[1].shape);  // one geometry, shared
}

TEST_F(SceneFixture, PerSlotNodeMaterialsAndInheritedVisibility) {
    const int a = addNode("a", -1, {0, 0, 0}, 0);
    addNode("hidden-by-parent", a, {0, 0, 0}, 0);
    addNode("shown", -1, {0, 0, 0}, 0);
    scene.nodes[0].visible = false;
    scene.nodes[2].materials = {red, nullptr};
    const EvaluatedScene evaluated = scene.evaluate(0.0);
    ASSERT_EQ(evaluated.instances.size(), 1u);
    EXPECT_EQ(evaluated.instances[0].objectId, 3u);
    EXPECT_EQ(evaluated.instances[0].materialBySlot[0], red.get());
    EXPECT_EQ(evaluated.instances[0].materialBySlot[1], blue.get());  // null entry: the shape's own
}

TEST_F(SceneFixture, LightsComeBeforeEnvironmentAndGetSurfaces) {
    addNode("a", -1, {0, 0, 0}, 0);
    auto light = std::make_shared<FakeAreaLight>();
    light->surface = std::make_shared<MeshShape>(TriangleMesh{{{0, 5, 0}, {1, 5, 0}, {0, 5, 1}}, {}, {}, {0, 1, 2}, {}});
    scene.lights.push_back(light);
    scene.environment = std::make_shared<StubEnvironment>();
    const EvaluatedScene evaluated = scene.evaluate(0.0);
    ASSERT_EQ(evaluated.lights.size(), 2u);
    EXPECT_EQ(evaluated.lights[0], light.get());
    EXPECT_EQ(evaluated.lights[1], scene.environment.get());
    EXPECT_EQ(evaluated.environment, scene.environment.get());
    ASSERT_EQ(evaluated.instances.size(), 2u);
    const Instance& surface = evaluated.instances[1];
    EXPECT_EQ(surface.lightIndex, 0);
    EXPECT_EQ(surface.objectId, 0x80000000u);
    EXPECT_EQ(surface.materialBySlot, std::vector<const Material*>{fallback.get()});
    // preprocess saw the geometry only; the scene bounds include the light's surface.
    EXPECT_EQ(light->prepared.upper, glm::vec3(1, 1, 0));
    EXPECT_EQ(evaluated.bounds.upper, glm::vec3(1, 5, 1));
}

TEST_F(SceneFixture, CameraSelection) {
    const int rig = addNode("rig", -1, {0, 0, 7});
    scene.cameras.push_back({"side", std::make_shared<StubCamera>(), rig});
    EXPECT_EQ(scene.evaluate(0.0).camera, scene.cameras[0].camera.get());
    scene.settings.camera = "side";
    EvaluatedScene evaluated = scene.evaluate(0.0);
    EXPECT_EQ(evaluated.camera, scene.cameras[1].camera.get());
    EXPECT_EQ(glm::vec3(evaluated.worldFromCamera[3]), glm::vec3(0, 0, 7));
    EXPECT_EQ(scene.evaluate(0.0, "main").camera, scene.cameras[0].camera.get());
    try {
        scene.evaluate(0.0, "top");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "unknown camera \"top\"; the scene's cameras are: main, side");
    }
    scene.cameras.clear();
    EXPECT_THROW(scene.evaluate(0.0), Error);
}

TEST_F(SceneFixture, MissingDefaultMaterialIsAnError) {
    addNode("a", -1, {0, 0, 0}, 0);
    scene.defaultMaterial = nullptr;
    EXPECT_THROW(scene.evaluate(0.0), Error);
    scene.nodes[0].materials = {red};
    EXPECT_NO_THROW(scene.evaluate(0.0));
}

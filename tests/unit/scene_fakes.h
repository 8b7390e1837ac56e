#pragma once

// Small stand-ins for every category, registered in a local Registry, so that the scene
// loader's tests depend on no plugin and no built-in type. Each fake reads a few keys the
// way a real plugin would, so unknown-key and type errors can be exercised.

#include <engine/camera.h>
#include <engine/geometry.h>
#include <engine/integrator.h>
#include <engine/light.h>
#include <engine/material.h>
#include <engine/registry.h>
#include <engine/texture.h>

#include <memory>

namespace scene_fakes {

using namespace engine;

struct FakeTexture : Texture {
    explicit FakeTexture(glm::vec3 c) : colour(c) {}
    glm::vec3 eval(const TextureCoord&) const override { return colour; }
    glm::vec3 average() const override { return colour; }
    glm::vec3 colour;
};

struct FakeMaterial : Material {
    explicit FakeMaterial(std::shared_ptr<Texture> t) : albedoTexture(std::move(t)) {}
    glm::vec3 eval(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return {}; }
    float pdf(const SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceInteraction&, const glm::vec3&, glm::vec2, float) const override {
        return std::nullopt;
    }
    glm::vec3 albedo(const SurfaceInteraction&) const override { return albedoTexture->average(); }
    std::shared_ptr<Texture> albedoTexture;
};

struct FakeIntegrator : Integrator {
    explicit FakeIntegrator(int depth) : maxDepth(depth) {}
    glm::vec3 radiance(const Ray&, const RenderContext&, Rng&) const override { return {}; }
    int maxDepth;
};

struct FakeAccelerator : Accelerator {
    void build(const EvaluatedScene&) override {}
    bool intersect(const Ray&, Hit&) const override { return false; }
    bool occluded(const Ray&) const override { return false; }
    AcceleratorStats stats() const override { return {}; }
};

// A sphere stand-in: a single triangle spanning [-radius, radius] on x and y.
struct FakeSphere : Geometry {
    explicit FakeSphere(float r) : radius(r) {
        TriangleMesh mesh;
        mesh.positions = {{-r, -r, 0}, {r, -r, 0}, {0, r, 0}};
        mesh.indices = {0, 1, 2};
        shape = std::make_shared<MeshShape>(mesh);
    }
    std::shared_ptr<const Shape> evaluate(double) const override { return shape; }
    float radius;
    std::shared_ptr<const Shape> shape;
};

struct FakeLight : Light {
    explicit FakeLight(glm::vec3 p) : position(p) {}
    std::optional<LightSample> sample(const glm::vec3&, glm::vec2) const override { return std::nullopt; }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    glm::vec3 position;
};

struct FakeEnvironment : Environment {
    explicit FakeEnvironment(glm::vec3 c) : colour(c) {}
    std::optional<LightSample> sample(const glm::vec3&, glm::vec2) const override { return std::nullopt; }
    float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0; }
    glm::vec3 colour;
};

struct FakeCamera : Camera {
    explicit FakeCamera(float f) : fov(f) {}
    Ray generateRay(const CameraSample&, float) const override { return {}; }
    float pixelSpreadAngle(int, int) const override { return 0; }
    float fov;
};

inline void addType(Registry& registry, Category category, const std::string& type, Factory factory) {
    registry.add(TypeInfo{category, type, "test fake", "<test>", std::move(factory)});
}

inline Registry makeFakeRegistry() {
    Registry registry;
    addType(registry, Category::Texture, "checker", [](const Properties& p, HostServices&) {
        const glm::vec3 a = p.getColor("a", glm::vec3(1.0f));
        p.getColor("b", glm::vec3(0.0f));
        return std::make_shared<FakeTexture>(a);
    });
    addType(registry, Category::Texture, "mix", [](const Properties& p, HostServices& s) {
        return std::make_shared<FakeTexture>(s.getTexture(p, "of", glm::vec3(0.0f))->average());
    });
    addType(registry, Category::Material, "diffuse", [](const Properties& p, HostServices& s) {
        return std::make_shared<FakeMaterial>(s.getTexture(p, "albedo", glm::vec3(0.5f)));
    });
    addType(registry, Category::Material, "mirror", [](const Properties&, HostServices&) {
        return std::make_shared<FakeMaterial>(std::make_shared<ConstantTexture>(glm::vec3(1.0f)));
    });
    addType(registry, Category::Geometry, "sphere", [](const Properties& p, HostServices&) {
        return std::make_shared<FakeSphere>(p.get<float>("radius", 1.0f, Range::positive()));
    });
    addType(registry, Category::Light, "point", [](const Properties& p, HostServices&) {
        p.getColor("intensity", glm::vec3(1.0f));
        return std::make_shared<FakeLight>(p.getRequired<glm::vec3>("position"));
    });
    addType(registry, Category::Environment, "constant", [](const Properties& p, HostServices&) {
        return std::make_shared<FakeEnvironment>(p.getColor("color", glm::vec3(1.0f)));
    });
    addType(registry, Category::Camera, "pinhole", [](const Properties& p, HostServices&) {
        return std::make_shared<FakeCamera>(p.get<float>("fov", 45.0f, Range{0.0, 180.0, true}));
    });
    // The loader creates the render block's integrator and accelerator once, to check their keys.
    addType(registry, Category::Integrator, "path", [](const Properties& p, HostServices&) {
        return std::make_shared<FakeIntegrator>(p.get<int>("max_depth", 8, Range{1, 1024}));
    });
    addType(registry, Category::Integrator, "normals",
            [](const Properties&, HostServices&) { return std::make_shared<FakeIntegrator>(0); });
    addType(registry, Category::Accelerator, "embree",
            [](const Properties&, HostServices&) { return std::make_shared<FakeAccelerator>(); });
    return registry;
}

}  // namespace scene_fakes

// End to end: the path integrator's direct lighting of a floor, through Embree, against a
// quadrature of eval() times the incoming radiance. Light sampling and BSDF sampling are
// combined by MIS there, so the estimate is right only if every light's pdf matches its
// sampler and every material's pdf matches its sampler.

#include "shading_test_support.h"

#include <engine/accelerator.h>
#include <engine/integrator.h>
#include <engine/light.h>
#include <engine/material.h>
#include <engine/scene.h>

#include <gtest/gtest.h>

using namespace engine;
using engine::test::integrateSphere;
using engine::test::make;

namespace {

// A 40 x 40 m floor in the plane y = 0, facing +y, lit by one light.
class FloorScene {
public:
    FloorScene(std::shared_ptr<Material> material, std::shared_ptr<Light> light) : material_(std::move(material)) {
        TriangleMesh floor;
        floor.positions = {{-20, 0, -20}, {-20, 0, 20}, {20, 0, 20}, {20, 0, -20}};
        floor.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from +y
        Instance instance;
        instance.shape = std::make_shared<MeshShape>(std::move(floor));
        instance.materialBySlot = {material_.get()};
        instance.objectId = 1;
        scene_.instances.push_back(instance);
        scene_.bounds = instance.shape->bounds();
        light_ = std::move(light);
        light_->preprocess(scene_.bounds);
        scene_.lights = {light_.get()};
        if (light_->isInfinite()) scene_.environment = light_.get();
        if (auto shape = light_->shape()) {
            Instance emitter;
            emitter.shape = shape;
            emitter.materialBySlot = {material_.get()};
            emitter.lightIndex = 0;
            scene_.instances.push_back(emitter);
        }
        test::TestServices services;
        accelerator_ = std::static_pointer_cast<Accelerator>(
            services.registry.create(Category::Accelerator, test::properties(R"({"type": "embree"})"), services));
        accelerator_->build(scene_);
        // max_depth 1: direct light only (the floor cannot light itself anyway).
        integrator_ = std::static_pointer_cast<Integrator>(
            services.registry.create(Category::Integrator, test::properties(R"({"type": "path", "max_depth": 1})"), services));
        context_.scene = &scene_;
        context_.accelerator = accelerator_.get();
    }

    // Mean radiance the path integrator finds along `ray`, over many independent paths.
    double estimate(const Ray& ray, int paths) const {
        double sum = 0.0;
        for (int i = 0; i < paths; ++i) {
            Rng rng(std::uint64_t(i), 77);
            sum += integrator_->radiance(ray, context_, rng).g;
        }
        return sum / paths;
    }

    // Direct light at the floor point `p` towards wo by quadrature: eval() times the radiance
    // arriving from each direction, which the light's shape or the environment provides.
    double reference(const glm::vec3& p, const glm::vec3& wo) const {
        SurfaceInteraction si;
        si.position = p;
        si.geometricNormal = si.shadingNormal = {0, 1, 0};
        si.material = material_.get();
        return integrateSphere(
            [&](const glm::vec3& local) {
                const glm::vec3 wi(local.x, local.z, local.y);  // the grid's pole along +y
                if (wi.y <= 0.0f) return 0.0;
                const double f = material_->eval(si, wo, wi).g;
                if (f == 0.0) return 0.0;
                if (light_->isInfinite()) return f * light_->environment(wi).g;
                Ray ray{p + 1e-4f * glm::vec3(0, 1, 0), wi, 0.0f, kInfinity};
                Hit hit;
                if (!accelerator_->intersect(ray, hit) || scene_.instances[hit.instance].lightIndex != 0) return 0.0;
                // Light shapes are in world space, so the hit's normal is the light's normal.
                return f * light_->emitted(glm::normalize(hit.geometricNormal), -wi).g;
            },
            1024, 1024);
    }

private:
    std::shared_ptr<Material> material_;
    std::shared_ptr<Light> light_;
    EvaluatedScene scene_;
    std::shared_ptr<Accelerator> accelerator_;
    std::shared_ptr<Integrator> integrator_;
    RenderContext context_;
};

void expectPathTracerMatchesQuadrature(const std::string& materialJson, std::shared_ptr<Light> light) {
    const FloorScene scene(make<Material>(materialJson), light);
    const glm::vec3 p(0.3f, 0.0f, -0.2f);
    const glm::vec3 eye(-1.0f, 1.5f, 2.0f);
    const Ray ray{eye, glm::normalize(p - eye), 0.0f, kInfinity};
    const double expected = scene.reference(p, glm::normalize(eye - p));
    const double measured = scene.estimate(ray, 40000);
    ASSERT_GT(expected, 0.0);
    EXPECT_NEAR(measured, expected, 0.02 * expected) << materialJson;
}

}  // namespace

const char* const kDiffuse = R"({"type": "diffuse", "albedo": 0.8})";
const char* const kGlossy = R"({"type": "glossy", "albedo": 0.5, "specular": 0.3, "roughness": 0.4})";

TEST(LightTransport, QuadLightOverDiffuseAndGlossyFloors) {
    const char* quad = R"({"type": "quad", "center": [0.5, 1.2, 0], "u": [1, 0, 0], "v": [0, 0, 1.5], "radiance": 5})";
    expectPathTracerMatchesQuadrature(kDiffuse, make<Light>(quad));
    expectPathTracerMatchesQuadrature(kGlossy, make<Light>(quad));
}

// A curved light close to the floor: shadow rays that ignored the origin offset made the
// sphere shadow itself wherever it was seen obliquely (about 15% too dark here).
TEST(LightTransport, SphereLightOverDiffuseAndGlossyFloors) {
    const char* sphere = R"({"type": "sphere", "center": [0.2, 1.0, -0.5], "radius": 0.4, "radiance": 4})";
    expectPathTracerMatchesQuadrature(kDiffuse, make<Light>(sphere));
    expectPathTracerMatchesQuadrature(kGlossy, make<Light>(sphere));
}

TEST(LightTransport, ImageEnvironmentOverDiffuseAndGlossyFloors) {
    test::TempDir dir;
    // A bright sun-like texel over a varying sky.
    Image image = test::blankImage(32, 16, 3);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 32; ++x) {
            float* p = image.at(x, y);
            const float value = x == 10 && y == 5 ? 300.0f : 0.2f + 0.02f * float(x) + 0.1f * float(y % 3);
            p[0] = p[1] = p[2] = value;
        }
    }
    writeImage(dir.path() / "env.exr", image, {PixelFormat::Float});
    const char* env = R"({"type": "image", "file": "env.exr", "rotate": 20})";
    expectPathTracerMatchesQuadrature(kDiffuse, make<Environment>(env, dir.path()));
    expectPathTracerMatchesQuadrature(kGlossy, make<Environment>(env, dir.path()));
}


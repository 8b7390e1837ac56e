// Ray throughput of the engine's render loop against a bare Embree loop over the same rays,
// on a heightfield of about one million triangles, in one process.
//
//   build/bin/ray_bench [--width W] [--height H] [--repeats N] [--grid N]
//
// Primary: the engine renders 1 sample per pixel with an integrator that returns the hit's
// unit normal, so the engine side pays for its render loop (tiles, per-pixel random
// streams, filter sampling, camera transform, accumulation) and the accelerator interface;
// the bare loop generates the same pixel-centre camera rays and calls rtcIntersect1,
// normalizing Ng.
// Shadow: each primary hit also casts one shadow ray towards a point light (rtcOccluded1).
// Both loops run over the same 32x32 tiles with TBB on every core. Each figure is the best
// of N repeats. The last line is engine_vs_embree_primary_ratio=<engine / bare>.

#include "grid_mesh.h"

#include <engine/geometry.h>
#include <engine/integrator.h>
#include <engine/render.h>
#include <engine/scene.h>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

struct BenchOptions {
    int width = 1024;
    int height = 768;
    int repeats = 5;
    int grid = 710;  // vertices per side: 2 * 709^2 = 1,005,362 triangles
};

BenchOptions parseArguments(int argc, char** argv) {
    BenchOptions options;
    for (int i = 1; i + 1 < argc; i += 2) {
        const int value = std::atoi(argv[i + 1]);
        if (value <= 0) {
            std::fprintf(stderr, "ray_bench: %s needs a positive integer\n", argv[i]);
            std::exit(2);
        }
        if (!std::strcmp(argv[i], "--width")) options.width = value;
        else if (!std::strcmp(argv[i], "--height")) options.height = value;
        else if (!std::strcmp(argv[i], "--repeats")) options.repeats = value;
        else if (!std::strcmp(argv[i], "--grid")) options.grid = std::max(2, value);
        else {
            std::fprintf(stderr, "ray_bench: unknown option %s\n", argv[i]);
            std::exit(2);
        }
    }
    return options;
}

// Rolling hills over [-1, 1]^2, so that neighbouring rays hit different triangles.
engine::TriangleMesh heightfield(int n) {
    engine::TriangleMesh mesh;
    mesh.positions.reserve(std::size_t(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float x = -1.0f + 2.0f * i / float(n - 1), z = -1.0f + 2.0f * j / float(n - 1);
            const float y = 0.08f * std::sin(9.0f * x) * std::cos(7.0f * z) + 0.03f * std::sin(31.0f * x + 17.0f * z);
            mesh.positions.emplace_back(x, y, z);
        }
    bench::addGridTriangles(mesh, n);
    return mesh;
}

// A pinhole camera looking down at the field; the engine and the bare loop share it.
class BenchCamera final : public engine::Camera {
public:
    engine::Ray generateRay(const engine::CameraSample& sample, float aspect) const override {
        const float tanHalf = std::tan(engine::radians(45.0f) * 0.5f);
        const glm::vec3 forward = glm::normalize(target_ - eye_);
        const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
        const glm::vec3 up = glm::cross(right, forward);
        const float sx = (2.0f * sample.film.x - 1.0f) * tanHalf * aspect;
        const float sy = (1.0f - 2.0f * sample.film.y) * tanHalf;
        engine::Ray ray;
        ray.origin = eye_;
        ray.direction = glm::normalize(forward + sx * right + sy * up);
        return ray;
    }
    float pixelSpreadAngle(int, int imageHeight) const override { return engine::radians(45.0f) / float(imageHeight); }

private:
    glm::vec3 eye_{0.0f, 1.3f, 1.7f};
    glm::vec3 target_{0.0f, 0.0f, 0.0f};
};

const glm::vec3 kLightPosition(0.6f, 2.0f, 0.4f);

// The engine's primary-ray work, the same as the bare loop's: the nearest hit through the
// accelerator interface and its unit geometric normal.
class HitNormalIntegrator final : public engine::Integrator {
public:
    glm::vec3 radiance(const engine::Ray& ray, const engine::RenderContext& context, engine::Rng&) const override {
        engine::Hit hit;
        if (!context.accelerator->intersect(ray, hit)) return glm::vec3(0.0f);
        return glm::normalize(hit.geometricNormal);
    }
};

// Primary work plus one shadow ray towards a point light, offset as the bare loop does.
class ShadowIntegrator final : public engine::Integrator {
public:
    glm::vec3 radiance(const engine::Ray& ray, const engine::RenderContext& context, engine::Rng&) const override {
        engine::Hit hit;
        if (!context.accelerator->intersect(ray, hit)) return glm::vec3(0.0f);
        const glm::vec3 n = glm::normalize(hit.geometricNormal);
        engine::Ray shadow;
        shadow.origin = ray.at(hit.t) + 1e-4f * n;
        const glm::vec3 toLight = kLightPosition - shadow.origin;
        const float distance = glm::length(toLight);
        shadow.direction = toLight / distance;
        shadow.tMax = distance * (1.0f - 1e-4f);
        return context.accelerator->occluded(shadow) ? glm::vec3(0.0f) : n;
    }
};

template <class F>
double bestSeconds(int repeats, F&& run) {
    double best = 1e30;
    for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        run();
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
}

// The bare loop: same tiles, same pixel-centre rays, Embree called directly.
double bareEmbreeSeconds(RTCScene scene, const engine::Camera& camera, const BenchOptions& options, bool shadows,
                         std::vector<float>& sink) {
    const int w = options.width, h = options.height, tilesX = (w + 31) / 32, tiles = tilesX * ((h + 31) / 32);
    const float aspect = float(w) / float(h);
    return bestSeconds(1, [&] {
        tbb::parallel_for(0, tiles, [&](int tile) {
            const int x0 = (tile % tilesX) * 32, y0 = (tile / tilesX) * 32;
            for (int y = y0; y < std::min(y0 + 32, h); ++y)
                for (int x = x0; x < std::min(x0 + 32, w); ++x) {
                    const engine::Ray ray = camera.generateRay({{(x + 0.5f) / w, (y + 0.5f) / h}, {0.5f, 0.5f}}, aspect);
                    RTCIntersectContext context;
                    rtcInitIntersectContext(&context);
                    RTCRayHit rh{};
                    rh.ray = {ray.origin.x, ray.origin.y, ray.origin.z, 0.0f,
                              ray.direction.x, ray.direction.y, ray.direction.z, 0.0f,
                              engine::kInfinity, 0xffffffffu, 0, 0};
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(scene, &context, &rh);
                    float value = 0.0f;
                    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                        const glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
                        value = n.y;
                        if (shadows) {
                            const glm::vec3 p = ray.at(rh.ray.tfar) + 1e-4f * n;
                            const glm::vec3 toLight = kLightPosition - p;
                            const float distance = glm::length(toLight);
                            RTCRay shadow = {p.x, p.y, p.z, 0.0f, toLight.x / distance, toLight.y / distance,
                                             toLight.z / distance, 0.0f, distance * (1.0f - 1e-4f), 0xffffffffu, 0, 0};
                            rtcOccluded1(scene, &context, &shadow);
                            if (shadow.tfar < 0.0f) value = 0.0f;
                        }
                    }
                    sink[std::size_t(y) * w + x] = value;
                }
        });
    });
}

}  // namespace

int main(int argc, char** argv) {
    const BenchOptions options = parseArguments(argc, argv);
    const double rays = double(options.width) * options.height;

    engine::TriangleMesh mesh = heightfield(options.grid);
    const std::size_t triangles = mesh.triangleCount();

    // The engine's side: a one-node scene rendered through the registry's Embree accelerator.
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::Registrar registrar("ray_bench");
    registrar.add<engine::Integrator>("bench_hit_normal", "primary rays only",
                                      [](const engine::Properties&, engine::HostServices&) { return std::make_shared<HitNormalIntegrator>(); });
    registrar.add<engine::Integrator>("bench_shadow", "primary and shadow rays",
                                      [](const engine::Properties&, engine::HostServices&) { return std::make_shared<ShadowIntegrator>(); });
    for (engine::TypeInfo& info : registrar.takeStaged()) registry.add(std::move(info));

    auto camera = std::make_shared<BenchCamera>();
    engine::Scene scene;
    scene.geometries.push_back(std::make_shared<engine::StaticGeometry>(std::make_shared<engine::MeshShape>(mesh)));
    scene.geometryNames.push_back("heightfield");
    engine::SceneNode node;
    node.name = "heightfield";
    node.geometry = 0;
    scene.nodes.push_back(node);
    scene.roots.push_back(0);
    scene.cameras.push_back({"bench", camera, -1});
    engine::BasicHostServices services(registry);
    scene.defaultMaterial = services.create<engine::Material>("diffuse", engine::Properties(engine::Value::makeObject(), "bench", {}));

    engine::Renderer renderer(scene, registry);
    engine::RenderRequest request;
    request.settings.width = options.width;
    request.settings.height = options.height;
    request.settings.samplesPerPixel = 1;
    request.settings.filter = engine::PixelFilter::Box;
    request.settings.filterRadius = 1e-3f;  // pixel-centre rays, as in the bare loop

    // The bare side: the same triangles in one Embree scene of the same build quality.
    RTCDevice device = rtcNewDevice("threads=0");
    RTCScene bare = rtcNewScene(device);
    rtcSetSceneBuildQuality(bare, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions.data(), 0,
                               sizeof(glm::vec3), mesh.positions.size());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                               3 * sizeof(std::uint32_t), triangles);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(bare, geometry);
    rtcReleaseGeometry(geometry);
    const auto buildStart = std::chrono::steady_clock::now();
    rtcCommitScene(bare);
    const double bareBuild = std::chrono::duration<double>(std::chrono::steady_clock::now() - buildStart).count();
    std::vector<float> sink(std::size_t(options.width) * options.height);

    // Engine and bare runs alternate, so that a change in machine load during the benchmark
    // affects both sides alike.
    request.settings.integrator = engine::RenderObjectChoice("bench_hit_normal");
    const engine::RenderResult first = renderer.render(request);  // builds the BVH, warms up
    const double engineBuild = first.accelerator.buildSeconds;
    const std::size_t engineBytes = first.accelerator.memoryBytes;
    bareEmbreeSeconds(bare, *camera, options, false, sink);  // warms up
    double enginePrimary = 1e30, barePrimary = 1e30, engineShadow = 1e30, bareShadow = 1e30;
    for (int r = 0; r < options.repeats; ++r) {
        request.settings.integrator = engine::RenderObjectChoice("bench_hit_normal");
        enginePrimary = std::min(enginePrimary, renderer.render(request).seconds);
        barePrimary = std::min(barePrimary, bareEmbreeSeconds(bare, *camera, options, false, sink));
        request.settings.integrator = engine::RenderObjectChoice("bench_shadow");
        engineShadow = std::min(engineShadow, renderer.render(request).seconds);
        bareShadow = std::min(bareShadow, bareEmbreeSeconds(bare, *camera, options, true, sink));
    }
    rtcReleaseScene(bare);
    rtcReleaseDevice(device);

    const double primaryRatio = barePrimary / enginePrimary;
    const double shadowRatio = bareShadow / engineShadow;
    std::printf("scene: heightfield, %zu triangles; image %dx%d, 1 ray per pixel, best of %d\n", triangles,
                options.width, options.height, options.repeats);
    std::printf("bvh build: engine %.3f s (%s), bare embree %.3f s\n", engineBuild, first.accelerator.description.c_str(),
                bareBuild);
    std::printf("bvh memory: engine %.1f bytes/triangle\n", double(engineBytes) / double(triangles));
    std::printf("primary rays: engine %.2f Mrays/s, bare embree %.2f Mrays/s\n", rays / enginePrimary * 1e-6,
                rays / barePrimary * 1e-6);
    std::printf("primary+shadow rays: engine %.2f Mrays/s, bare embree %.2f Mrays/s (ratio %.3f)\n",
                2.0 * rays / engineShadow * 1e-6, 2.0 * rays / bareShadow * 1e-6, shadowRatio);
    std::printf("engine_vs_embree_primary_ratio=%.3f\n", primaryRatio);
    return 0;
}

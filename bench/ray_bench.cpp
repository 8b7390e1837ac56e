// Ray throughput of the engine's render loop against a bare Embree loop over the same rays,
// on a heightfield of about one million triangles (with vertex normals and uvs), in one process.
//
//   build/bin/ray_bench [--width W] [--height H] [--repeats N] [--grid N]
//
// The engine renders 1 sample per pixel through Renderer::render with integrators that do a
// render's per-hit work: RenderContext::interaction (the instance's transform and material,
// the shading normal and uv interpolated from the vertices), reduced to a colour. Two ways:
//   single: Integrator::radiance, one ray at a time through Accelerator::intersect/occluded;
//   packet: Integrator::radianceBatch over the tile's camera rays, through
//           Accelerator::intersectBatch/occludedBatch (Embree: packets of the CPU's native
//           width, 16, 8 or 4 rays), as the built-in integrators render.
// The bare loops generate the same pixel-centre camera rays and call rtcIntersect1 (single) or
// rtcIntersect16/8/4 on packets of the same native width in the renderer's order (packet), and
// normalize Ng; nothing more. Shadow: each hit also casts one shadow ray towards a point light
// (rtcOccluded1 / rtcOccluded16/8/4 on the hits' rays); rays are counted as traced, camera rays plus one per hit.
// Every loop runs over the same 32x32 tiles with TBB on every core; each figure is the best
// of N repeats, the engine and bare runs alternating. The last line is
// engine_vs_embree_primary_ratio=<engine packet Mrays/s / bare packet Mrays/s>.

#include "grid_mesh.h"

#include <engine/geometry.h>
#include <engine/integrator.h>
#include <engine/render.h>
#include <engine/scene.h>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <span>
#include <string>
#include <vector>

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

// Rolling hills over [-1, 1]^2, so that neighbouring rays hit different triangles, with the
// analytic normals and uvs over the square, so that a hit's shading interpolates both.
engine::TriangleMesh heightfield(int n) {
    engine::TriangleMesh mesh;
    mesh.positions.reserve(std::size_t(n) * n);
    mesh.normals.reserve(std::size_t(n) * n);
    mesh.uvs.reserve(std::size_t(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float x = -1.0f + 2.0f * i / float(n - 1), z = -1.0f + 2.0f * j / float(n - 1);
            const float y = 0.08f * std::sin(9.0f * x) * std::cos(7.0f * z) + 0.03f * std::sin(31.0f * x + 17.0f * z);
            const float dydx = 0.72f * std::cos(9.0f * x) * std::cos(7.0f * z) + 0.93f * std::cos(31.0f * x + 17.0f * z);
            const float dydz = -0.56f * std::sin(9.0f * x) * std::sin(7.0f * z) + 0.51f * std::cos(31.0f * x + 17.0f * z);
            mesh.positions.emplace_back(x, y, z);
            mesh.normals.push_back(glm::normalize(glm::vec3(-dydx, 1.0f, -dydz)));
            mesh.uvs.emplace_back(float(i) / float(n - 1), float(j) / float(n - 1));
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

// A render's per-hit work, reduced to a colour: the surface behind the hit (instance lookup,
// interpolated shading normal and uv, the material) through the code every integrator uses.
glm::vec3 shade(const engine::SurfaceInteraction& si) { return {si.shadingNormal.y, si.uv.x, si.uv.y}; }

// Primary rays one at a time: the nearest hit through Accelerator::intersect, then shade().
class SingleHitIntegrator : public engine::Integrator {
public:
    glm::vec3 radiance(const engine::Ray& ray, const engine::RenderContext& context, engine::Rng&) const override {
        engine::Hit hit;
        if (!context.accelerator->intersect(ray, hit)) return glm::vec3(0.0f);
        return shade(context.interaction(ray, hit));
    }
};

// The same work for a tile's camera rays at once, through Accelerator::intersectBatch.
class PacketHitIntegrator final : public SingleHitIntegrator {
public:
    void radianceBatch(std::span<const engine::Ray> rays, const engine::RenderContext& context, std::span<engine::Rng>,
                       std::span<glm::vec3> out) const override {
        std::vector<engine::Hit> hits(rays.size());
        context.accelerator->intersectBatch(rays, hits);
        for (std::size_t i = 0; i < rays.size(); ++i)
            out[i] = hits[i].t == engine::kInfinity ? glm::vec3(0.0f) : shade(context.interaction(rays[i], hits[i]));
    }
};

// Primary work plus, for each hit, a shadow ray towards a point light (RenderContext's).
class SingleShadowIntegrator : public engine::Integrator {
public:
    glm::vec3 radiance(const engine::Ray& ray, const engine::RenderContext& context, engine::Rng&) const override {
        engine::Hit hit;
        if (!context.accelerator->intersect(ray, hit)) return glm::vec3(0.0f);
        const engine::SurfaceInteraction si = context.interaction(ray, hit);
        const glm::vec3 toLight = kLightPosition - si.position;
        const float distance = glm::length(toLight);
        return context.visible(si, toLight / distance, distance) ? shade(si) : glm::vec3(0.0f);
    }
};

class PacketShadowIntegrator final : public SingleShadowIntegrator {
public:
    void radianceBatch(std::span<const engine::Ray> rays, const engine::RenderContext& context, std::span<engine::Rng>,
                       std::span<glm::vec3> out) const override {
        std::vector<engine::Hit> hits(rays.size());
        context.accelerator->intersectBatch(rays, hits);
        std::vector<engine::Ray> shadows;
        std::vector<std::size_t> owners;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            out[i] = glm::vec3(0.0f);
            if (hits[i].t == engine::kInfinity) continue;
            const engine::SurfaceInteraction si = context.interaction(rays[i], hits[i]);
            const glm::vec3 toLight = kLightPosition - si.position;
            const float distance = glm::length(toLight);
            shadows.push_back(engine::RenderContext::shadowRay(si, toLight / distance, distance));
            owners.push_back(i);
            out[i] = shade(si);
        }
        const auto blocked = std::make_unique<bool[]>(shadows.size());
        context.accelerator->occludedBatch(shadows, std::span<bool>(blocked.get(), shadows.size()));
        for (std::size_t j = 0; j < shadows.size(); ++j)
            if (blocked[j]) out[owners[j]] = glm::vec3(0.0f);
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

// Embree's packet calls by width.
template <int K>
struct EmbreeCalls;
template <>
struct EmbreeCalls<4> {
    using RayHit = RTCRayHit4;
    using Ray = RTCRay4;
    static constexpr auto intersect = rtcIntersect4;
    static constexpr auto occluded = rtcOccluded4;
};
template <>
struct EmbreeCalls<8> {
    using RayHit = RTCRayHit8;
    using Ray = RTCRay8;
    static constexpr auto intersect = rtcIntersect8;
    static constexpr auto occluded = rtcOccluded8;
};
template <>
struct EmbreeCalls<16> {
    using RayHit = RTCRayHit16;
    using Ray = RTCRay16;
    static constexpr auto intersect = rtcIntersect16;
    static constexpr auto occluded = rtcOccluded16;
};

// The bare loops: same tiles, same pixel-centre rays, Embree called directly. Packets take
// packetWidth rays (16, 8 or 4) in the renderer's order (rows of the tile). Returns the seconds;
// `hits` counts the hits.
double bareEmbreeSeconds(RTCScene scene, const engine::Camera& camera, const BenchOptions& options, bool shadows,
                         bool packets, int packetWidth, std::vector<float>& sink, std::atomic<std::size_t>& hits) {
    const int w = options.width, h = options.height, tilesX = (w + 31) / 32, tiles = tilesX * ((h + 31) / 32);
    const float aspect = float(w) / float(h);
    hits = 0;
    return bestSeconds(1, [&] {
        tbb::parallel_for(0, tiles, [&](int tile) {
            const int x0 = (tile % tilesX) * 32, y0 = (tile / tilesX) * 32;
            const int x1 = std::min(x0 + 32, w), y1 = std::min(y0 + 32, h), tileWidth = x1 - x0;
            const int pixels = tileWidth * (y1 - y0);
            std::size_t tileHits = 0;
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            if (!packets) {
                for (int p = 0; p < pixels; ++p) {
                    const int x = x0 + p % tileWidth, y = y0 + p / tileWidth;
                    const engine::Ray ray = camera.generateRay({{(x + 0.5f) / w, (y + 0.5f) / h}, {0.5f, 0.5f}}, aspect);
                    RTCRayHit rh{};
                    rh.ray = {ray.origin.x, ray.origin.y, ray.origin.z, 0.0f,
                              ray.direction.x, ray.direction.y, ray.direction.z, 0.0f,
                              engine::kInfinity, 0xffffffffu, 0, 0};
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(scene, &context, &rh);
                    float value = 0.0f;
                    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                        ++tileHits;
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
                hits += tileHits;
                return;
            }
            // K rays a packet, K the CPU's native width: Embree serves other widths through its
            // slower ray-stream path.
            const auto tracePackets = [&]<int K>() {
                for (int first = 0; first < pixels; first += K) {
                    const int count = std::min(K, pixels - first);
                    alignas(64) int valid[K];
                    alignas(64) RTCRayHitNt<K> rh;
                    for (int k = 0; k < K; ++k) {
                        const int p = first + std::min(k, count - 1), x = x0 + p % tileWidth, y = y0 + p / tileWidth;
                        const engine::Ray ray = camera.generateRay({{(x + 0.5f) / w, (y + 0.5f) / h}, {0.5f, 0.5f}}, aspect);
                        valid[k] = k < count ? -1 : 0;
                        rh.ray.org_x[k] = ray.origin.x, rh.ray.org_y[k] = ray.origin.y, rh.ray.org_z[k] = ray.origin.z;
                        rh.ray.dir_x[k] = ray.direction.x, rh.ray.dir_y[k] = ray.direction.y, rh.ray.dir_z[k] = ray.direction.z;
                        rh.ray.tnear[k] = 0.0f, rh.ray.tfar[k] = engine::kInfinity, rh.ray.time[k] = 0.0f;
                        rh.ray.mask[k] = 0xffffffffu, rh.ray.id[k] = unsigned(k), rh.ray.flags[k] = 0;
                        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                    }
                    EmbreeCalls<K>::intersect(valid, scene, &context, reinterpret_cast<typename EmbreeCalls<K>::RayHit*>(&rh));
                    alignas(64) int shadowValid[K];
                    alignas(64) RTCRayNt<K> shadow;
                    float value[K];
                    for (int k = 0; k < K; ++k) {
                        shadowValid[k] = 0;
                        value[k] = 0.0f;
                        shadow.org_x[k] = shadow.org_y[k] = shadow.org_z[k] = 0.0f;
                        shadow.dir_x[k] = shadow.dir_y[k] = 0.0f, shadow.dir_z[k] = 1.0f;
                        shadow.tnear[k] = 0.0f, shadow.tfar[k] = 0.0f, shadow.time[k] = 0.0f;
                        shadow.mask[k] = 0xffffffffu, shadow.id[k] = unsigned(k), shadow.flags[k] = 0;
                        if (k >= count || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
                        ++tileHits;
                        const glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
                        value[k] = n.y;
                        if (!shadows) continue;
                        const glm::vec3 p = glm::vec3(rh.ray.org_x[k], rh.ray.org_y[k], rh.ray.org_z[k]) +
                                            rh.ray.tfar[k] * glm::vec3(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]) + 1e-4f * n;
                        const glm::vec3 toLight = kLightPosition - p;
                        const float distance = glm::length(toLight);
                        shadowValid[k] = -1;
                        shadow.org_x[k] = p.x, shadow.org_y[k] = p.y, shadow.org_z[k] = p.z;
                        shadow.dir_x[k] = toLight.x / distance, shadow.dir_y[k] = toLight.y / distance, shadow.dir_z[k] = toLight.z / distance;
                        shadow.tfar[k] = distance * (1.0f - 1e-4f);
                    }
                    if (shadows) EmbreeCalls<K>::occluded(shadowValid, scene, &context, reinterpret_cast<typename EmbreeCalls<K>::Ray*>(&shadow));
                    for (int k = 0; k < count; ++k) {
                        const int p = first + k, x = x0 + p % tileWidth, y = y0 + p / tileWidth;
                        sink[std::size_t(y) * w + x] = shadowValid[k] && shadow.tfar[k] < 0.0f ? 0.0f : value[k];
                    }
                }
            };
            if (packetWidth == 16) tracePackets.template operator()<16>();
            else if (packetWidth == 8) tracePackets.template operator()<8>();
            else tracePackets.template operator()<4>();
            hits += tileHits;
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
    auto addIntegrator = [&]<class T>(const char* name, const char* description) {
        registrar.add<engine::Integrator>(name, description,
                                          [](const engine::Properties&, engine::HostServices&) { return std::make_shared<T>(); });
    };
    addIntegrator.operator()<SingleHitIntegrator>("bench_single", "primary rays, one at a time");
    addIntegrator.operator()<PacketHitIntegrator>("bench_packet", "primary rays, a tile at a time");
    addIntegrator.operator()<SingleShadowIntegrator>("bench_single_shadow", "primary and shadow rays, one at a time");
    addIntegrator.operator()<PacketShadowIntegrator>("bench_packet_shadow", "primary and shadow rays, a tile at a time");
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
    // The widest packets this CPU has kernels for, as the engine's accelerator takes them.
    const int packetWidth = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) ? 16
                            : rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) ? 8
                                                                                                       : 4;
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
    std::atomic<std::size_t> hitCount{0};

    request.settings.integrator = engine::RenderObjectChoice("bench_single");
    const engine::RenderResult first = renderer.render(request);  // builds the BVH, warms up
    const double engineBuild = first.accelerator.buildSeconds;
    const std::size_t engineBytes = first.accelerator.memoryBytes;
    bareEmbreeSeconds(bare, *camera, options, false, false, packetWidth, sink, hitCount);  // warms up, counts the hits
    const double shadowRays = rays + double(hitCount.load());

    // Engine and bare runs alternate, so that a change in machine load during the benchmark
    // affects every side alike. [shadows][packets]
    // Wall seconds, and the process's processor seconds (all threads), which other work on the
    // machine disturbs less.
    double engine[2][2], bareTimes[2][2], engineCpu[2][2], bareCpu[2][2];
    for (auto* table : {engine, bareTimes, engineCpu, bareCpu})
        for (int i = 0; i < 2; ++i) table[i][0] = table[i][1] = 1e30;
    const char* integrators[2][2] = {{"bench_single", "bench_packet"}, {"bench_single_shadow", "bench_packet_shadow"}};
    for (int r = 0; r < options.repeats; ++r)
        for (int shadows = 0; shadows < 2; ++shadows)
            for (int packets = 0; packets < 2; ++packets) {
                request.settings.integrator = engine::RenderObjectChoice(integrators[shadows][packets]);
                std::clock_t cpuStart = std::clock();
                engine[shadows][packets] = std::min(engine[shadows][packets], renderer.render(request).seconds);
                engineCpu[shadows][packets] = std::min(engineCpu[shadows][packets], double(std::clock() - cpuStart) / CLOCKS_PER_SEC);
                std::atomic<std::size_t> unused{0};
                cpuStart = std::clock();
                bareTimes[shadows][packets] =
                    std::min(bareTimes[shadows][packets], bareEmbreeSeconds(bare, *camera, options, shadows, packets, packetWidth, sink, unused));
                bareCpu[shadows][packets] = std::min(bareCpu[shadows][packets], double(std::clock() - cpuStart) / CLOCKS_PER_SEC);
            }
    rtcReleaseScene(bare);
    rtcReleaseDevice(device);

    std::printf("scene: heightfield, %zu triangles; image %dx%d, 1 ray per pixel, %zu hits, best of %d\n", triangles,
                options.width, options.height, hitCount.load(), options.repeats);
    std::printf("bvh build: engine %.3f s (%s), bare embree %.3f s, packets of %d\n", engineBuild,
                first.accelerator.description.c_str(), bareBuild, packetWidth);
    std::printf("bvh memory: engine %.1f bytes/triangle\n", double(engineBytes) / double(triangles));
    const char* kinds[2] = {"single", "packet"};
    for (int shadows = 0; shadows < 2; ++shadows)
        for (int packets = 0; packets < 2; ++packets) {
            const double count = shadows ? shadowRays : rays;
            std::printf("%s rays, %s: engine %.2f Mrays/s, bare embree %.2f Mrays/s (ratio %.3f); per processor second: "
                        "engine %.2f, bare %.2f Mrays (ratio %.3f)\n",
                        shadows ? "primary+shadow" : "primary", kinds[packets], count / engine[shadows][packets] * 1e-6,
                        count / bareTimes[shadows][packets] * 1e-6, bareTimes[shadows][packets] / engine[shadows][packets],
                        count / engineCpu[shadows][packets] * 1e-6, count / bareCpu[shadows][packets] * 1e-6,
                        bareCpu[shadows][packets] / engineCpu[shadows][packets]);
        }
    std::printf("bare_packet_vs_single_primary_speedup=%.3f (processor time: %.3f)\n", bareTimes[0][0] / bareTimes[0][1],
                bareCpu[0][0] / bareCpu[0][1]);
    std::printf("engine_packet_vs_single_primary_speedup=%.3f (processor time: %.3f)\n", engine[0][0] / engine[0][1],
                engineCpu[0][0] / engineCpu[0][1]);
    std::printf("engine_vs_embree_single_primary_ratio=%.3f\n", bareTimes[0][0] / engine[0][0]);
    std::printf("engine_vs_embree_primary_ratio=%.3f\n", bareTimes[0][1] / engine[0][1]);
    return 0;
}

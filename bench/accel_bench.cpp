// The accel plugin's kd-tree and octree against the Embree accelerator in one run, on the same
// scenes (docs/acceleration.md), with Google Benchmark:
//
//   build/bin/accel_bench [--benchmark_filter=terrain]
//
// Scenes: a fractal terrain mesh of 2,097,152 triangles (exponent 10), the CSG machined part
// of tests/golden, and 10,000 instances (boxes and procedural spheres) on a floor.
// Times are CPU seconds (of the process, or of the one tracing thread), not wall-clock time: the
// machine may be shared, and others' work must not count.
// Build/<scene>/<accelerator>: one build of the evaluated scene; counters: bytes per primitive
// (the accelerator's own memory over the triangles and procedural primitives of every
// instance, so an instanced mesh counts once per instance).
// Trace/<scene>/<accelerator>: single-ray throughput on one thread, no shading: the scene
// camera's 320x240 pixel-centre rays, nearest hit each (intersect()); Mrays/s.
// Render/<scene>/<accelerator>: a 320x240 render at 4 spp with the path integrator (depth 4),
// as `render` does it (tiles, every core, shading, shadow rays), on an accelerator built
// before; Mrays/s counts every intersect() and occluded() call the render makes, per CPU
// second of all the render's threads.
// The summary gives each scene's figures, one row per accelerator; the last line is
// kdtree_vs_embree_ratio=<x>, the geometric mean over the scenes of the kd-tree's single-ray
// (Trace) Mrays/s over Embree's.

#include <engine/accelerator.h>
#include <engine/document.h>
#include <engine/error.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/render.h>
#include <engine/scene.h>
#include <engine/scene_loader.h>

#include <benchmark/benchmark.h>

#include <time.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

// An accelerator that counts the queries made of another ("of": its type), so that a render's
// rays can be counted whatever integrator makes them.
class CountingAccelerator final : public engine::Accelerator {
public:
    explicit CountingAccelerator(std::shared_ptr<engine::Accelerator> inner) : inner_(std::move(inner)) {}
    void build(const engine::EvaluatedScene& scene) override { inner_->build(scene); }
    bool intersect(const engine::Ray& ray, engine::Hit& hit) const override {
        queries_.fetch_add(1, std::memory_order_relaxed);
        return inner_->intersect(ray, hit);
    }
    bool occluded(const engine::Ray& ray) const override {
        queries_.fetch_add(1, std::memory_order_relaxed);
        return inner_->occluded(ray);
    }
    engine::AcceleratorStats stats() const override { return inner_->stats(); }
    static std::uint64_t takeQueries() { return queries_.exchange(0); }

private:
    std::shared_ptr<engine::Accelerator> inner_;
    static inline std::atomic<std::uint64_t> queries_{0};
};

// CPU seconds of this thread or of the whole process (every thread): the machine the figures
// come from is shared, and other work there must not count as time spent here.
double cpuSeconds(clockid_t clock) {
    timespec now;
    clock_gettime(clock, &now);
    return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

engine::Registry& benchRegistry() {
    static engine::Registry registry;
    static engine::PluginHost host(registry);
    static const bool loaded = [] {
        engine::registerBuiltinTypes(registry);
        host.loadSearchPath({ENGINE_PLUGIN_DIR});
        registry.add({engine::Category::Accelerator, "counting", "counts the queries of another accelerator {of}", "<accel_bench>",
                      [](const engine::Properties& properties, engine::HostServices& services) -> std::shared_ptr<engine::SceneObject> {
                          const std::string of = properties.getRequired<std::string>("of");
                          auto inner = std::static_pointer_cast<engine::Accelerator>(benchRegistry().create(
                              engine::Category::Accelerator, of, engine::Properties(engine::Value::makeObject(), "of", {}), services));
                          return std::make_shared<CountingAccelerator>(std::move(inner));
                      }});
        return true;
    }();
    (void)loaded;
    return registry;
}

std::shared_ptr<engine::Accelerator> newAccelerator(const std::string& type) {
    engine::BasicHostServices services(benchRegistry());
    return std::static_pointer_cast<engine::Accelerator>(benchRegistry().create(
        engine::Category::Accelerator, type, engine::Properties(engine::Value::makeObject(), "accelerator", {}), services));
}

constexpr const char* kTerrainScene = R"({"version": 1,
  "geometries": {"land": {"type": "terrain.fractal", "exponent": 10, "H": 1.1, "d": 18, "seed": 3, "extent": 100,
                          "representation": "mesh"}},
  "cameras": [{"name": "c", "type": "perspective", "from": [-55, 35, -55], "to": [0, 0, 0], "fov": 55}],
  "environment": {"type": "constant", "radiance": [0.4, 0.45, 0.55]},
  "lights": [{"type": "directional", "direction": [-1, -2, -0.5], "irradiance": [3, 3, 2.8]}],
  "nodes": [{"name": "land", "geometry": "land"}]})";

std::string instancesScene() {
    std::string nodes;
    for (int j = 0; j < 100; ++j)
        for (int i = 0; i < 100; ++i) {
            const int n = j * 100 + i;
            nodes += std::string(R"({"name": "n)") + std::to_string(n) + R"(", "geometry": ")" + (n % 2 ? "ball" : "box") +
                     R"(", "translate": [)" + std::to_string(float(i) - 49.5f) + ", 0.5, " + std::to_string(float(j) - 49.5f) +
                     R"(], "rotate": [0, )" + std::to_string(n % 90) + R"(, 0], "scale": 0.4},)";
        }
    return R"({"version": 1,
      "geometries": {"ball": {"type": "sphere", "radius": 1}, "box": {"type": "box", "size": [1.5, 1.5, 1.5]},
                     "floor": {"type": "box", "size": [120, 0.1, 120]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [-60, 25, -60], "to": [0, 0, 0], "fov": 50}],
      "environment": {"type": "constant", "radiance": [0.4, 0.45, 0.55]},
      "lights": [{"type": "directional", "direction": [-1, -2, -0.5], "irradiance": [3, 3, 2.8]}],
      "nodes": [)" + nodes + R"({"name": "floor", "geometry": "floor"}]})";
}

std::unique_ptr<engine::Scene> loadText(const std::string& text, const std::string& name) {
    const std::filesystem::path folder = std::filesystem::temp_directory_path() / "accel_bench";
    std::filesystem::create_directories(folder);
    const std::filesystem::path file = folder / (name + ".json");
    std::ofstream(file) << text;
    return engine::loadScene(file, benchRegistry());
}

struct BenchScene {
    std::string name;
    std::unique_ptr<engine::Scene> scene;
    engine::EvaluatedScene evaluated;
    std::size_t primitives = 0;  // triangles and procedural primitives over every instance
};

std::vector<BenchScene>& benchScenes() {
    static std::vector<BenchScene> scenes = [] {
        std::vector<BenchScene> list;
        list.push_back({"terrain", loadText(kTerrainScene, "terrain"), {}, 0});
        list.push_back({"csg", engine::loadScene(std::filesystem::path(ENGINE_SOURCE_DIR) / "tests/golden/csg-machined-part.json",
                                                 benchRegistry()), {}, 0});
        list.push_back({"instances", loadText(instancesScene(), "instances"), {}, 0});
        for (BenchScene& s : list) {
            s.evaluated = s.scene->evaluate(0.0);
            for (const engine::Instance& instance : s.evaluated.instances) {
                const engine::TriangleMesh* mesh = instance.shape->triangles();
                s.primitives += mesh ? mesh->triangleCount() : instance.shape->primitiveCount();
            }
        }
        return list;
    }();
    return scenes;
}

struct Figures {
    double buildSeconds = 0.0;
    double bytesPerPrimitive = 0.0;
    double traceMraysPerSecond = 0.0;
    double renderMraysPerSecond = 0.0;
};
std::map<std::string, std::map<std::string, Figures>> figures;  // by scene, then accelerator

void buildAccelerator(benchmark::State& state, BenchScene* scene, std::string type) {
    std::shared_ptr<engine::Accelerator> accelerator;
    double seconds = 0.0;
    for (auto _ : state) {
        const double start = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
        accelerator = newAccelerator(type);  // a fresh one: nothing carried over from a build before
        accelerator->build(scene->evaluated);
        const double elapsed = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - start;
        state.SetIterationTime(elapsed);
        seconds += elapsed;
    }
    const engine::AcceleratorStats stats = accelerator->stats();
    Figures& f = figures[scene->name][type];
    f.buildSeconds = seconds / double(state.iterations());
    f.bytesPerPrimitive = double(stats.memoryBytes) / double(std::max<std::size_t>(1, scene->primitives));
    state.counters["bytes_per_primitive"] = f.bytesPerPrimitive;
    state.counters["primitives"] = double(scene->primitives);
}

void traceRays(benchmark::State& state, BenchScene* scene, std::string type) {
    const auto accelerator = newAccelerator(type);
    accelerator->build(scene->evaluated);
    const engine::Camera& camera = *scene->evaluated.camera;
    const glm::mat4& worldFromCamera = scene->evaluated.worldFromCamera;
    std::vector<engine::Ray> rays;
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) {
            engine::Ray ray = camera.generateRay({{(float(x) + 0.5f) / 320.0f, (float(y) + 0.5f) / 240.0f}, glm::vec2(0.5f)}, 320.0f / 240.0f);
            ray.origin = glm::vec3(worldFromCamera * glm::vec4(ray.origin, 1.0f));
            ray.direction = glm::mat3(worldFromCamera) * ray.direction;
            rays.push_back(ray);
        }
    std::size_t hits = 0;
    double seconds = 0.0;
    for (auto _ : state) {
        const double start = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
        for (const engine::Ray& ray : rays) {
            engine::Hit hit;
            hits += accelerator->intersect(ray, hit) ? 1 : 0;
        }
        const double elapsed = cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - start;
        state.SetIterationTime(elapsed);
        seconds += elapsed;
    }
    benchmark::DoNotOptimize(hits);
    const double mrays = double(state.iterations()) * double(rays.size()) / seconds * 1e-6;
    figures[scene->name][type].traceMraysPerSecond = mrays;
    state.counters["Mrays/s"] = mrays;
}

void renderWith(benchmark::State& state, BenchScene* scene, std::string type) {
    engine::RenderRequest request;
    request.settings = scene->scene->settings;
    request.settings.width = 320;
    request.settings.height = 240;
    request.settings.samplesPerPixel = 4;
    request.settings.integrator = engine::RenderObjectChoice("path");
    request.settings.integrator.parameters =
        engine::Properties(engine::parseJson(R"({"max_depth": 4})", "bench.json"), "render.integrator", {});
    request.settings.accelerator.type = "counting";
    request.settings.accelerator.parameters =
        engine::Properties(engine::parseJson(R"({"of": ")" + type + R"("})", "bench.json"), "render.accelerator", {});
    engine::Renderer renderer(*scene->scene, benchRegistry());
    renderer.render(request);  // builds the accelerator: the timed renders reuse it
    CountingAccelerator::takeQueries();
    std::uint64_t queries = 0;
    double seconds = 0.0;
    for (auto _ : state) {
        const double start = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
        const engine::RenderResult result = renderer.render(request);
        const double elapsed = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - start;
        if (result.acceleratorBuilt) state.SkipWithError("the accelerator was built again");
        state.SetIterationTime(elapsed);
        seconds += elapsed;
        queries += CountingAccelerator::takeQueries();
    }
    const double mrays = double(queries) / seconds * 1e-6;
    figures[scene->name][type].renderMraysPerSecond = mrays;
    state.counters["Mrays/s"] = mrays;
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    try {
        for (BenchScene& scene : benchScenes())
            for (const char* type : {"embree", "kdtree", "octree"}) {
                benchmark::RegisterBenchmark(("Build/" + scene.name + "/" + type).c_str(), buildAccelerator, &scene, type)
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond);
                benchmark::RegisterBenchmark(("Trace/" + scene.name + "/" + type).c_str(), traceRays, &scene, type)
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond);
                benchmark::RegisterBenchmark(("Render/" + scene.name + "/" + type).c_str(), renderWith, &scene, type)
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond);
            }
        benchmark::RunSpecifiedBenchmarks();
    } catch (const std::exception& error) {
        std::fprintf(stderr, "accel_bench: %s\n", error.what());
        return 1;
    }
    benchmark::Shutdown();

    std::printf("\n%-10s %-8s %14s %10s %14s %10s %11s %11s\n", "scene", "type", "trace Mrays/s", "vs embree",
                "render Mrays/s", "vs embree", "build ms", "bytes/prim");
    double logRatioSum = 0.0;
    int ratios = 0;
    for (const auto& [scene, byType] : figures) {
        const Figures embree = byType.count("embree") ? byType.at("embree") : Figures{};
        auto relative = [](double x, double reference) { return reference > 0.0 ? x / reference : 0.0; };
        for (const auto& [type, f] : byType)
            std::printf("%-10s %-8s %14.3f %10.3f %14.3f %10.3f %11.3f %11.1f\n", scene.c_str(), type.c_str(), f.traceMraysPerSecond,
                        relative(f.traceMraysPerSecond, embree.traceMraysPerSecond), f.renderMraysPerSecond,
                        relative(f.renderMraysPerSecond, embree.renderMraysPerSecond), 1e3 * f.buildSeconds, f.bytesPerPrimitive);
        const double ratio = byType.count("kdtree") ? relative(byType.at("kdtree").traceMraysPerSecond, embree.traceMraysPerSecond) : 0.0;
        if (ratio > 0.0) logRatioSum += std::log(ratio), ++ratios;
    }
    std::printf("kdtree_vs_embree_ratio=%.3f\n", ratios ? std::exp(logRatioSum / ratios) : 0.0);
    return 0;
}

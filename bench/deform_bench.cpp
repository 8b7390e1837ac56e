// Refit against full rebuild of the Embree accelerator for a mesh of about one million
// triangles deformed every frame.
//
//   build/bin/deform_bench [--grid N] [--frames N] [--rays N]
//
// Each frame moves every vertex (a travelling wave over a grid of N x N vertices). The same
// frames go to two accelerators: one sees a deforming shape (one Shape::topologyId() for every
// frame), so it writes the new positions into its vertex buffers and refits its BVH; the other
// sees a new shape without a topology id each frame, as every mesh was treated before, and
// builds a high-quality BVH from scratch. The figures are Accelerator::build() times (vertex
// copies included, mesh generation not) over the frames after the first: best and mean wall
// time, and the process CPU time (all threads) in all, which a machine busy with other work
// disturbs less; then the trace time of N x N rays straight down after the last frame (a
// refitted BVH is looser than a fresh one). The last line is
// refit_vs_rebuild_speedup=<rebuild / refit>, from the total wall times.

#include <engine/accelerator.h>
#include "grid_mesh.h"

#include <engine/geometry.h>
#include <engine/properties.h>
#include <engine/scene.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

namespace {

struct BenchOptions {
    int grid = 708;    // vertices per side: 2 * 707^2 = 999,698 triangles
    int frames = 12;   // the first one builds both accelerators from scratch
    int rays = 1024;   // per side, traced after the last frame
};

BenchOptions parseArguments(int argc, char** argv) {
    BenchOptions options;
    for (int i = 1; i + 1 < argc; i += 2) {
        const int value = std::atoi(argv[i + 1]);
        if (value <= 0) {
            std::fprintf(stderr, "deform_bench: %s needs a positive integer\n", argv[i]);
            std::exit(2);
        }
        if (!std::strcmp(argv[i], "--grid")) options.grid = std::max(2, value);
        else if (!std::strcmp(argv[i], "--frames")) options.frames = std::max(2, value);
        else if (!std::strcmp(argv[i], "--rays")) options.rays = value;
        else {
            std::fprintf(stderr, "deform_bench: unknown option %s\n", argv[i]);
            std::exit(2);
        }
    }
    return options;
}

// The grid over [-1, 1]^2 in the xz plane at frame `frame`: a wave travelling along x.
engine::TriangleMesh wave(int n, int frame) {
    engine::TriangleMesh mesh;
    mesh.positions.resize(std::size_t(n) * n);
    mesh.normals.resize(mesh.positions.size());
    const float phase = 0.3f * float(frame);
    tbb::parallel_for(0, n, [&](int j) {
        for (int i = 0; i < n; ++i) {
            const float x = -1.0f + 2.0f * i / float(n - 1), z = -1.0f + 2.0f * j / float(n - 1);
            const float y = 0.1f * std::sin(8.0f * x + phase) * std::cos(5.0f * z);
            const glm::vec3 slope(0.8f * std::cos(8.0f * x + phase) * std::cos(5.0f * z), 0.0f,
                                  -0.5f * std::sin(8.0f * x + phase) * std::sin(5.0f * z));
            mesh.positions[std::size_t(j) * n + i] = {x, y, z};
            mesh.normals[std::size_t(j) * n + i] = glm::normalize(glm::vec3(-slope.x, 1.0f, -slope.z));
        }
    });
    bench::addGridTriangles(mesh, n);
    return mesh;
}

engine::EvaluatedScene oneMeshScene(engine::TriangleMesh mesh, std::uint64_t topologyId) {
    engine::EvaluatedScene scene;
    engine::Instance instance;
    instance.shape = std::make_shared<engine::MeshShape>(std::move(mesh), topologyId);
    scene.bounds = instance.shape->bounds();
    scene.instances.push_back(std::move(instance));
    return scene;
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

struct BuildTimes {
    double first = 0.0;
    double best = 1e30;
    double total = 0.0;     // wall, of the frames after the first
    double totalCpu = 0.0;  // CPU, of the frames after the first

    template <class F>
    void time(int frame, F&& build) {
        const double cpuStart = cpuSeconds();
        const auto start = std::chrono::steady_clock::now();
        build();
        const double wall = seconds(start), cpu = cpuSeconds() - cpuStart;
        if (frame == 0) {
            first = wall;
            return;
        }
        best = std::min(best, wall);
        total += wall;
        totalCpu += cpu;
    }
};

// Seconds to trace rays x rays rays straight down over the grid, on every core.
double traceSeconds(const engine::Accelerator& accelerator, int rays, std::size_t& hits) {
    std::vector<char> hit(std::size_t(rays) * rays, 0);
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(0, rays, [&](int j) {
        for (int i = 0; i < rays; ++i) {
            engine::Ray ray;
            ray.origin = {-1.0f + 2.0f * (i + 0.5f) / float(rays), 1.0f, -1.0f + 2.0f * (j + 0.5f) / float(rays)};
            ray.direction = {0.0f, -1.0f, 0.0f};
            engine::Hit h;
            hit[std::size_t(j) * rays + i] = accelerator.intersect(ray, h) ? 1 : 0;
        }
    });
    const double s = seconds(start);
    hits = std::size_t(std::count(hit.begin(), hit.end(), 1));
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    const BenchOptions options = parseArguments(argc, argv);
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::BasicHostServices services(registry);
    auto newEmbree = [&] {
        return std::static_pointer_cast<engine::Accelerator>(registry.create(
            engine::Category::Accelerator, "embree", engine::Properties(engine::Value::makeObject(), "accelerator", {}), services));
    };
    const auto refitting = newEmbree(), rebuilding = newEmbree();
    const std::uint64_t topology = engine::newTopologyId();

    BuildTimes refit, rebuild;
    std::size_t triangles = 0, refits = 0;
    // Each accelerator keeps pointers into the scene it was built for until its next build.
    engine::EvaluatedScene refitScene, rebuildScene;
    for (int frame = 0; frame < options.frames; ++frame) {
        engine::TriangleMesh mesh = wave(options.grid, frame);
        triangles = mesh.triangleCount();
        rebuildScene = oneMeshScene(mesh, 0);
        refitScene = oneMeshScene(std::move(mesh), topology);

        refit.time(frame, [&] { refitting->build(refitScene); });
        refits += refitting->stats().deformingRefitted;
        rebuild.time(frame, [&] { rebuilding->build(rebuildScene); });
    }
    const int timed = options.frames - 1;
    std::size_t refitHits = 0, rebuildHits = 0;
    const double refitTrace = traceSeconds(*refitting, options.rays, refitHits);
    const double rebuildTrace = traceSeconds(*rebuilding, options.rays, rebuildHits);

    std::printf("mesh: %zu triangles, %d frames (the first builds both from scratch)\n", triangles, options.frames);
    std::printf("refit   (deforming shape):  first build %8.2f ms, then best %8.2f ms, mean %8.2f ms, CPU %8.2f ms (%zu refits)\n",
                1e3 * refit.first, 1e3 * refit.best, 1e3 * refit.total / timed, 1e3 * refit.totalCpu / timed, refits);
    std::printf("rebuild (high-quality BVH): first build %8.2f ms, then best %8.2f ms, mean %8.2f ms, CPU %8.2f ms\n",
                1e3 * rebuild.first, 1e3 * rebuild.best, 1e3 * rebuild.total / timed, 1e3 * rebuild.totalCpu / timed);
    std::printf("refit_vs_rebuild_cpu_speedup=%.2f\n", rebuild.totalCpu / refit.totalCpu);
    std::printf("trace after the last frame, %d^2 rays: refitted %.2f ms (%zu hits), rebuilt %.2f ms (%zu hits)\n",
                options.rays, 1e3 * refitTrace, refitHits, 1e3 * rebuildTrace, rebuildHits);
    std::printf("refit_vs_rebuild_speedup=%.2f\n", rebuild.total / refit.total);
    return 0;
}

// terrain_bench: the terrain plugin's generation speed, and (with --render) the offline render
// time of a 4097^2 terrain at 1920x1080 as a triangle mesh and as a ray-marched height field.
// See docs/benchmarks.md. The last line is always terrain_4097_seconds=<n> (one core,
// generation only, best of the repeats).

#include <terrain/heightfield.h>

#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/render.h>
#include <engine/scene_loader.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double peakResidentMegabytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;
}

// Renders the 4097^2 notes-style terrain with one representation; prints the figures.
void renderTerrain(const std::string& representation, int width, int height, int spp) {
    const std::filesystem::path folder = std::filesystem::temp_directory_path();
    const std::filesystem::path scenePath = folder / ("terrain_bench_" + representation + ".json");
    std::ofstream(scenePath) << R"({
  "version": 1,
  "render": {"width": )" << width << R"(, "height": )" << height << R"(, "spp": )" << spp << R"(, "max_depth": 2, "integrator": "path"},
  "materials": {"land": {"type": "terrain.altitude", "sea_level": 0, "peak": 900}},
  "geometries": {"terrain": {"type": "terrain.fractal", "size": 4097, "extent": 4096, "H": 1.2, "d": 400, "seed": 3,
                             "sea_level": 0, "representation": ")" << representation << R"("}},
  "cameras": [{"name": "main", "type": "perspective", "from": [-2600, 1500, 2600], "to": [0, 0, 0], "fov": 50}],
  "environment": {"type": "constant", "radiance": [0.45, 0.55, 0.75]},
  "lights": [{"type": "directional", "direction": [-0.6, -0.7, -0.4], "irradiance": [3.0, 2.8, 2.5]}],
  "nodes": [{"name": "terrain", "geometry": "terrain", "material": "land"}]
})";
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::PluginHost host(registry);
    host.loadSearchPath(engine::PluginHost::defaultSearchPath());

    const auto loadStart = std::chrono::steady_clock::now();
    const auto scene = engine::loadScene(scenePath, registry);
    const double loadSeconds = seconds(loadStart);
    engine::Renderer renderer(*scene, registry);
    engine::RenderRequest request;
    request.settings = scene->settings;
    const engine::RenderResult result = renderer.render(request);
    std::filesystem::remove(scenePath);
    std::printf("render %-11s %dx%d %d spp: scene %.2f s, accelerator build %.2f s (%.0f MB), tracing %.2f s, peak RSS %.0f MB\n",
                representation.c_str(), width, height, spp, loadSeconds, result.accelerator.buildSeconds,
                double(result.accelerator.memoryBytes) / 1e6, result.seconds, peakResidentMegabytes());
    std::printf("terrain_render_%s_seconds=%.3f\n", representation.c_str(), result.accelerator.buildSeconds + result.seconds);
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 3;
    bool render = false;
    int width = 1920, height = 1080, spp = 1;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--render") {
            render = true;
        } else if (arg == "--repeats" && i + 1 < argc) {
            repeats = std::max(1, std::atoi(argv[++i]));
        } else if (arg == "--spp" && i + 1 < argc) {
            spp = std::max(1, std::atoi(argv[++i]));
        } else {
            std::fprintf(stderr, "usage: terrain_bench [--repeats N] [--render [--spp N]]\n");
            return 2;
        }
    }

    try {
        if (render) {
            renderTerrain("heightfield", width, height, spp);
            renderTerrain("mesh", width, height, spp);
        }
        std::printf("diamond-square generation, one thread, best of %d:\n", repeats);
        std::printf("%8s %12s %14s %10s %14s\n", "size", "heights", "seconds", "ns/height", "bytes/height");
        double seconds4097 = 0.0;
        for (int exponent = 8; exponent <= terrain::kMaxExponent; ++exponent) {
            terrain::FractalParams params;
            params.exponent = exponent;
            params.threads = 1;
            double best = 1e30;
            std::size_t bytes = 0;
            for (int r = 0; r < repeats; ++r) {
                const auto start = std::chrono::steady_clock::now();
                const terrain::HeightGrid grid = terrain::generate(params);
                best = std::min(best, seconds(start));
                bytes = grid.heights.capacity() * sizeof(float);
            }
            const double heights = double(terrain::sizeForExponent(exponent)) * terrain::sizeForExponent(exponent);
            std::printf("%8d %12.0f %14.4f %10.2f %14.2f\n", terrain::sizeForExponent(exponent), heights, best,
                        best / heights * 1e9, double(bytes) / heights);
            if (exponent == 12) seconds4097 = best;
        }
        std::printf("terrain_4097_seconds=%.4f\n", seconds4097);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "terrain_bench: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

// Frame time of the OpenGL backend drawn headless (OSMesa, Mesa's llvmpipe on the CPU) for a
// scene of about one million triangles, and the time to the first frame.
//
//   build/bin/viewer_bench [--width W] [--height H] [--frames N] [--grid N] [--samples S]
//   build/bin/viewer_bench --terrain [--pixel-error P] [--triangle-budget N] [--frame-time MS]
//                          [--width W] [--height H] [--frames N] [--samples S]
//
// The scene: a heightfield of 2 (grid - 1)^2 triangles with vertex normals and uvs (the
// default grid of 710 gives 1,005,362), a glossy material, a directional light and a point
// light with shadow maps, and a constant environment. Figures printed:
//   context       creating the OSMesa context and loading the GL functions
//   first_frame   SceneRenderer construction (shaders), the upload, the shadow maps, the
//                 draw and reading the image back: what a headless `viewer --headless` pays
//   frame         the median of N frames that orbit the camera (shadow maps cached: the
//                 lit scene does not change), each finished with glFinish
//   frame_rest    the last view once more (for the terrain: refined for full quality)
//   frame_still   the median of N frames of that same view: drawing only
//   frame_shadows the median of N frames that also redraw every shadow map (the light moves)
//   readback      glReadPixels of the colour image into an engine::Image
// Every figure is in milliseconds; the last line is frame_ms=<median>.
//
// --terrain draws the terrain plugin's 4097 x 4097 height field (docs/terrain.md, the scene of
// terrain_bench) at 1920x1080 unless told otherwise, through its level of detail
// (RasterShape::viewTessellation, P pixels of error, default 1, at most N triangles, default no
// limit): the frames fly towards the terrain, so the selection changes every frame, and each
// frame's time includes selecting the patches and building and uploading the new ones. With
// --frame-time the flying frames go through the viewer's navigation quality
// (engine/apps/viewer/navigation_quality.h) as a moving view in the viewer does. It also
// prints terrain_setup_ms (generating the heights and the quadtree), lod_updates (frames whose
// selection changed) and the patches drawn and culled.
//
//   build/bin/viewer_bench --foxes N [--width W] [--height H] [--frames F] [--samples S]
//
// --foxes draws N animated Foxes (tests/character/data/Fox, 1728 vertices and 24 joints each,
// every one its own geometry playing Run at its own speed) on a floor under a directional light
// with shadow maps, at 1280x720, for F frames of consecutive scene times, each frame the work
// the viewer does for it: Scene::evaluate (sampling, blending, forward kinematics, and on the
// CPU path skinning) and draw. Once with GPU skinning (engine::RasterSkin: only palettes are
// uploaded) and once with the CPU path (DrawOptions::gpuSkinning off: each Fox's triangles()
// skinned and re-uploaded). Prints the median evaluate, draw and frame times of each, and last
// fox_cpu_vs_gpu_ratio=<CPU frame / GPU frame>.

#include <engine/document.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/registry.h>
#include <engine/scene.h>
#include <engine/scene_loader.h>
#include <engine_gl/gl.h>
#include <engine_gl/offscreen_context.h>
#include <engine_gl/scene_renderer.h>
#include <engine_gl/shader.h>

#include "navigation_quality.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

struct BenchOptions {
    int width = 1280;
    int height = 720;
    int frames = 10;
    int grid = 710;
    int samples = 4;
    bool terrain = false;
    float pixelError = 1.0f;
    int triangleBudget = 0;
    int foxes = 0;  // > 0: the animated Foxes instead
    double frameTimeTargetMs = 0.0;  // > 0: moving frames through the viewer's NavigationQuality
    bool sizeGiven = false;
};

BenchOptions parseArguments(int argc, char** argv) {
    BenchOptions options;
    for (int i = 1; i < argc; i += 2) {
        if (!std::strcmp(argv[i], "--terrain")) {
            options.terrain = true;
            --i;  // a flag without a value
            continue;
        }
        if (!std::strcmp(argv[i], "--pixel-error")) {
            options.pixelError = i + 1 < argc ? float(std::atof(argv[i + 1])) : 0.0f;
            if (!(options.pixelError > 0.0f)) {
                std::fprintf(stderr, "viewer_bench: --pixel-error needs a positive number\n");
                std::exit(2);
            }
            continue;
        }
        const int value = i + 1 < argc ? std::atoi(argv[i + 1]) : 0;
        if (value <= 0) {
            std::fprintf(stderr, "viewer_bench: %s needs a positive integer\n", argv[i]);
            std::exit(2);
        }
        if (!std::strcmp(argv[i], "--width")) options.width = value, options.sizeGiven = true;
        else if (!std::strcmp(argv[i], "--height")) options.height = value, options.sizeGiven = true;
        else if (!std::strcmp(argv[i], "--frames")) options.frames = value;
        else if (!std::strcmp(argv[i], "--grid")) options.grid = std::max(2, value);
        else if (!std::strcmp(argv[i], "--samples")) options.samples = value;
        else if (!std::strcmp(argv[i], "--triangle-budget")) options.triangleBudget = value;
        else if (!std::strcmp(argv[i], "--frame-time")) options.frameTimeTargetMs = value;
        else if (!std::strcmp(argv[i], "--foxes")) options.foxes = value;
        else {
            std::fprintf(stderr, "viewer_bench: unknown option %s\n", argv[i]);
            std::exit(2);
        }
    }
    if (options.terrain && !options.sizeGiven) options.width = 1920, options.height = 1080;
    return options;
}

// Rolling hills over [-1, 1]^2 with analytic normals and uvs.
engine::TriangleMesh heightfield(int n) {
    engine::TriangleMesh mesh;
    const auto height = [](float x, float z) { return 0.08f * std::sin(9.0f * x) * std::cos(7.0f * z) + 0.03f * std::sin(31.0f * x + 17.0f * z); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float x = -1.0f + 2.0f * i / float(n - 1), z = -1.0f + 2.0f * j / float(n - 1);
            const float e = 1e-3f;
            const float dx = (height(x + e, z) - height(x - e, z)) / (2.0f * e), dz = (height(x, z + e) - height(x, z - e)) / (2.0f * e);
            mesh.positions.emplace_back(x, height(x, z), z);
            mesh.normals.push_back(glm::normalize(glm::vec3(-dx, 1.0f, -dz)));
            mesh.uvs.emplace_back(0.5f * (x + 1.0f), 0.5f * (z + 1.0f));
        }
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const std::uint32_t a = std::uint32_t(j * n + i), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
        }
    return mesh;
}

template <class T>
std::shared_ptr<T> make(const engine::Registry& registry, const char* json) {
    engine::BasicHostServices services(registry);
    const engine::Properties properties(engine::parseJson(json, "viewer_bench"), "bench", {});
    return std::static_pointer_cast<T>(registry.create(T::kCategory, properties, services));
}

double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

// A scene file of `count` Foxes in rows on a floor, each its own geometry running at its own speed.
std::filesystem::path writeFoxScene(int count) {
    const std::filesystem::path fox = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests/character/data/Fox/Fox.glb";
    std::string geometries = R"("floor": {"type": "quad", "size": [3000, 3000]})", nodes = R"({"name": "floor", "geometry": "floor", "rotate": [-90, 0, 0]})";
    const int perRow = int(std::ceil(std::sqrt(double(count))));
    for (int i = 0; i < count; ++i) {
        char text[512];
        std::snprintf(text, sizeof text, R"(, "fox%d": {"type": "character", "file": "%s", "animation": "Run", "speed": %.3f})", i,
                      fox.string().c_str(), 0.8 + 0.4 * double(i) / double(std::max(count - 1, 1)));
        geometries += text;
        std::snprintf(text, sizeof text, R"(, {"name": "fox%d", "geometry": "fox%d", "translate": [%d, 0, %d], "rotate": [0, %d, 0]})", i, i,
                      (i % perRow - perRow / 2) * 160, (i / perRow - perRow / 2) * 160, (i * 37) % 360);
        nodes += text;
    }
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "viewer_bench_foxes.json";
    std::ofstream out(file);
    out << R"({"version": 1, "render": {"fps": 24}, "geometries": {)" << geometries << R"(},
  "materials": {}, "cameras": [{"name": "main", "type": "perspective", "from": [0, 900, 1400], "to": [0, 0, 0], "fov": 45}],
  "environment": {"type": "constant", "radiance": 0.3},
  "lights": [{"type": "directional", "direction": [-0.5, -1, -0.4], "irradiance": 2.5}],
  "nodes": [)" << nodes << "]}\n";
    return file;
}

// The median evaluate, draw and whole-frame times of `frames` consecutive frames.
struct FoxTimes {
    double evaluateMs = 0.0, drawMs = 0.0, frameMs = 0.0;
    std::size_t paletteUpdates = 0, vertexUpdates = 0;
};

FoxTimes timeFoxes(const engine::Scene& scene, const BenchOptions& options, bool gpuSkinning) {
    engine::gl::SceneRenderer renderer(engine::gl::defaultShaderFolder());
    engine::gl::DrawOptions drawOptions;
    drawOptions.samples = options.samples;
    drawOptions.gpuSkinning = gpuSkinning;
    std::vector<double> evaluateMs, drawMs, frameMs;
    for (int i = 0; i <= options.frames; ++i) {  // frame 0 uploads: not timed
        const auto start = std::chrono::steady_clock::now();
        const engine::EvaluatedScene evaluated = scene.evaluate(scene.frameTime(i));
        const double evaluated_ = millisecondsSince(start);
        const auto drawStart = std::chrono::steady_clock::now();
        renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, options.width, options.height}, drawOptions);
        glFinish();
        if (i == 0) continue;
        evaluateMs.push_back(evaluated_);
        drawMs.push_back(millisecondsSince(drawStart));
        frameMs.push_back(millisecondsSince(start));
    }
    return {median(evaluateMs), median(drawMs), median(frameMs), renderer.stats().skinPaletteUpdates, renderer.stats().meshVertexUpdates};
}

int runFoxes(const BenchOptions& options) {
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::PluginHost host(registry);
    host.loadSearchPath(engine::PluginHost::defaultSearchPath());
    const std::filesystem::path file = writeFoxScene(options.foxes);
    const auto scene = engine::loadScene(file, registry);
    std::filesystem::remove(file);
    engine::gl::OffscreenContext context;
    const FoxTimes gpu = timeFoxes(*scene, options, true);
    const FoxTimes cpu = timeFoxes(*scene, options, false);
    std::printf("viewer_bench: %s\n", engine::gl::contextDescription().c_str());
    std::printf("foxes: %d animated Foxes (1728 vertices, 24 joints each), %dx%d, %d MSAA samples, median of %d frames\n", options.foxes,
                options.width, options.height, options.samples, options.frames);
    const auto print = [](const char* path, const FoxTimes& t) {
        std::printf("%s: evaluate_ms=%.2f draw_ms=%.2f frame_ms=%.2f (palette uploads %zu, vertex uploads %zu)\n", path, t.evaluateMs,
                    t.drawMs, t.frameMs, t.paletteUpdates, t.vertexUpdates);
    };
    print("gpu_skinning", gpu);
    print("cpu_skinning", cpu);
    std::printf("fox_gpu_frame_ms=%.2f\n", gpu.frameMs);
    std::printf("fox_cpu_frame_ms=%.2f\n", cpu.frameMs);
    std::printf("fox_cpu_vs_gpu_ratio=%.2f\n", cpu.frameMs / gpu.frameMs);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const BenchOptions options = parseArguments(argc, argv);
    if (options.foxes > 0) return runFoxes(options);
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::PluginHost host(registry);
    if (options.terrain) host.loadSearchPath(engine::PluginHost::defaultSearchPath());

    // World units of the scene: the terrain is 4096 m across, the mesh 2.
    const float scale = options.terrain ? 2048.0f : 1.0f;
    engine::Scene scene;
    scene.settings.width = options.width;
    scene.settings.height = options.height;
    double terrainSetupMs = 0.0;
    if (options.terrain) {
        const auto setupStart = std::chrono::steady_clock::now();
        scene.geometries.push_back(make<engine::Geometry>(
            registry, R"({"type": "terrain.fractal", "size": 4097, "extent": 4096, "H": 1.2, "d": 400, "seed": 3,
                          "sea_level": 0, "representation": "heightfield"})"));
        terrainSetupMs = millisecondsSince(setupStart);
        scene.geometryNames.push_back("terrain");
        scene.defaultMaterial = make<engine::Material>(registry, R"({"type": "terrain.altitude", "sea_level": 0, "peak": 900})");
    } else {
        scene.geometries.push_back(std::make_shared<engine::StaticGeometry>(std::make_shared<engine::MeshShape>(heightfield(options.grid))));
        scene.geometryNames.push_back("heightfield");
        scene.defaultMaterial = make<engine::Material>(registry, R"({"type": "glossy", "albedo": [0.5, 0.4, 0.3], "roughness": 0.4})");
    }
    engine::SceneNode node;
    node.name = "field";
    node.geometry = 0;
    scene.nodes.push_back(node);
    scene.roots.push_back(0);
    scene.lights.push_back(make<engine::Light>(registry, R"({"type": "directional", "direction": [-0.3, -1, -0.4], "irradiance": 2})"));
    const auto pointLight = [&](float x) {
        char json[160];
        std::snprintf(json, sizeof json, R"({"type": "point", "position": [%f, %f, %f], "intensity": %f})", x * scale,
                      1.0 * scale, 0.5 * scale, double(scale * scale));
        return make<engine::Light>(registry, json);
    };
    scene.lights.push_back(pointLight(0.5f));
    scene.environment = make<engine::Environment>(registry, R"({"type": "constant", "radiance": 0.2})");
    // The mesh's frames orbit; the terrain's fly in from 3 km towards the centre, 0.2 km a frame.
    const auto frameCamera = [&](int i) {
        char json[256];
        if (options.terrain) {
            const double along = 1.0 - 0.06 * i;
            std::snprintf(json, sizeof json, R"({"type": "perspective", "from": [%f, %f, %f], "to": [0, 0, 0], "fov": 50})",
                          -2600.0 * along, 300.0 + 1200.0 * along, 2600.0 * along);
        } else {
            const float angle = 0.1f * float(i);
            std::snprintf(json, sizeof json, R"({"type": "perspective", "from": [%f, 1.3, %f], "to": [0, 0, 0], "fov": 45})",
                          1.7 * std::sin(angle), 1.7 * std::cos(angle));
        }
        return make<engine::Camera>(registry, json);
    };
    scene.cameras.push_back({"main", frameCamera(0), -1});

    const auto start = std::chrono::steady_clock::now();
    engine::gl::OffscreenContext context;
    const double contextMs = millisecondsSince(start);

    const auto firstStart = std::chrono::steady_clock::now();
    engine::gl::SceneRenderer renderer(engine::gl::defaultShaderFolder());
    engine::EvaluatedScene evaluated = scene.evaluate(0.0);
    engine::gl::DrawOptions drawOptions;
    drawOptions.samples = options.samples;
    drawOptions.pixelError = options.pixelError;
    drawOptions.triangleBudget = std::size_t(options.triangleBudget);
    engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, options.width, options.height};
    renderer.draw(evaluated, view, drawOptions);
    const engine::Image first = renderer.readColor();
    const double firstFrameMs = millisecondsSince(firstStart);

    // Orbiting views through cameras made as the viewer makes them.
    std::vector<double> frameMs, shadowFrameMs;
    std::shared_ptr<engine::Camera> camera;  // the view's camera, alive while the view uses it
    const std::size_t updatesBefore = renderer.stats().viewMeshUpdates;
    std::size_t trianglesSum = 0, piecesDrawn = 0, piecesCulled = 0;
    viewer::NavigationQuality quality(options.frameTimeTargetMs);
    for (int i = 0; i < options.frames; ++i) {
        camera = frameCamera(i + 1);
        engine::gl::View moving = view;
        moving.camera = camera.get();
        const double scale = quality.scale(true);
        moving.width = std::max(1, int(std::lround(view.width * scale)));
        moving.height = std::max(1, int(std::lround(view.height * scale)));
        const auto frameStart = std::chrono::steady_clock::now();
        renderer.draw(evaluated, moving, viewer::NavigationQuality::reduced(drawOptions, scale));
        glFinish();
        frameMs.push_back(millisecondsSince(frameStart));
        quality.record(frameMs.back());
        trianglesSum += renderer.stats().triangles;
        piecesDrawn += renderer.stats().viewPiecesDrawn;
        piecesCulled += renderer.stats().viewPiecesCulled;
    }
    const std::size_t lodUpdates = renderer.stats().viewMeshUpdates - updatesBefore;
    const double movingScale = quality.scale(true);
    // The last view at rest, at full quality: the first frame refines the level of detail for
    // the full resolution, the others only draw (nothing to select, upload or shadow).
    view.camera = camera.get();
    const auto restStart = std::chrono::steady_clock::now();
    renderer.draw(evaluated, view, drawOptions);
    glFinish();
    const double restFrameMs = millisecondsSince(restStart);
    std::vector<double> stillFrameMs;
    for (int i = 0; i < options.frames; ++i) {
        const auto frameStart = std::chrono::steady_clock::now();
        renderer.draw(evaluated, view, drawOptions);
        glFinish();
        stillFrameMs.push_back(millisecondsSince(frameStart));
    }
    for (int i = 0; i < options.frames; ++i) {
        scene.lights[1] = pointLight(0.5f - 0.05f * float(i));
        evaluated = scene.evaluate(0.0);
        const auto frameStart = std::chrono::steady_clock::now();
        renderer.draw(evaluated, view, drawOptions);
        glFinish();
        shadowFrameMs.push_back(millisecondsSince(frameStart));
    }
    const auto readStart = std::chrono::steady_clock::now();
    const engine::Image image = renderer.readColor();
    const double readbackMs = millisecondsSince(readStart);

    std::printf("viewer_bench: %s\n", engine::gl::contextDescription().c_str());
    std::printf("scene: %zu triangles, %dx%d, %d MSAA samples, %d frames per figure; %zu triangles in each of the shadow maps' layers\n",
                renderer.stats().triangles, options.width, options.height, options.samples, options.frames,
                renderer.stats().shadowTriangles);
    if (options.terrain) {
        std::printf("terrain: 4097x4097 heights, pixel error %.2f, %zu triangles per frame on average, lod_updates=%zu of %d frames\n",
                    double(options.pixelError), trianglesSum / std::size_t(options.frames), lodUpdates, options.frames);
        std::printf("terrain: %zu patches drawn and %zu outside the view per frame on average, triangle budget %d\n",
                    piecesDrawn / std::size_t(options.frames), piecesCulled / std::size_t(options.frames), options.triangleBudget);
        std::printf("terrain_setup_ms=%.1f\n", terrainSetupMs);
    }
    std::printf("context_ms=%.1f\n", contextMs);
    std::printf("first_frame_ms=%.1f\n", firstFrameMs);
    if (options.frameTimeTargetMs > 0.0)
        std::printf("navigation: frame-time target %.0f ms, moving frames drawn at %.0f%% of %dx%d at the end\n",
                    options.frameTimeTargetMs, 100.0 * movingScale, options.width, options.height);
    std::printf("frame_rest_ms=%.1f\n", restFrameMs);
    std::printf("frame_still_ms=%.1f\n", median(stillFrameMs));
    std::printf("frame_shadows_ms=%.1f\n", median(shadowFrameMs));
    std::printf("readback_ms=%.1f (%dx%d)\n", readbackMs, image.width, image.height);
    std::printf("frame_ms=%.1f\n", median(frameMs));
    return first.width == options.width ? 0 : 1;
}

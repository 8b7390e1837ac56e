// viewer: draws scene files with the OpenGL backend, in a window or headless. Library code
// throws; this is the one place that prints errors and chooses exit codes.

#include "options.h"
#include "window_app.h"

#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/scene_loader.h>
#include <engine/simulation.h>
#include <engine_gl/offscreen_context.h>
#include <engine_gl/scene_renderer.h>
#include <engine_gl/shader.h>

#include <chrono>
#include <iostream>

namespace {

int runHeadless(const viewer::Options& options, const engine::Scene& scene, std::size_t importWarnings) {
    const int width = options.width.value_or(scene.settings.width);
    const int height = options.height.value_or(scene.settings.height);
    engine::checkImageSize(width, height);
    const engine::WriteOptions colorOptions{};
    const engine::WriteOptions maskOptions{engine::PixelFormat::UInt8, false};
    engine::checkImageOutput(options.output, colorOptions);
    if (options.mask) engine::checkImageOutput(*options.mask, maskOptions);

    const auto start = std::chrono::steady_clock::now();
    engine::gl::OffscreenContext context;
    engine::gl::SceneRenderer renderer(options.shaderDir.value_or(engine::gl::defaultShaderFolder()));
    engine::gl::DrawOptions drawOptions;
    drawOptions.samples = options.samples;
    drawOptions.shadows = options.shadows;
    drawOptions.raycast = options.raycast;
    drawOptions.raycastCostly = options.raycastCostly;
    drawOptions.skeletons = options.skeletons;
    drawOptions.gpuSkinning = options.gpuSkinning;
    drawOptions.pixelError = options.pixelError;
    drawOptions.triangleBudget = std::size_t(options.triangleBudget);

    const std::vector<int> frames = options.frames ? options.frames->frames() : std::vector<int>{scene.settings.frameStart};
    const bool sequence = options.frames.has_value();
    for (const int frame : frames) {
        const engine::EvaluatedScene evaluated = scene.evaluate(scene.frameTime(frame), options.camera.value_or(""));
        const engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, width, height};
        renderer.draw(evaluated, view, drawOptions);
        if (renderer.stats().lightsLeftOut > 0 && frame == frames.front())
            std::cerr << "viewer: warning: the OpenGL view is lit by the first " << engine::gl::kMaxDrawnLights
                      << " lights; " << renderer.stats().lightsLeftOut << " more are left out\n";
        const std::filesystem::path colorPath = sequence ? render_cli::framePath(options.output, frame) : options.output;
        engine::writeImage(colorPath, renderer.readColor(), colorOptions);
        if (options.mask)
            engine::writeImage(sequence ? render_cli::framePath(*options.mask, frame) : *options.mask,
                               renderer.drawMask(evaluated, view, drawOptions), maskOptions);
        if (!options.quiet) {
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::cerr << "wrote " << colorPath.string() << " (" << width << "x" << height << ", "
                      << renderer.stats().triangles << " triangles, OpenGL " << engine::gl::contextDescription() << ", "
                      << int(seconds * 1000.0 + 0.5) << " ms since start"
                      << render_cli::importWarningsNote(importWarnings) << ")\n";
        }
    }
    return 0;
}

int run(const viewer::Options& options) {
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::PluginHost host(registry);
    host.loadSearchPath(options.pluginPaths.empty() ? engine::PluginHost::defaultSearchPath() : options.pluginPaths);
    const std::unique_ptr<engine::Scene> scene =
        engine::loadScene(options.scene, registry, engine::SceneLoadOptions{options.strictImport});
    const std::size_t importWarnings = render_cli::printImportWarnings("viewer", scene->importWarnings);
    // Simulated geometry steps on from in-memory checkpoints when the timeline jumps, forward
    // or back, or reads a baked cache.
    engine::SimulationSettings simulation;
    if (options.cache) simulation.cacheFolder = *options.cache;
    engine::configureSimulations(*scene, simulation);
    if (options.headless) return runHeadless(options, *scene, importWarnings);
    return viewer::runWindow(options, *scene, registry);
}

}  // namespace

int main(int argc, char** argv) {
    viewer::Options options;
    return render_cli::runCommand("viewer", options.scene, [&] {
        options = viewer::parseOptions(std::vector<std::string>(argv, argv + argc));
        if (options.help) {
            std::cout << viewer::usage();
            return 0;
        }
        return run(options);
    });
}

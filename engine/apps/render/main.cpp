// render: the command-line offline renderer. Library code throws; this is the one place that
// prints errors and chooses exit codes.

#include "options.h"

#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/render.h>
#include <engine/scene_loader.h>
#include <engine/simulation.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <unistd.h>

namespace {

constexpr int kExitInterrupted = 130;  // as a shell reports SIGINT

std::atomic<bool> interrupted{false};

extern "C" void onInterrupt(int) {
    interrupted.store(true);
    // A second Ctrl-C ends the process at once.
    std::signal(SIGINT, SIG_DFL);
}

std::string formatSeconds(double seconds) {
    char text[32];
    if (seconds < 60.0) {
        std::snprintf(text, sizeof text, "%.1fs", seconds);
    } else {
        const int whole = int(seconds + 0.5);
        std::snprintf(text, sizeof text, "%dm%02ds", whole / 60, whole % 60);
    }
    return text;
}

// A one-line progress bar on stderr, redrawn at most ten times a second.
class ProgressBar {
public:
    ProgressBar(bool enabled, std::string label) : enabled_(enabled), label_(std::move(label)) {}

    void update(int done, int total) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        if (done < total && now - lastDraw_ < std::chrono::milliseconds(100)) return;
        lastDraw_ = now;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const double fraction = total > 0 ? double(done) / total : 1.0;
        constexpr int kWidth = 30;
        const int filled = int(fraction * kWidth);
        std::string bar(std::size_t(filled), '#');
        bar.resize(kWidth, ' ');
        std::string eta = fraction > 0.0 ? formatSeconds(elapsed * (1.0 - fraction) / fraction) : "?";
        std::fprintf(stderr, "\r%s [%s] %3d%%  ETA %s   ", label_.c_str(), bar.c_str(), int(fraction * 100.0), eta.c_str());
        std::fflush(stderr);
        drawn_ = true;
    }
    void finish() {
        if (drawn_) std::fprintf(stderr, "\r\033[K");
    }

private:
    bool enabled_;
    std::string label_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point lastDraw_{};
};

void listPlugins(const engine::Registry& registry, const engine::PluginHost& host) {
    std::cout << "built in:\n";
    for (const engine::TypeInfo* type : registry.all())
        if (type->library == "<builtin>")
            std::cout << "  " << engine::categoryName(type->category) << " " << type->type << ": " << type->description << "\n";
    for (const engine::LoadedLibrary& library : host.libraries()) {
        std::cout << library.name << " (" << library.path.string() << "): " << library.description << "\n";
        for (const auto& [category, type] : library.types) {
            const engine::TypeInfo* info = registry.find(category, type);
            std::cout << "  " << engine::categoryName(category) << " " << type << ": "
                      << (info ? info->description : std::string()) << "\n";
        }
    }
}

engine::RenderSettings applyOverrides(engine::RenderSettings settings, const render_cli::Options& options) {
    if (options.width) settings.width = *options.width;
    if (options.height) settings.height = *options.height;
    if (options.samplesPerPixel) settings.samplesPerPixel = *options.samplesPerPixel;
    // The scene's integrator keys belong to its type: another type starts from its defaults.
    if (options.integrator && *options.integrator != settings.integrator.type)
        settings.integrator = engine::RenderObjectChoice(*options.integrator);
    return settings;
}

// Steps taken and baked states read by every simulated geometry of the scene so far.
engine::SimulationStats simulationTotals(const engine::Scene& scene) {
    engine::SimulationStats totals;
    for (const auto& [name, geometry] : engine::simulatedGeometries(scene)) {
        const engine::SimulationStats stats = geometry->stats();
        totals.steps += stats.steps;
        totals.statesRead += stats.statesRead;
    }
    return totals;
}

// render --bake: simulates the frames once and writes their states; no image.
int bake(const engine::Scene& scene, const render_cli::Options& options, bool showProgress) {
    const render_cli::FrameRange& range = *options.bake;
    ProgressBar progress(showProgress, "baking");
    const engine::BakeReport report = engine::bakeSimulations(
        scene, {range.first, range.last, range.step}, *options.cache, [&](int done, int total) { progress.update(done, total); },
        &interrupted);
    progress.finish();
    if (report.cancelled) {
        std::cerr << "render: interrupted; the bake into " << options.cache->string() << " did not finish (it has no manifest)\n";
        return kExitInterrupted;
    }
    if (!options.quiet)
        std::cerr << "baked " << report.framesWritten << " frames of " << report.geometries << " simulated geometr"
                  << (report.geometries == 1 ? "y" : "ies") << " into " << options.cache->string() << " ("
                  << simulationTotals(scene).steps << " steps)\n";
    return 0;
}

int run(const render_cli::Options& options) {
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::PluginHost host(registry);
    host.loadSearchPath(options.pluginPaths.empty() ? engine::PluginHost::defaultSearchPath() : options.pluginPaths);
    if (options.listPlugins) {
        listPlugins(registry, host);
        if (options.scene.empty()) return 0;
    }

    const std::unique_ptr<engine::Scene> scene =
        engine::loadScene(options.scene, registry, engine::SceneLoadOptions{options.strictImport});
    const std::size_t importWarnings = render_cli::printImportWarnings("render", scene->importWarnings);
    const bool showProgress = !options.quiet && ::isatty(STDERR_FILENO);
    engine::SimulationSettings simulation;
    simulation.threads = options.threads.value_or(0);
    if (options.cache && !options.bake) simulation.cacheFolder = *options.cache;
    engine::configureSimulations(*scene, simulation);
    if (options.bake) return bake(*scene, options, showProgress);

    const engine::RenderSettings settings = applyOverrides(scene->settings, options);
    engine::checkImageSize(settings.width, settings.height);
    if (options.integrator && !registry.find(engine::Category::Integrator, *options.integrator)) {
        std::string names;
        for (const engine::TypeInfo* type : registry.types(engine::Category::Integrator))
            names += (names.empty() ? "" : ", ") + type->type;
        throw render_cli::UsageError("--integrator: unknown integrator '" + *options.integrator + "' (choose from " + names + ")");
    }

    std::filesystem::path output = options.output;
    if (output.empty()) output = options.scene.stem().string() + ".png";
    const engine::WriteOptions colorOptions{options.pixelFormat, true};
    const engine::WriteOptions maskOptions{engine::PixelFormat::UInt8, false};
    const engine::WriteOptions aovOptions{engine::PixelFormat::Float, false};
    engine::checkImageOutput(output, colorOptions);
    if (options.mask) engine::checkImageOutput(*options.mask, maskOptions);

    std::vector<int> frames;
    if (options.frames) {
        frames = options.frames->frames();
    } else {
        frames = {settings.frameStart};
    }
    const bool sequence = options.frames.has_value();
    auto pathFor = [&](const std::filesystem::path& path, int frame) {
        return sequence ? render_cli::framePath(path, frame) : path;
    };

    engine::Renderer renderer(*scene, registry);
    for (std::size_t index = 0; index < frames.size(); ++index) {
        const int frame = frames[index];
        engine::RenderRequest request;
        request.settings = settings;
        request.time = scene->frameTime(frame);
        request.aovs = options.aovs;
        request.mask = options.mask.has_value();
        request.threads = options.threads.value_or(0);
        request.cancel = &interrupted;
        const std::string label = sequence ? "frame " + std::to_string(frame) + " (" + std::to_string(index + 1) + "/" +
                                                 std::to_string(frames.size()) + ")"
                                           : "rendering";
        ProgressBar progress(showProgress, label);
        request.progress = [&progress](int done, int total) { progress.update(done, total); };
        const engine::SimulationStats simulatedBefore = simulationTotals(*scene);
        engine::RenderResult result = renderer.render(request);
        const engine::SimulationStats simulatedAfter = simulationTotals(*scene);
        progress.finish();
        if (result.cancelled) {
            std::cerr << "render: interrupted; frame " << frame << " was not written\n";
            return kExitInterrupted;
        }

        const std::filesystem::path colorPath = pathFor(output, frame);
        engine::writeImage(colorPath, result.color, colorOptions);
        if (options.mask) engine::writeImage(pathFor(*options.mask, frame), result.mask, maskOptions);
        for (const auto& [aov, image] : result.aovs)
            engine::writeImage(pathFor(render_cli::taggedPath(output, engine::aovName(aov), ".exr"), frame), image, aovOptions);
        if (!options.quiet) {
            std::cerr << "wrote " << colorPath.string() << " (" << settings.width << "x" << settings.height << ", "
                      << settings.samplesPerPixel << " spp, " << settings.integrator.type << ", "
                      << formatSeconds(result.seconds) << " tracing, " << formatSeconds(result.accelerator.buildSeconds)
                      << " BVH build";
            if (!engine::simulatedGeometries(*scene).empty())
                std::cerr << ", " << simulatedAfter.steps - simulatedBefore.steps << " simulation steps, "
                          << simulatedAfter.statesRead - simulatedBefore.statesRead << " baked states read";
            std::cerr << render_cli::importWarningsNote(importWarnings) << ")\n";
            if (result.discardedSamples > 0)
                std::cerr << "render: warning: " << result.discardedSamples << " samples had non-finite radiance and were dropped\n";
        }
        if (interrupted.load()) {
            std::cerr << "render: interrupted after frame " << frame << "\n";
            return kExitInterrupted;
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGINT, onInterrupt);
    render_cli::Options options;
    return render_cli::runCommand("render", options.scene, [&] {
        options = render_cli::parseOptions(std::vector<std::string>(argv, argv + argc));
        if (options.help) {
            std::cout << render_cli::usage();
            return 0;
        }
        return run(options);
    });
}

// render: the command-line offline renderer. Library code throws; this is the one place that
// prints errors and chooses exit codes.

#include "checkpoint.h"
#include "options.h"
#include "tiles.h"

#include <engine/hash.h>
#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/render.h>
#include <engine/scene_loader.h>
#include <engine/simulation.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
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

// render --info: what a tool cutting the scene into tasks (tools/farm) needs, as one JSON line.
void printInfo(const engine::Scene& scene, const engine::RenderSettings& settings) {
    const auto quoted = [](const std::string& text) {
        std::string json = "\"";
        for (char c : text) json += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
        return json + "\"";
    };
    std::string simulated;
    for (const auto& [name, geometry] : engine::simulatedGeometries(scene)) simulated += (simulated.empty() ? "" : ", ") + quoted(name);
    std::cout << "{\"width\": " << settings.width << ", \"height\": " << settings.height << ", \"spp\": " << settings.samplesPerPixel
              << ", \"fps\": " << settings.framesPerSecond << ", \"frames\": [" << settings.frameStart << ", " << settings.frameEnd
              << "], \"simulated_geometries\": [" << simulated << "]}\n";
}

// render --merge: the tiles assembled into one image, or every problem with them.
int merge(const render_cli::Options& options) {
    render_cli::MergedImage merged;
    try {
        merged = render_cli::mergeTiles(options.tiles);
    } catch (const render_cli::TileMergeError& e) {
        for (const std::string& problem : e.problems()) std::cerr << "render: merge: " << problem << "\n";
        std::cerr << "render: " << options.output.string() << " was not written\n";
        return render_cli::kExitError;
    }
    engine::writeImage(options.output, merged.image, {options.pixelFormat, true});
    if (!options.quiet)
        std::cerr << "merged " << options.tiles.size() << " tiles into " << options.output.string() << " ("
                  << merged.image.width << "x" << merged.image.height << ")\n";
    return 0;
}

// The scene file's contents as a hash: tiles and checkpoints name what they are part of by it.
std::string sceneContentsHash(const std::filesystem::path& scene) {
    std::ifstream in(scene, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string text = bytes.str();
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(engine::fnv1a64(text.data(), text.size())));
    return hex;
}

// Everything a frame's pixels depend on besides the region: tiles with the same source are
// parts of one image, and a checkpoint's samples are valid only for the same source.
std::string frameSource(const std::string& sceneHash, int frame, const engine::RenderSettings& settings) {
    return "scene fnv1a64:" + sceneHash + ", frame " + std::to_string(frame) + ", " + std::to_string(settings.width) + "x" +
           std::to_string(settings.height) + ", " + std::to_string(settings.samplesPerPixel) + " spp, " + settings.integrator.type;
}

std::string checkpointSource(const std::string& source, const engine::RenderRequest& request, const engine::PixelRect& region) {
    bool coverage = false;
    for (engine::Aov aov : request.aovs) coverage = coverage || aov == engine::Aov::Coverage;
    return source + ", pixels " + std::to_string(region.width) + "x" + std::to_string(region.height) + " at (" +
           std::to_string(region.x) + ", " + std::to_string(region.y) + ")" + (coverage ? ", coverage" : "");
}

// Renders one frame in passes of one sample per pixel, saving the sums to `checkpoint` every
// `interval` and starting from the sums found there. Returns the last pass's result (its
// images made from all the samples), or a cancelled one.
engine::RenderResult renderWithCheckpoints(engine::Renderer& renderer, engine::RenderRequest request,
                                           const std::filesystem::path& checkpoint, const std::string& source,
                                           const render_cli::CheckpointInterval& interval, ProgressBar& progress) {
    const engine::PixelRect region = request.region.empty()
                                         ? engine::PixelRect{0, 0, request.settings.width, request.settings.height}
                                         : request.region;
    const int samples = request.settings.samplesPerPixel;
    engine::SampleSums sums = std::filesystem::exists(checkpoint)
                                  ? render_cli::readCheckpoint(checkpoint, source, region.width, region.height)
                                  : engine::SampleSums(region.width, region.height);
    // Checkpoints are saved only before the last pass, so one always has samples left to take.
    if (sums.samples >= samples)
        throw engine::Error(checkpoint.string() + ": holds " + std::to_string(sums.samples) + " samples per pixel of " +
                            std::to_string(samples) + "; remove it to render from the start");
    // Said even with --quiet: a farm task's log should show that it resumed.
    if (sums.samples > 0)
        std::cerr << "render: resuming from " << checkpoint.string() << " (" << sums.samples << " of " << samples
                  << " samples per pixel done)\n";

    request.sums = &sums;
    request.settings.samplesPerPixel = 1;
    request.progress = nullptr;
    auto lastSave = std::chrono::steady_clock::now();
    int passesSinceSave = 0;
    engine::RenderResult result;
    double seconds = 0.0;
    while (true) {
        request.firstSample = sums.samples;
        result = renderer.render(request);
        seconds += result.seconds;
        if (result.cancelled || sums.samples == samples) break;
        progress.update(int(sums.samples), samples);
        ++passesSinceSave;
        const double sinceSave = std::chrono::duration<double>(std::chrono::steady_clock::now() - lastSave).count();
        if (interval.passes > 0 ? passesSinceSave >= interval.passes : sinceSave >= interval.seconds) {
            render_cli::writeCheckpoint(checkpoint, source, sums);
            lastSave = std::chrono::steady_clock::now();
            passesSinceSave = 0;
        }
    }
    result.discardedSamples = sums.discarded;
    result.seconds = seconds;
    return result;
}

int run(const render_cli::Options& options) {
    if (options.merge) return merge(options);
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

    if (options.info) {
        printInfo(*scene, settings);
        return 0;
    }

    // A tile is the pixels of --tile or --tile-rect, written with its place in the picture.
    engine::PixelRect region;
    if (options.tile) region = render_cli::tileBand(*options.tile, settings.width, settings.height);
    if (options.tileRect) region = *options.tileRect;
    const bool tiled = !region.empty();
    const std::string sceneHash = tiled || options.checkpoint ? sceneContentsHash(options.scene) : std::string();

    std::filesystem::path output = options.output;
    if (output.empty()) output = options.scene.stem().string() + (tiled ? ".exr" : ".png");
    engine::WriteOptions colorOptions{options.pixelFormat, true};
    engine::WriteOptions maskOptions{engine::PixelFormat::UInt8, false};
    engine::WriteOptions aovOptions{engine::PixelFormat::Float, false};
    if (tiled) {
        colorOptions.format = engine::PixelFormat::Float;  // lossless, so that merging gives the whole render's file
        for (engine::WriteOptions* tile : {&colorOptions, &aovOptions}) {
            tile->originX = region.x, tile->originY = region.y;
            tile->fullWidth = settings.width, tile->fullHeight = settings.height;
        }
    }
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
        request.region = region;
        request.threads = options.threads.value_or(0);
        request.cancel = &interrupted;
        const std::string label = sequence ? "frame " + std::to_string(frame) + " (" + std::to_string(index + 1) + "/" +
                                                 std::to_string(frames.size()) + ")"
                                           : "rendering";
        ProgressBar progress(showProgress, label);
        request.progress = [&progress](int done, int total) { progress.update(done, total); };
        const std::string source = tiled || options.checkpoint ? frameSource(sceneHash, frame, settings) : std::string();
        if (tiled) colorOptions.attributes = aovOptions.attributes = {{render_cli::kTileSourceAttribute, source}};
        const engine::SimulationStats simulatedBefore = simulationTotals(*scene);
        engine::RenderResult result =
            options.checkpoint
                ? renderWithCheckpoints(renderer, request, pathFor(*options.checkpoint, frame), checkpointSource(source, request, region),
                                        options.checkpointEvery, progress)
                : renderer.render(request);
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
        // Only once the images are in place: a render killed before still has its samples.
        if (options.checkpoint) std::filesystem::remove(pathFor(*options.checkpoint, frame));
        if (!options.quiet) {
            std::cerr << "wrote " << colorPath.string() << " (";
            if (tiled)
                std::cerr << "tile " << region.width << "x" << region.height << " at (" << region.x << ", " << region.y << ") of ";
            std::cerr << settings.width << "x" << settings.height << ", "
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
        // Answered before any plugin is loaded (and so are wrong command lines, which
        // parseOptions throws): they cost the process start-up only.
        if (options.help) {
            std::cout << render_cli::usage();
            return 0;
        }
        if (options.version) {
            std::cout << render_cli::versionText();
            return 0;
        }
        return run(options);
    });
}

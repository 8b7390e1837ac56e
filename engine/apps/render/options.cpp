#include "options.h"

#include <charconv>
#include <cstdio>
#include <iostream>

namespace render_cli {

namespace {

int parseInt(const std::string& flag, const std::string& text) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, error] = std::from_chars(text.data(), end, value);
    if (error == std::errc::result_out_of_range) throw UsageError(flag + ": " + text + " is out of range");
    if (error != std::errc() || ptr != end || text.empty())
        throw UsageError(flag + ": expected an integer, got '" + text + "'");
    return value;
}

std::vector<std::string> splitList(const std::string& text, char separator) {
    std::vector<std::string> items;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = text.find(separator, start);
        items.push_back(text.substr(start, end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return items;
}

engine::PixelFormat parsePixelFormat(const std::string& text) {
    if (text == "uint8") return engine::PixelFormat::UInt8;
    if (text == "uint16") return engine::PixelFormat::UInt16;
    if (text == "half") return engine::PixelFormat::Half;
    if (text == "float") return engine::PixelFormat::Float;
    throw UsageError("--pixel-format: unknown format '" + text + "' (choose from uint8, uint16, half, float)");
}

}  // namespace

int runCommand(const std::string& program, const std::filesystem::path& scene, const std::function<int()>& body) {
    try {
        return body();
    } catch (const UsageError& e) {
        std::cerr << program << ": " << e.what() << "\nTry '" << program << " --help'.\n";
        return kExitUsage;
    } catch (const engine::SceneError& e) {
        for (const engine::Diagnostic& diagnostic : e.diagnostics()) std::cerr << diagnostic.toString() << "\n";
        std::cerr << program << ": " << e.diagnostics().size() << (e.diagnostics().size() == 1 ? " error" : " errors") << " in "
                  << scene.string() << "\n";
        return kExitError;
    } catch (const std::exception& e) {
        std::cerr << program << ": error: " << e.what() << "\n";
        return kExitError;
    }
}

int parseBoundedInt(const std::string& flag, const std::string& text, int min, int max) {
    const int value = parseInt(flag, text);
    if (value < min || value > max)
        throw UsageError(flag + ": " + text + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return value;
}

double parseBoundedNumber(const std::string& flag, const std::string& text, double min, double max) {
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, error] = std::from_chars(text.data(), end, value);
    if (error != std::errc() || ptr != end || text.empty()) throw UsageError(flag + ": expected a number, got '" + text + "'");
    if (!(value >= min && value <= max)) {
        char range[96];
        std::snprintf(range, sizeof range, "[%g, %g]", min, max);
        throw UsageError(flag + ": " + text + " must be in " + range);
    }
    return value;
}

const std::string& ArgumentCursor::value() {
    if (index_ + 1 >= arguments_.size()) throw UsageError(argument() + ": missing value");
    return arguments_[++index_];
}

void ArgumentCursor::takeScene(std::filesystem::path& scene) const {
    const std::string& text = argument();
    if (!text.empty() && text[0] == '-') throw UsageError("unknown option " + text);
    if (!scene.empty()) throw UsageError("more than one scene file given ('" + scene.string() + "' and '" + text + "')");
    scene = text;
}

std::size_t printImportWarnings(const std::string& program, const std::vector<engine::Diagnostic>& warnings) {
    for (const engine::Diagnostic& warning : warnings) std::cerr << program << ": warning: " << warning.toString() << "\n";
    return warnings.size();
}

std::string importWarningsNote(std::size_t count) {
    if (count == 0) return {};
    return ", " + std::to_string(count) + (count == 1 ? " import warning" : " import warnings");
}

std::vector<std::filesystem::path> parsePluginPath(const std::string& text) {
    std::vector<std::filesystem::path> folders;
    for (const std::string& folder : splitList(text, ':'))
        if (!folder.empty()) folders.emplace_back(folder);
    return folders;
}

std::vector<int> FrameRange::frames() const {
    std::vector<int> result;
    for (long long frame = first; frame <= last; frame += step) result.push_back(int(frame));
    return result;
}

FrameRange parseFrameRange(const std::string& text, const std::string& flag) {
    FrameRange range;
    std::string span = text;
    if (const std::size_t colon = text.find(':'); colon != std::string::npos) {
        span = text.substr(0, colon);
        range.step = parseBoundedInt(flag + " step", text.substr(colon + 1), 1, 1 << 20);
    }
    // The separator is the first '-' after the first character, so "-5--2" reads as -5 to -2.
    const std::size_t dash = span.find('-', 1);
    if (dash == std::string::npos) {
        range.first = range.last = parseInt(flag, span);
    } else {
        range.first = parseInt(flag, span.substr(0, dash));
        range.last = parseInt(flag, span.substr(dash + 1));
    }
    if (range.last < range.first)
        throw UsageError(flag + ": the range " + text + " ends before it starts");
    constexpr long long kMaxFrames = 1000000;
    if ((static_cast<long long>(range.last) - range.first) / range.step + 1 > kMaxFrames)
        throw UsageError(flag + ": " + text + " has more than " + std::to_string(kMaxFrames) + " frames");
    return range;
}

std::filesystem::path framePath(const std::filesystem::path& path, int frame) {
    char digits[16];
    std::snprintf(digits, sizeof digits, "%04d", frame);
    std::filesystem::path result = path;
    result.replace_filename(path.stem().string() + "." + digits + path.extension().string());
    return result;
}

std::filesystem::path taggedPath(const std::filesystem::path& path, const std::string& tag, const std::string& extension) {
    std::filesystem::path result = path;
    result.replace_filename(path.stem().string() + "." + tag + extension);
    return result;
}

CheckpointInterval parseCheckpointInterval(const std::string& text, const std::string& flag) {
    CheckpointInterval interval;
    if (!text.empty() && text.back() == 's') {
        interval.seconds = parseBoundedNumber(flag, text.substr(0, text.size() - 1), 0.0, 1e9);
    } else {
        interval.passes = parseBoundedInt(flag, text, 1, kMaxSamplesPerPixel);
    }
    return interval;
}

namespace {

// Refuses the flags given (the `given` of each pair) that `mode` would silently ignore.
void refuseWith(const std::string& mode, const std::string& reason, std::initializer_list<std::pair<bool, const char*>> flags) {
    for (const auto& [given, flag] : flags)
        if (given) throw UsageError(mode + " " + reason + ": drop " + flag);
}

void checkCombinations(const Options& options) {
    const bool tiled = options.tile || options.tileRect;
    if (options.tile && options.tileRect) throw UsageError("--tile and --tile-rect both choose the pixels: give one");
    if (options.bake) {
        if (!options.cache) throw UsageError("--bake needs --cache DIR, the folder to write the states into");
        refuseWith("--bake", "writes simulation states, not images (render the baked frames afterwards with --cache)",
                   {{!options.output.empty(), "-o"}, {options.frames.has_value(), "--frames"}, {!options.aovs.empty(), "--aov"},
                    {options.mask.has_value(), "--mask"}, {options.samplesPerPixel.has_value(), "--spp"},
                    {options.width.has_value(), "--width"}, {options.height.has_value(), "--height"},
                    {options.integrator.has_value(), "--integrator"},
                    {options.pixelFormat != engine::PixelFormat::Auto, "--pixel-format"}, {tiled, "--tile"},
                    {options.checkpoint.has_value(), "--checkpoint"}});
    }
    if (options.merge) {
        if (options.output.empty()) throw UsageError("--merge needs -o OUT, the image to assemble");
        if (options.tiles.empty()) throw UsageError("--merge needs the tile files to assemble");
        refuseWith("--merge", "assembles rendered tiles, it renders nothing",
                   {{options.frames.has_value(), "--frames"}, {!options.aovs.empty(), "--aov"}, {options.mask.has_value(), "--mask"},
                    {options.samplesPerPixel.has_value(), "--spp"}, {options.width.has_value(), "--width"},
                    {options.height.has_value(), "--height"}, {options.integrator.has_value(), "--integrator"},
                    {tiled, "--tile"}, {options.checkpoint.has_value(), "--checkpoint"}, {options.cache.has_value(), "--cache"}});
    }
    if (tiled)
        refuseWith("--tile", "writes a 32-bit float EXR tile (choose the format when merging)",
                   {{options.mask.has_value(), "--mask (use --aov coverage)"},
                    {options.pixelFormat != engine::PixelFormat::Auto, "--pixel-format"}});
}

}  // namespace

Options parseOptions(const std::vector<std::string>& arguments) {
    Options options;
    std::vector<std::filesystem::path> positional;
    ArgumentCursor cursor(arguments);
    while (cursor.next()) {
        const std::string& argument = cursor.argument();
        const auto value = [&]() -> const std::string& { return cursor.value(); };
        if (argument == "-h" || argument == "--help") {
            options.help = true;
        } else if (argument == "--version") {
            options.version = true;
        } else if (argument == "-o" || argument == "--output") {
            options.output = value();
        } else if (argument == "--spp") {
            options.samplesPerPixel = parseBoundedInt(argument, value(), 1, kMaxSamplesPerPixel);
        } else if (argument == "--width") {
            options.width = parseBoundedInt(argument, value(), 1, engine::kMaxImageSide);
        } else if (argument == "--height") {
            options.height = parseBoundedInt(argument, value(), 1, engine::kMaxImageSide);
        } else if (argument == "--frames") {
            options.frames = parseFrameRange(value());
        } else if (argument == "--bake") {
            options.bake = parseFrameRange(value(), argument);
        } else if (argument == "--cache") {
            options.cache = value();
        } else if (argument == "--threads") {
            options.threads = parseBoundedInt(argument, value(), 1, kMaxThreads);
        } else if (argument == "--integrator") {
            options.integrator = value();
        } else if (argument == "--aov") {
            for (const std::string& name : splitList(value(), ',')) {
                try {
                    options.aovs.push_back(engine::parseAov(name));
                } catch (const engine::Error& e) {
                    throw UsageError(std::string("--aov: ") + e.what());
                }
            }
        } else if (argument == "--tile") {
            options.tile = parseTileIndex(value());
        } else if (argument == "--tile-rect") {
            options.tileRect = parseTileRect(value());
        } else if (argument == "--merge") {
            options.merge = true;
        } else if (argument == "--checkpoint") {
            options.checkpoint = value();
        } else if (argument == "--checkpoint-every") {
            options.checkpointEvery = parseCheckpointInterval(value());
        } else if (argument == "--mask") {
            options.mask = value();
        } else if (argument == "--plugin-path") {
            for (std::filesystem::path& folder : parsePluginPath(value())) options.pluginPaths.push_back(std::move(folder));
        } else if (argument == "--pixel-format") {
            options.pixelFormat = parsePixelFormat(value());
        } else if (argument == "--strict-import") {
            options.strictImport = true;
        } else if (argument == "-q" || argument == "--quiet") {
            options.quiet = true;
        } else if (argument == "--info") {
            options.info = true;
        } else if (argument == "--list-plugins") {
            options.listPlugins = true;
        } else if (!argument.empty() && argument[0] == '-') {
            throw UsageError("unknown option " + argument);
        } else {
            positional.emplace_back(argument);  // the scene, or with --merge the tiles
        }
    }
    if (options.merge) {
        options.tiles = std::move(positional);
    } else {
        if (positional.size() > 1)
            throw UsageError("more than one scene file given ('" + positional[0].string() + "' and '" + positional[1].string() + "')");
        if (!positional.empty()) options.scene = positional[0];
        if (options.scene.empty() && !options.help && !options.version && !options.listPlugins)
            throw UsageError("no scene file given");
    }
    checkCombinations(options);
    return options;
}

std::string versionText() { return "render (fractal-engine) " ENGINE_VERSION "\n"; }

std::string usage() {
    return R"(usage: render SCENE [-o OUT] [options]

Renders a scene file with Embree and writes the image through OpenImageIO.

  -o, --output OUT       image to write (.png, .exr, ...); default: SCENE's name with .png
      --spp N            samples per pixel (1..65536), overrides render.spp
      --width W          image width in pixels (1..16384), overrides render.width
      --height H         image height in pixels (1..16384), overrides render.height
      --frames A-B[:S]   render frames A to B every S frames to OUT.####.ext; a frame's time
                         is frame / render.fps seconds
      --bake A-B[:S]     simulate the scene's simulated geometries through frames A to B
                         (every S) and write each frame's state into --cache DIR; no image
      --cache DIR        with --bake: the folder to bake into; without: read the states of
                         simulated geometries from DIR instead of simulating (docs/simulation.md)
      --threads N        worker threads (default: every core); the image does not depend on it
      --integrator NAME  path, whitted or normals (or a plugin's), overrides render.integrator
                         (keeping its keys if NAME is its type, else NAME's defaults)
      --aov LIST         comma-separated extra images written as OUT.<name>.exr:
                         depth, normal, albedo, objectid, coverage
      --tile I/N         render tile I (from 0) of N, bands of whole rows, to OUT as a 32-bit
                         float EXR holding the tile's place in the picture (its data window);
                         each pixel gets the samples it gets in a whole render
      --tile-rect X,Y,W,H  the same for the W x H pixels whose top-left corner is (X, Y)
      --merge TILE...    assemble tile files into -o OUT (any format, --pixel-format applies);
                         missing, overlapping or inconsistent tiles are errors, all listed
      --checkpoint FILE  render in passes of one sample per pixel and save the sums to FILE
                         (per frame: FILE.####.ext with --frames); a render started again with
                         the same arguments continues from it; removed once the image is written
      --checkpoint-every N|Ts  save every N passes or every T seconds (default 60s)
      --mask MASK        8-bit mask: 255 where the pixel-centre camera ray hits geometry
      --pixel-format F   uint8 or uint16 for PNG (default uint8), half or float for EXR
                         (default half)
      --plugin-path DIRS ':'-separated plugin folders (default: $ENGINE_PLUGIN_PATH, else the
                         plugins folder beside the executable's folder)
      --strict-import    recoverable problems of imported files (a mesh's unknown material,
                         a PLY header line no standard defines) are errors, not warnings
  -q, --quiet            no progress bar and no summary
      --info             print the scene's image size, samples, frame range, frame rate and
                         simulated geometries (after the overrides) as one JSON line; no image
      --list-plugins     list the loaded plugin libraries and the types they register
      --version          print the engine's version
  -h, --help             show this text

Exit status: 0 on success, 1 on an error in the scene or while rendering, 2 on a wrong
command line, 130 when interrupted (Ctrl-C); an interrupted frame writes no file.
)";
}

}  // namespace render_cli

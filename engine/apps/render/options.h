#pragma once

// The render command line, parsed into options without side effects so that tests can check
// every flag and every refusal.

#include <engine/error.h>
#include <engine/image.h>
#include <engine/render.h>

#include "tiles.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace render_cli {

// A wrong command line: main prints it with a hint to --help and exits with status 2.
class UsageError : public engine::Error {
public:
    using engine::Error::Error;
};

// Exit statuses every command shares.
inline constexpr int kExitError = 1;  // a scene error, a file that cannot be read or written, ...
inline constexpr int kExitUsage = 2;  // a wrong command line

// Runs a command's body and turns what it throws into the messages and exit statuses every
// command shares: a UsageError is "PROGRAM: message" and a hint to --help, status 2; a
// SceneError is each diagnostic and their count in `scene`, status 1; any other exception
// is "PROGRAM: error: message", status 1. `scene` is read only when a SceneError comes.
int runCommand(const std::string& program, const std::filesystem::path& scene, const std::function<int()>& body);

// The integer after a command-line flag, within [min, max]; anything else is a UsageError
// naming the flag. Shared by every application's option parser.
int parseBoundedInt(const std::string& flag, const std::string& text, int min, int max);
// The same for a decimal number (NaN and infinities are refused by the bounds).
double parseBoundedNumber(const std::string& flag, const std::string& text, double min, double max);

// Walks a command line (argv[0] skipped) for every application's option parser: each
// argument in turn, the value of a flag that takes one, and the scene file, the one argument
// that is not a flag.
class ArgumentCursor {
public:
    explicit ArgumentCursor(const std::vector<std::string>& arguments) : arguments_(arguments) {}

    bool next() { return ++index_ < arguments_.size(); }  // false past the last argument
    const std::string& argument() const { return arguments_[index_]; }
    // The argument after the current flag, as its value (UsageError if there is none).
    const std::string& value();
    // The current argument as the scene file: UsageError for an unknown flag or a second scene.
    void takeScene(std::filesystem::path& scene) const;

private:
    const std::vector<std::string>& arguments_;
    std::size_t index_ = 0;
};

// Prints the scene's import warnings as "PROGRAM: warning: <diagnostic>" to stderr, and
// returns the count for the summary line (importWarningsNote).
std::size_t printImportWarnings(const std::string& program, const std::vector<engine::Diagnostic>& warnings);
// ", N import warnings" for a summary line, empty without any.
std::string importWarningsNote(std::size_t count);

// "a:b::c" -> {"a", "b", "c"}: the folders of --plugin-path, empty ones dropped.
std::vector<std::filesystem::path> parsePluginPath(const std::string& text);

// Frames first..last (inclusive) every `step`, from "A-B", "A-B:STEP" or a single "A".
struct FrameRange {
    int first = 0;
    int last = 0;
    int step = 1;

    std::vector<int> frames() const;
};
// Throws UsageError naming `flag`.
FrameRange parseFrameRange(const std::string& text, const std::string& flag = "--frames");

// "out/name.png" at frame 7 -> "out/name.0007.png" (at least four digits; negative frames
// keep their sign: "name.-0003.png").
std::filesystem::path framePath(const std::filesystem::path& path, int frame);
// "out/name.png" with tag "depth" and extension ".exr" -> "out/name.depth.exr".
std::filesystem::path taggedPath(const std::filesystem::path& path, const std::string& tag,
                                 const std::string& extension);

// The largest samples-per-pixel and thread counts accepted; larger requests are refused.
inline constexpr int kMaxSamplesPerPixel = 1 << 16;
inline constexpr int kMaxThreads = 1024;

// --checkpoint-every: save after this many passes (of one sample per pixel), or once this
// many seconds have passed since the last save.
struct CheckpointInterval {
    int passes = 0;          // 0: by time
    double seconds = 60.0;
};
// "N" passes or "Ts" seconds; throws UsageError.
CheckpointInterval parseCheckpointInterval(const std::string& text, const std::string& flag = "--checkpoint-every");

struct Options {
    std::filesystem::path scene;
    std::filesystem::path output;  // empty: <scene stem>.png in the current folder
    std::optional<int> samplesPerPixel;
    std::optional<int> width;
    std::optional<int> height;
    std::optional<FrameRange> frames;
    // --bake: simulate these frames and write their states into `cache` (no images).
    // Without --bake, `cache` holds baked states to read instead of simulating.
    std::optional<FrameRange> bake;
    std::optional<std::filesystem::path> cache;
    std::optional<int> threads;
    std::optional<std::string> integrator;
    std::vector<engine::Aov> aovs;
    // --tile I/N or --tile-rect: render only these pixels, to an EXR tile (docs/farm.md).
    std::optional<TileIndex> tile;
    std::optional<engine::PixelRect> tileRect;
    // --merge: assemble these tile files into `output` instead of rendering.
    bool merge = false;
    std::vector<std::filesystem::path> tiles;
    // Save the running sample sums here and resume from them (per frame with --frames).
    std::optional<std::filesystem::path> checkpoint;
    CheckpointInterval checkpointEvery;
    std::optional<std::filesystem::path> mask;
    std::vector<std::filesystem::path> pluginPaths;
    engine::PixelFormat pixelFormat = engine::PixelFormat::Auto;
    bool strictImport = false;  // import warnings of meshes (and other files) are errors
    bool quiet = false;
    bool listPlugins = false;
    bool info = false;  // print the scene's size, samples, frames and simulated geometries as JSON
    bool help = false;
    bool version = false;
};

// argv[0] is skipped. Throws UsageError for unknown flags, missing or malformed values,
// non-positive sizes or sample counts and a missing scene (unless --help, --version or
// --list-plugins).
Options parseOptions(const std::vector<std::string>& arguments);

std::string usage();
std::string versionText();  // "render (fractal-engine) 0.1.0"

}  // namespace render_cli

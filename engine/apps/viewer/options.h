#pragma once

// The viewer command line, parsed without side effects so that tests can check every flag.

#include "../render/options.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace viewer {

using render_cli::UsageError;

inline constexpr int kDefaultTriangleBudget = 500000;
inline constexpr double kDefaultFrameTimeTargetMs = 100.0;

struct Options {
    std::filesystem::path scene;
    bool headless = false;
    std::filesystem::path output;                  // --headless: the image (required)
    std::optional<std::filesystem::path> mask;     // --headless: the coverage mask
    std::optional<int> width;
    std::optional<int> height;
    std::optional<render_cli::FrameRange> frames;
    std::optional<int> exitAfter;                  // window: draw N frames, then exit
    std::optional<std::filesystem::path> screenshot;
    bool screenshotWindow = false;                 // the screenshot is the whole window, overlay included
    std::optional<std::string> camera;
    int samples = 4;                               // MSAA samples
    bool shadows = true;
    // Level-of-detail shapes (the terrain): the screen-space error wanted, pixels, and the most
    // triangles each may give (0: no limit).
    float pixelError = 1.0f;
    int triangleBudget = kDefaultTriangleBudget;
    // Window: while the view moves, frames slower than this draw at a lower resolution, without
    // MSAA and with a proportionally smaller triangle budget (0: always at full quality).
    double frameTimeTargetMs = kDefaultFrameTimeTargetMs;
    bool raycast = true;                           // false: --tessellate
    bool raycastCostly = false;                    // --exact-csg
    bool skeletons = false;                        // --skeletons: the skeleton overlay (the K key)
    bool gpuSkinning = true;                       // false: --cpu-skinning
    bool offline = false;                          // window: start in the offline (Embree) view
    std::optional<std::filesystem::path> shaderDir;
    std::vector<std::filesystem::path> pluginPaths;
    std::optional<std::filesystem::path> cache;    // baked simulation states (render --bake)
    bool strictImport = false;                     // import warnings are errors (as render)
    bool quiet = false;
    bool help = false;
};

// argv[0] is skipped. Throws UsageError for unknown flags, malformed values, a missing
// scene, --headless without -o, window-only flags with --headless and the reverse.
Options parseOptions(const std::vector<std::string>& arguments);

std::string usage();

}  // namespace viewer

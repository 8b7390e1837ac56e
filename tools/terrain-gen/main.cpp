// terrain-gen: writes the height field of a terrain configuration to an image, for users and
// for tests. The options are the keys of "terrain.fractal" and are checked by the same code,
// so an option is wrong exactly when the same key in a scene file would be.
//
//   terrain-gen --size 4097 --H 1.1 --d 300 --seed 3 -o heights.exr

#include <terrain/terrain_params.h>

#include <engine/document.h>
#include <engine/image.h>

#include <command_line.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

namespace {

using tools::parseNumber;
using tools::UsageError;

const char* kUsage =
    "usage: terrain-gen [options] -o FILE\n"
    "Writes the heights of a terrain.fractal configuration (docs/terrain.md).\n"
    "  -o, --output FILE     .exr: float metres (one channel Y); .png/.tif: 16-bit, heights\n"
    "                        mapped linearly from [min, max] (printed) to [0, 65535]\n"
    "  --size S              points a side, 2^n + 1 (default 65)  | --exponent n\n"
    "  --H h                 smoothness, > 0 (default 1.25)\n"
    "  --d d                 scale: deviation of the first stage in metres, >= 0 (default 15)\n"
    "  --seed k              whole number (default 1)\n"
    "  --boundary edge|wrap  border points average 3 neighbours, or the terrain tiles\n"
    "  --method diamond-square|fbm|ridged\n"
    "  --frequency f --lacunarity l --octaves k --offset o --gain g   (noise methods)\n"
    "  --sea-level h         heights below h become h\n"
    "  --base FILE --base-scale s   add an existing height map (first channel, times s)\n"
    "  --threads t           worker threads, 0 = all cores (the heights do not depend on it)\n"
    "  --quiet               print nothing on success\n";

// Option name -> scene key, and whether its value is a number.
struct KeySpec {
    const char* key;
    bool number;
};
const std::map<std::string, KeySpec> kOptions = {
    {"--size", {"size", true}},         {"--exponent", {"exponent", true}}, {"--H", {"H", true}},
    {"--d", {"d", true}},               {"--seed", {"seed", true}},         {"--boundary", {"boundary", false}},
    {"--method", {"method", false}},    {"--frequency", {"frequency", true}}, {"--lacunarity", {"lacunarity", true}},
    {"--octaves", {"octaves", true}},   {"--offset", {"offset", true}},     {"--gain", {"gain", true}},
    {"--sea-level", {"sea_level", true}}, {"--threads", {"threads", true}},
};

std::string optionForKey(const std::string& keyPath) {
    const std::string key = keyPath.substr(keyPath.find_last_of('.') + 1);
    if (key == "file") return "--base";
    if (key == "scale") return "--base-scale";
    for (const auto& [option, spec] : kOptions)
        if (key == spec.key) return option;
    return keyPath;
}

}  // namespace

int main(int argc, char** argv) {
    return tools::runCommand("terrain-gen", [&] {
        const engine::FileLoc where{"command line", 0, 0};
        engine::Value object = engine::Value::makeObject(where);
        engine::Value base = engine::Value::makeObject(where);
        std::string output;
        bool quiet = false;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "-h" || arg == "--help") {
                std::cout << kUsage;
                return 0;
            }
            if (arg == "--quiet") {
                quiet = true;
                continue;
            }
            const bool known = arg == "-o" || arg == "--output" || arg == "--base" || arg == "--base-scale" ||
                               kOptions.count(arg) != 0;
            if (!known) throw UsageError("unknown option \"" + arg + "\"");
            if (i + 1 >= argc) throw UsageError(arg + ": missing value");
            const std::string value = argv[++i];
            if (arg == "-o" || arg == "--output") {
                output = value;
            } else if (arg == "--base") {
                base.set("file", engine::Value::makeString(value, where), where);
            } else if (arg == "--base-scale") {
                base.set("scale", engine::Value::makeNumber(parseNumber(arg, value), where), where);
            } else {
                const KeySpec& spec = kOptions.at(arg);
                object.set(spec.key,
                           spec.number ? engine::Value::makeNumber(parseNumber(arg, value), where)
                                       : engine::Value::makeString(value, where),
                           where);
            }
        }
        if (output.empty()) throw UsageError("no output file (-o FILE)");
        if (!base.members().empty()) object.set("base", base, where);

        const std::filesystem::path outputPath(output);
        std::string extension = outputPath.extension().string();
        std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        const bool floatFile = extension == ".exr";
        const engine::WriteOptions writeOptions{floatFile ? engine::PixelFormat::Float : engine::PixelFormat::UInt16, false};
        engine::checkImageOutput(outputPath, writeOptions);

        terrain::HeightGrid grid;
        double seconds = 0.0;
        try {
            const engine::Properties properties(object, "terrain", std::filesystem::current_path());
            const terrain::HeightFieldConfig config = terrain::readHeightFieldConfig(properties);
            properties.checkAllUsed();
            const auto start = std::chrono::steady_clock::now();
            grid = terrain::buildHeightGrid(config, properties);
            seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        } catch (const engine::SceneError& e) {
            // Scene-file diagnostics name keys; here the user typed options.
            for (const engine::Diagnostic& d : e.diagnostics())
                std::cerr << "terrain-gen: " << optionForKey(d.keyPath) << ": " << d.message << "\n";
            return tools::kExitUsage;
        }

        const auto [lowest, highest] = std::minmax_element(grid.heights.begin(), grid.heights.end());
        const float low = *lowest, high = *highest;
        engine::Image image(grid.size, grid.size, 1);
        image.channelNames = {"Y"};
        const float range = high > low ? high - low : 1.0f;
        for (std::size_t i = 0; i < grid.heights.size(); ++i)
            image.pixels[i] = floatFile ? grid.heights[i] : (grid.heights[i] - low) / range;
        engine::writeImage(outputPath, image, writeOptions);
        if (!quiet) {
            std::cout << "wrote " << output << " (" << grid.size << "x" << grid.size << ", heights " << low << " to " << high
                      << " m, generated in " << seconds << " s)\n";
        }
        return 0;
    });
}

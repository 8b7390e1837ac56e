// anim2d: 2D animation on the command line (docs/2d-animation.md).
//
//   anim2d sprites walk.json -o frames/walk_####.png
//   anim2d morph first.png second.png --lines lines.json -o morph_##.png --frames 9
//   anim2d morph first.png second.png --lines lines.json -o morph.gif --frames 25 --fps 12

#include <anim2d/frame_sequence.h>
#include <anim2d/limits.h>
#include <anim2d/morph.h>
#include <anim2d/sprites.h>

#include <engine/error.h>
#include <engine/image.h>

#include <command_line.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using tools::parseNumber;
using tools::parseWhole;
using tools::UsageError;

const char* kUsage =
    "usage: anim2d sprites ANIMATION.json -o PATTERN|OUT.gif [--quiet]\n"
    "       anim2d morph FIRST SECOND --lines LINES.json -o PATTERN|OUT.gif [--frames N | --t T] [--fps F] [--a A] [--b B] [--p P] [--quiet]\n"
    "Sprite flipbooks and Beier-Neely morphs written as numbered images or one animated GIF (docs/2d-animation.md).\n"
    "PATTERN names the frames: its last run of '#' becomes the frame number (walk_####.png).\n"
    "OUT.gif: every frame in one animated GIF, written atomically.\n"
    "sprites: renders every frame of the animation file (a GIF plays at the file's fps).\n"
    "morph (two images of the same size; LINES.json holds the feature line pairs and weights):\n"
    "  --frames N   N frames from the first image (t = 0) to the second (t = 1), N >= 2 (default 9)\n"
    "  --t T        one frame at T in [0, 1] instead\n"
    "  --fps F      OUT.gif: frames per second, in (0, 100] (default 12)\n"
    "  --a, --b, --p  the line weights, overriding the file's\n"
    "  --quiet      print nothing on success\n";

// The command line after the command name: inputs, -o, and options with values.
struct Arguments {
    std::vector<std::string> inputs;
    std::string output;
    std::map<std::string, std::string> options;
    bool quiet = false;
};

Arguments parseArguments(int argc, char** argv, const std::vector<std::string>& valued, std::size_t inputCount) {
    Arguments a;
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--quiet") {
            a.quiet = true;
        } else if (arg == "-o" || arg == "--output" || (arg.rfind("-", 0) == 0 && arg.size() > 1)) {
            bool known = arg == "-o" || arg == "--output";
            for (const std::string& v : valued) known = known || v == arg;
            if (!known) throw UsageError("unknown option \"" + arg + "\"");
            if (i + 1 >= argc) throw UsageError(arg + ": missing value");
            (arg == "-o" || arg == "--output" ? a.output : a.options[arg]) = argv[++i];
        } else {
            a.inputs.push_back(arg);
        }
    }
    if (a.inputs.size() != inputCount)
        throw UsageError("expected " + std::to_string(inputCount) + " input file" + (inputCount > 1 ? "s" : "") + ", got " +
                         std::to_string(a.inputs.size()));
    if (a.output.empty()) throw UsageError("no output (-o PATTERN)");
    return a;
}

int spritesCommand(int argc, char** argv) {
    const Arguments a = parseArguments(argc, argv, {}, 1);
    const anim2d::SpriteAnimation animation = anim2d::readSpriteAnimation(a.inputs[0]);
    anim2d::writeFrames(a.output, animation.frameCount, animation.framesPerSecond, {},
                        [&](int frame) { return animation.render(frame); });
    if (!a.quiet)
        std::cout << "wrote " << animation.frameCount << " frames of " << animation.width << "x" << animation.height << " to "
                  << a.output << "\n";
    return 0;
}

int morphCommand(int argc, char** argv) {
    const Arguments a = parseArguments(argc, argv, {"--lines", "--frames", "--t", "--fps", "--a", "--b", "--p"}, 2);
    const auto option = [&](const std::string& name) -> const std::string* {
        const auto found = a.options.find(name);
        return found == a.options.end() ? nullptr : &found->second;
    };
    if (!option("--lines")) throw UsageError("no feature lines (--lines LINES.json)");
    if (option("--frames") && option("--t")) throw UsageError("give one of --frames and --t");
    const int frames = option("--frames") ? parseWhole("--frames", *option("--frames"), 2, anim2d::kMaxFrames) : option("--t") ? 1 : 9;
    const double singleT = option("--t") ? parseNumber("--t", *option("--t"), 0.0, 1.0) : 0.0;
    if (option("--fps") && !anim2d::isAnimationFile(a.output))
        throw UsageError("--fps: only an animated output (-o OUT.gif) has a frame rate");
    const double fps = option("--fps") ? parseNumber("--fps", *option("--fps"), 1e-3, engine::kMaxAnimationFps) : 12.0;

    anim2d::FeatureLineSet lines = anim2d::readFeatureLines(*option("--lines"));
    if (option("--a")) lines.weights.a = parseNumber("--a", *option("--a"), 1e-6, 1e6);
    if (option("--b")) lines.weights.b = parseNumber("--b", *option("--b"), 0.0, 16.0);
    if (option("--p")) lines.weights.p = parseNumber("--p", *option("--p"), 0.0, 4.0);
    // The values the files store are morphed and written back as they are (no colour
    // conversion), so that the ends reproduce 8-bit inputs bit for bit.
    const anim2d::Morph morph(engine::readDataImage(a.inputs[0]), engine::readDataImage(a.inputs[1]), std::move(lines));
    const engine::WriteOptions asStored{engine::PixelFormat::Auto, false};
    anim2d::writeFrames(a.output, frames, fps, asStored, [&](int frame) {
        return morph.frame(frames == 1 ? singleT : double(frame) / double(frames - 1));
    });
    if (!a.quiet) std::cout << "wrote " << frames << " frames of " << morph.width() << "x" << morph.height() << " to " << a.output << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    return tools::runCommand("anim2d", [&] {
        if (argc < 2) throw UsageError("no command (sprites or morph)");
        const std::string command = argv[1];
        if (command == "-h" || command == "--help") {
            std::cout << kUsage;
            return 0;
        }
        if (command == "sprites") return spritesCommand(argc, argv);
        if (command == "morph") return morphCommand(argc, argv);
        throw UsageError("unknown command \"" + command + "\" (sprites or morph)");
    });
}

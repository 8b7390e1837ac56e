// fic: fractal image compression on the command line (docs/fic.md).
//
//   fic encode camera.png -o camera.fic --ratio 16
//   fic decode camera.fic -o camera_2x.png --scale 2
//   fic info camera.fic

#include <fic/colour.h>
#include <fic/decoder.h>
#include <fic/encoder.h>
#include <fic/file_format.h>

#include <engine/image.h>

#include <command_line.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using tools::parseNumber;
using tools::parseWhole;
using tools::UsageError;

const char* kUsage =
    "usage: fic encode IMAGE -o FILE.fic [--ratio R | --psnr P | --tolerance T] [options]\n"
    "       fic decode FILE.fic -o IMAGE [--scale S | --width W] [--iterations N] [options]\n"
    "       fic info FILE.fic\n"
    "Fractal image compression: quadtree partitioned iterated function systems (docs/fic.md).\n"
    "encode (any image OpenImageIO reads; grey, or colour as YCbCr 4:2:0; alpha is dropped):\n"
    "  --ratio R          at most width*height*channels/R bytes (channels 1 or 3)\n"
    "  --psnr P           the smallest file whose decoded PSNR is at least P dB\n"
    "  --tolerance T      split ranges while their RMS error exceeds T grey levels (default 8)\n"
    "  --min-range N      smallest range side, 4..64, a power of two (default 4)\n"
    "  --max-range N      largest range side, min-range..64 (default 32)\n"
    "decode (any image OpenImageIO writes, 8-bit for PNG and JPEG):\n"
    "  --scale S          output size S times the encoded size, S > 0 (default 1)\n"
    "  --width W          output width W pixels; the height keeps the aspect ratio\n"
    "  --iterations N     at most N iterations (default 50)\n"
    "  --threshold T      stop when an iteration changes the image by less than T grey levels RMS (default 0.05)\n"
    "  --no-filter        leave the range edges unsmoothed\n"
    "  --quiet            print nothing on success (encode, decode)\n";

int log2OfSide(const std::string& option, const std::string& text) {
    const int side = parseWhole(option, text, 1 << fic::kMinRangeLog2, 1 << fic::kMaxRangeLog2);
    if ((side & (side - 1)) != 0) throw UsageError(option + ": " + text + " is not a power of two");
    int log2 = 0;
    while ((1 << log2) < side) ++log2;
    return log2;
}

// The command line after the command name: one input, -o, and options with values.
struct Arguments {
    std::string input, output;
    std::vector<std::pair<std::string, std::string>> options;  // in order
    bool quiet = false, noFilter = false;
};

Arguments parseArguments(int argc, char** argv, const std::vector<std::string>& valued, bool needsOutput) {
    Arguments a;
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--quiet") {
            a.quiet = true;
        } else if (arg == "--no-filter") {
            a.noFilter = true;
        } else if (arg == "-o" || arg == "--output") {
            if (i + 1 >= argc) throw UsageError(arg + ": missing value");
            a.output = argv[++i];
        } else if (arg.rfind("-", 0) == 0 && arg.size() > 1) {
            bool known = false;
            for (const std::string& v : valued) known = known || v == arg;
            if (!known) throw UsageError("unknown option \"" + arg + "\"");
            if (i + 1 >= argc) throw UsageError(arg + ": missing value");
            a.options.emplace_back(arg, argv[++i]);
        } else {
            if (!a.input.empty()) throw UsageError("more than one input file (\"" + a.input + "\", \"" + arg + "\")");
            a.input = arg;
        }
    }
    if (a.input.empty()) throw UsageError("no input file");
    if (needsOutput && a.output.empty()) throw UsageError("no output file (-o FILE)");
    return a;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int encodeCommand(int argc, char** argv) {
    const Arguments a = parseArguments(argc, argv, {"--ratio", "--psnr", "--tolerance", "--min-range", "--max-range"}, true);
    fic::EncodeOptions options;
    int targets = 0;
    for (const auto& [option, value] : a.options) {
        if (option == "--ratio" || option == "--psnr" || option == "--tolerance") {
            ++targets;
            options.target = option == "--ratio" ? fic::Target::Ratio : option == "--psnr" ? fic::Target::Psnr : fic::Target::Tolerance;
            options.value = parseNumber(option, value);
            if (options.value <= 0.0) throw UsageError(option + ": must be positive, got " + value);
        } else if (option == "--min-range") {
            options.parameters.minRangeLog2 = log2OfSide(option, value);
        } else {
            options.parameters.maxRangeLog2 = log2OfSide(option, value);
        }
    }
    if (targets > 1) throw UsageError("give one of --ratio, --psnr and --tolerance");
    if (options.parameters.minRangeLog2 > options.parameters.maxRangeLog2)
        throw UsageError("--min-range is larger than --max-range");
    if (std::filesystem::path(a.output).filename().empty()) throw UsageError("-o: \"" + a.output + "\" is not a file name");

    const engine::Image image = engine::readDataImage(a.input);
    const auto start = std::chrono::steady_clock::now();
    const fic::EncodeResult result = fic::encode(image, options);
    const double seconds = secondsSince(start);
    fic::writeFile(a.output, result.bytes);
    if (!a.quiet) {
        const int channels = result.encoded.colour == fic::ColourModel::Grey ? 1 : 3;
        const double raw = double(image.width) * image.height * channels;
        std::size_t ranges = 0;
        for (const fic::EncodedPlane& p : result.encoded.planes) ranges += p.transforms.size();
        std::cout << std::fixed << std::setprecision(2) << "wrote " << a.output << ": " << result.bytes.size() << " bytes, ratio "
                  << raw / double(result.bytes.size()) << ":1, " << 8.0 * double(result.bytes.size()) / (double(image.width) * image.height)
                  << " bits/pixel, " << ranges << " ranges, PSNR " << result.psnr << " dB (decoded in " << result.decodeIterations
                  << " iterations), encoded in " << std::setprecision(3) << seconds << " s\n";
    }
    return 0;
}

int decodeCommand(int argc, char** argv) {
    const Arguments a = parseArguments(argc, argv, {"--scale", "--width", "--iterations", "--threshold"}, true);
    fic::DecodeOptions options;
    bool sized = false;
    for (const auto& [option, value] : a.options) {
        if (option == "--scale" || option == "--width") {
            if (sized) throw UsageError("give one of --scale and --width");
            sized = true;
            if (option == "--scale") {
                options.scale = parseNumber(option, value);
                if (options.scale <= 0.0) throw UsageError("--scale: must be positive, got " + value);
            } else {
                options.width = parseWhole(option, value, 1, engine::kMaxImageSide);
            }
        } else if (option == "--iterations") {
            options.maxIterations = parseWhole(option, value, 1, 1000);
        } else {
            options.threshold = parseNumber(option, value);
            if (options.threshold < 0.0) throw UsageError("--threshold: must not be negative, got " + value);
        }
    }
    options.postFilter = !a.noFilter;
    const engine::WriteOptions writeOptions{engine::PixelFormat::Auto, false};  // the file's values are code values
    engine::checkImageOutput(a.output, writeOptions);
    const fic::EncodedImage encoded = fic::readFile(a.input);
    const auto start = std::chrono::steady_clock::now();
    const fic::DecodeResult result = fic::decode(encoded, options);
    const double seconds = secondsSince(start);
    engine::writeImage(a.output, result.image, writeOptions);
    if (!a.quiet) {
        std::cout << "wrote " << a.output << ": " << result.image.width << "x" << result.image.height << ", " << result.iterations
                  << " iterations" << (result.converged ? "" : " (not converged: the iteration limit was reached)") << ", decoded in "
                  << std::fixed << std::setprecision(3) << seconds << " s\n";
    }
    return 0;
}

int infoCommand(int argc, char** argv) {
    const Arguments a = parseArguments(argc, argv, {}, false);
    const fic::EncodedImage image = fic::readFile(a.input);
    const std::size_t bytes = std::filesystem::file_size(a.input);
    const fic::CodingParameters& p = image.parameters;
    std::cout << a.input << ": fractal image (.fic version " << fic::kFormatVersion << ")\n"
              << "  size        " << image.width << "x" << image.height << "\n"
              << "  colour      " << (image.colour == fic::ColourModel::Grey ? "grey" : "YCbCr 4:2:0") << "\n"
              << "  ranges      " << (1 << p.minRangeLog2) << " to " << (1 << p.maxRangeLog2) << " pixels, domain step shift "
              << p.domainStepShift << ", brightness step " << p.offsetStep << "\n";
    const char* names[] = {"Y", "Cb", "Cr"};
    for (std::size_t i = 0; i < image.planes.size(); ++i) {
        const fic::EncodedPlane& plane = image.planes[i];
        std::size_t flat = 0;
        for (const fic::Transform& t : plane.transforms) flat += t.scaleIndex == 0 ? 1 : 0;
        std::cout << "  plane " << (image.colour == fic::ColourModel::Grey ? "grey" : names[i]) << "  " << plane.width << "x" << plane.height
                  << ", " << plane.transforms.size() << " ranges (" << flat << " flat)\n";
    }
    const int channels = image.colour == fic::ColourModel::Grey ? 1 : 3;
    std::cout << std::fixed << std::setprecision(2) << "  bytes       " << bytes << " (" << 8.0 * double(bytes) / (double(image.width) * image.height)
              << " bits/pixel, ratio " << double(image.width) * image.height * channels / double(bytes) << ":1)\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    return tools::runCommand("fic", [&] {
        if (argc < 2) throw UsageError("no command (encode, decode or info)");
        const std::string command = argv[1];
        if (command == "-h" || command == "--help") {
            std::cout << kUsage;
            return 0;
        }
        if (command == "encode") return encodeCommand(argc, argv);
        if (command == "decode") return decodeCommand(argc, argv);
        if (command == "info") return infoCommand(argc, argv);
        throw UsageError("unknown command \"" + command + "\" (encode, decode or info)");
    });
}

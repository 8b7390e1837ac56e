// fic_bench: rate-distortion of the fractal coder against baseline JPEG (libjpeg-turbo
// through OpenImageIO) at the same file size, with encode and decode times, for every PNG
// in a folder (docs/fic.md, docs/benchmarks.md).
//
//   fic_bench [--images DIR] [--ratios 8,16,32,64] [--repeats N]
//             [--shift S] [--offset-step O] [--max-range LOG2] [--candidates K] [--leaves L]
//
// PSNR is 10 log10(255^2 / MSE) on 8-bit grey levels. For each image and ratio the fractal
// file is the largest within width * height / ratio bytes; JPEG gets the highest quality
// whose file is no larger than the fractal file. Times are CPU seconds of the calling thread
// (one core), the best of --repeats runs.

#include <fic/colour.h>
#include <fic/decoder.h>
#include <fic/encoder.h>
#include <fic/file_format.h>

#include <engine/image.h>

#include <OpenImageIO/imageio.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

double threadSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

template <typename F>
double bestTime(int repeats, F run) {
    double best = 1e30;
    for (int i = 0; i < repeats; ++i) {
        const double start = threadSeconds();
        run();
        best = std::min(best, threadSeconds() - start);
    }
    return best;
}

double psnrOf(const engine::Image& original, const engine::Image& decoded) {
    const std::vector<fic::Plane> a = fic::channelPlanes(original), b = fic::channelPlanes(decoded);
    double mse = 0.0;
    for (std::size_t c = 0; c < a.size(); ++c) mse += fic::meanSquaredError(a[c], b[c]);
    return fic::psnrFromMse(mse / double(a.size()));
}

struct JpegResult {
    int quality = 0;
    std::uintmax_t bytes = 0;
    double psnr = 0.0;
};

// Baseline JPEG of `image` (grey) at quality q, written and read back through OIIO.
JpegResult jpegAt(const engine::Image& image, int quality, const std::filesystem::path& file) {
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    spec.attribute("Compression", "jpeg:" + std::to_string(quality));
    auto out = OIIO::ImageOutput::create(file.string());
    if (!out || !out->open(file.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()) || !out->close())
        throw std::runtime_error("cannot write " + file.string());
    JpegResult r;
    r.quality = quality;
    r.bytes = std::filesystem::file_size(file);
    r.psnr = psnrOf(image, engine::readDataImage(file));
    return r;
}

// The highest quality whose file is at most `budget` bytes (quality 1 if none is).
JpegResult jpegWithin(const engine::Image& image, std::uintmax_t budget, const std::filesystem::path& file) {
    int low = 1, high = 100;
    JpegResult best = jpegAt(image, 1, file);
    while (low < high) {
        const int middle = (low + high + 1) / 2;
        const JpegResult r = jpegAt(image, middle, file);
        if (r.bytes <= budget) {
            best = r;
            low = middle;
        } else {
            high = middle - 1;
        }
    }
    return best;
}

std::vector<double> parseList(const std::string& text) {
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) values.push_back(std::stod(item));
    return values;
}

}  // namespace

int main(int argc, char** argv) {
    std::filesystem::path folder = FIC_TEST_IMAGES;
    std::vector<double> ratios = {8, 16, 32, 64};
    int repeats = 1;
    fic::EncodeOptions options;  // the coder's defaults unless changed here
    options.target = fic::Target::Ratio;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string arg = argv[i];
        if (arg == "--images") folder = argv[i + 1];
        else if (arg == "--ratios") ratios = parseList(argv[i + 1]);
        else if (arg == "--repeats") repeats = std::max(1, std::stoi(argv[i + 1]));
        else if (arg == "--shift") options.parameters.domainStepShift = std::stoi(argv[i + 1]);
        else if (arg == "--offset-step") options.parameters.offsetStep = std::stoi(argv[i + 1]);
        else if (arg == "--max-range") options.parameters.maxRangeLog2 = std::stoi(argv[i + 1]);
        else if (arg == "--candidates") options.candidates = std::stoi(argv[i + 1]);
        else if (arg == "--leaves") options.maxLeaves = std::stoi(argv[i + 1]);
        else {
            std::cerr << "usage: fic_bench [--images DIR] [--ratios 8,16,32,64] [--repeats N]\n"
                         "                 [--shift S] [--offset-step O] [--max-range LOG2] [--candidates K] [--leaves L]\n";
            return 2;
        }
    }
    std::vector<std::filesystem::path> images;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        if (entry.path().extension() == ".png") images.push_back(entry.path());
    std::sort(images.begin(), images.end());
    if (images.empty()) {
        std::cerr << "fic_bench: no .png images in " << folder << "\n";
        return 1;
    }
    const std::filesystem::path jpegFile = std::filesystem::temp_directory_path() / ("fic_bench_" + std::to_string(::getpid()) + ".jpg");

    std::printf("| image | ratio | fic bytes | bpp | fic PSNR | JPEG q | JPEG bytes | JPEG PSNR | fic - JPEG | encode s | decode s | iterations |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::filesystem::path& path : images) {
        const engine::Image image = engine::readDataImage(path);
        for (const double ratio : ratios) {
            options.value = ratio;
            fic::EncodeResult encoded;
            const double encodeSeconds = bestTime(repeats, [&] { encoded = fic::encode(image, options); });
            const fic::EncodedImage parsed = fic::parse(encoded.bytes);
            fic::DecodeResult decoded;
            const double decodeSeconds = bestTime(std::max(repeats, 3), [&] { decoded = fic::decode(parsed); });
            const double ficPsnr = psnrOf(image, decoded.image);
            const JpegResult jpeg = jpegWithin(image, encoded.bytes.size(), jpegFile);
            std::printf("| %s | %.0f:1 | %zu | %.3f | %.2f | %d | %ju | %.2f | %+.2f | %.3f | %.4f | %d |\n",
                        path.filename().string().c_str(), ratio, encoded.bytes.size(),
                        8.0 * double(encoded.bytes.size()) / (double(image.width) * image.height), ficPsnr, jpeg.quality, jpeg.bytes,
                        jpeg.psnr, ficPsnr - jpeg.psnr, encodeSeconds, decodeSeconds, decoded.iterations);
            std::fflush(stdout);
        }
    }
    std::filesystem::remove(jpegFile);
    return 0;
}

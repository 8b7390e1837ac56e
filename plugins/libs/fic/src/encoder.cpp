#include <fic/colour.h>
#include <fic/decoder.h>
#include <fic/encoder.h>
#include <fic/file_format.h>

#include "plane_encoder.h"

#include <engine/error.h>

#include <cmath>
#include <string>

namespace fic {

namespace {

// Lagrange multipliers searched for the Ratio and Psnr targets: squared error per bit.
constexpr double kLowestLambda = 1e-3;
constexpr double kHighestLambda = 1e7;
constexpr int kLambdaSteps = 24;

struct Candidate {
    EncodedImage encoded;
    std::vector<std::uint8_t> bytes;
};

double decodedPsnr(const EncodedImage& encoded, const std::vector<Plane>& original, int* iterations = nullptr) {
    const DecodeResult decoded = decode(encoded);
    if (iterations) *iterations = decoded.iterations;
    const std::vector<Plane> planes = channelPlanes(decoded.image);
    double mse = 0.0;
    for (std::size_t c = 0; c < planes.size(); ++c) mse += meanSquaredError(original[c], planes[c]);
    return psnrFromMse(mse / double(planes.size()));
}

void checkOptions(const engine::Image& image, const EncodeOptions& options) {
    engine::checkImageSize(image.width, image.height);
    if (!(options.value > 0.0) || !std::isfinite(options.value))
        throw engine::Error("fic: the encoding target " + std::to_string(options.value) + " must be a positive number");
    const CodingParameters& p = options.parameters;
    if (p.minRangeLog2 < kMinRangeLog2 || p.maxRangeLog2 > kMaxRangeLog2 || p.minRangeLog2 > p.maxRangeLog2)
        throw engine::Error("fic: range sizes must lie in 2^" + std::to_string(kMinRangeLog2) + "..2^" + std::to_string(kMaxRangeLog2));
    if (p.domainStepShift < 0 || p.domainStepShift > 3) throw engine::Error("fic: the domain step shift must lie in 0..3");
    if (p.offsetStep < 1 || p.offsetStep > 16) throw engine::Error("fic: the brightness step must lie in 1..16");
    if (options.candidates < 1 || options.candidates > 16 || options.maxLeaves < 1)
        throw engine::Error("fic: the search needs 1..16 candidates and at least one leaf");
}

}  // namespace

EncodeResult encode(const engine::Image& image, const EncodeOptions& options) {
    checkOptions(image, options);
    EncodedImage shape;
    shape.width = image.width;
    shape.height = image.height;
    shape.colour = colourModelFor(image);
    shape.parameters = options.parameters;

    std::vector<PlaneEncoder> searches;
    for (const Plane& plane : toPlanes(image)) searches.emplace_back(plane, options);
    const auto partition = [&](auto choose) {
        Candidate c;
        c.encoded = shape;
        for (const PlaneEncoder& s : searches) c.encoded.planes.push_back(choose(s));
        c.bytes = serialize(c.encoded);
        return c;
    };
    const auto byCost = [&](double lambda) { return partition([&](const PlaneEncoder& s) { return s.partitionByCost(lambda); }); };
    const std::vector<Plane> original = channelPlanes(image);

    Candidate chosen;
    if (options.target == Target::Tolerance) {
        chosen = partition([&](const PlaneEncoder& s) { return s.partitionByTolerance(options.value); });
    } else {
        // Bisect log(lambda) between an end that meets the target and one that does not:
        // files shrink and errors grow with lambda, so a ratio is met at large lambdas and a
        // PSNR at small ones. If even the `good` end misses, it is the closest there is.
        const double channels = shape.colour == ColourModel::Grey ? 1.0 : 3.0;
        const double byteBudget = double(image.width) * image.height * channels / options.value;
        const auto meets = [&](const Candidate& c) {
            return options.target == Target::Ratio ? double(c.bytes.size()) <= byteBudget
                                                   : decodedPsnr(c.encoded, original) >= options.value;
        };
        const bool byRatio = options.target == Target::Ratio;
        double good = std::log(byRatio ? kHighestLambda : kLowestLambda);
        double bad = std::log(byRatio ? kLowestLambda : kHighestLambda);
        chosen = byCost(std::exp(good));
        if (meets(chosen)) {
            if (Candidate c = byCost(std::exp(bad)); meets(c)) {
                chosen = std::move(c);
            } else {
                for (int step = 0; step < kLambdaSteps; ++step) {
                    const double middle = 0.5 * (good + bad);
                    c = byCost(std::exp(middle));
                    if (meets(c)) {
                        good = middle;
                        chosen = std::move(c);
                    } else {
                        bad = middle;
                    }
                }
            }
        }
    }
    EncodeResult result;
    result.psnr = decodedPsnr(chosen.encoded, original, &result.decodeIterations);
    result.encoded = std::move(chosen.encoded);
    result.bytes = std::move(chosen.bytes);
    return result;
}

}  // namespace fic

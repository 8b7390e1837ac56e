// The engine's path tracer against Mitsuba 3's: tests/peers/cornell.json and its translation
// cornell.xml, a diffuse box lit by an area light, with interreflections, at 32x32 pixels.
// The reference references/cornell.exr is Mitsuba's image at 4096 samples per pixel
// (converged: its noise is an eighth of the engine's at the 64 the test renders), made by
// tests/peers/make-references. Both estimate the same integral, so the engine's image may
// differ from it only by its own Monte Carlo noise. Compared in linear radiance, relative to
// the reference's mean of each channel (so that the dim blue channel counts as much as the
// red one), over the pixels that do not see the light (comparedPixels):
//   - the mean of every 8x8 block of pixels (4096 samples; catches a region that is wrong:
//     a shadow, a wall colour, a mirrored image);
//   - the mean of the whole image (catches a change of brightness too small for any block:
//     a dimmer light, missing indirect light).

#include "golden_support.h"
#include "peer_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

namespace {

using engine_test::SceneEdit;

constexpr int kBlock = 8;

// The limits, from the engine's seed-to-seed noise (MitsubaAgreement.DISABLED_MeasureEngineNoise:
// seeds 1 to 4 against seed 0). Two engine renders differ by twice the variance one render has
// around the converged image, so the largest difference measured between seeds is already about
// 1.4 times what noise gives against the reference; 1.25 times that again is the limit.
// Measured: the largest block difference between seeds 6.38% (against the reference: 3.7% to
// 6.2% for seeds 0 to 4), the largest image-mean difference 1.24% (against the reference:
// -0.47% to +0.76%, no bias beyond the noise).
constexpr double kBlockLimit = 0.08;
constexpr double kMeanLimit = 0.0155;

struct Difference {
    double worstBlock = 0.0;  // largest |block mean difference| of a channel / the channel's image mean
    double worstMean = 0.0;   // largest |image mean difference| of a channel / the channel's image mean
    double signedMean = 0.0;  // the image mean difference of that channel, signed
    bool within() const { return worstBlock <= kBlockLimit && worstMean <= kMeanLimit; }
    std::string describe() const {
        std::ostringstream text;
        text << "worst 8x8 block differs by " << 100.0 * worstBlock << "% of its channel's mean (allowed " << 100.0 * kBlockLimit
             << "%), the image mean by " << 100.0 * signedMean << "% (allowed " << 100.0 * kMeanLimit << "%)";
        return text.str();
    }
};

// The pixels compared: all but those that see the light, and their neighbours. A pixel the
// light's edge crosses averages 17-level radiance over a random part of it: at 64 samples its
// noise is several times the whole image's mean, and would set every limit. The light's
// brightness is still checked, through everything it lights. Found from the reference: no
// lit surface exceeds 0.4 there, the light is 4 or more.
std::vector<bool> comparedPixels(const engine::Image& reference) {
    const auto seesLight = [&](int x, int y) {
        const float* p = reference.at(x, y);
        return std::max({p[0], p[1], p[2]}) > 1.0f;
    };
    std::vector<bool> compared(std::size_t(reference.width) * std::size_t(reference.height), true);
    for (int y = 0; y < reference.height; ++y)
        for (int x = 0; x < reference.width; ++x)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && ny >= 0 && nx < reference.width && ny < reference.height && seesLight(nx, ny))
                        compared[std::size_t(y) * std::size_t(reference.width) + std::size_t(x)] = false;
                }
    return compared;
}

Difference compare(const engine::Image& image, const engine::Image& reference) {
    const std::vector<bool> compared = comparedPixels(reference);
    const auto isCompared = [&](int x, int y) { return compared[std::size_t(y) * std::size_t(reference.width) + std::size_t(x)]; };
    Difference difference;
    const int blocksX = reference.width / kBlock, blocksY = reference.height / kBlock;
    for (int c = 0; c < 3; ++c) {
        double referenceSum = 0.0, differenceSum = 0.0;
        int pixels = 0;
        for (int y = 0; y < reference.height; ++y)
            for (int x = 0; x < reference.width; ++x)
                if (isCompared(x, y)) {
                    referenceSum += reference.at(x, y)[c];
                    differenceSum += double(image.at(x, y)[c]) - double(reference.at(x, y)[c]);
                    ++pixels;
                }
        const double referenceMean = referenceSum / std::max(pixels, 1);
        const double meanDifference = differenceSum / std::max(pixels, 1) / referenceMean;
        if (std::abs(meanDifference) > difference.worstMean) {
            difference.worstMean = std::abs(meanDifference);
            difference.signedMean = meanDifference;
        }
        for (int by = 0; by < blocksY; ++by)
            for (int bx = 0; bx < blocksX; ++bx) {
                double sum = 0.0;
                int blockPixels = 0;
                for (int y = by * kBlock; y < (by + 1) * kBlock; ++y)
                    for (int x = bx * kBlock; x < (bx + 1) * kBlock; ++x)
                        if (isCompared(x, y)) {
                            sum += double(image.at(x, y)[c]) - double(reference.at(x, y)[c]);
                            ++blockPixels;
                        }
                // Blocks the light's pixels take most of are left out with them.
                if (blockPixels >= kBlock * kBlock / 2)
                    difference.worstBlock = std::max(difference.worstBlock, std::abs(sum) / blockPixels / referenceMean);
            }
    }
    return difference;
}

const engine::Image& mitsubaReference() {
    static const engine::Image reference = engine::readImage(engine_test::kPeerFolder / "references" / "cornell.exr");
    return reference;
}

// The engine's image of cornell.json (with `edits`) against the reference.
Difference differenceFromPeer(const std::vector<SceneEdit>& edits = {}, const std::string& variant = "edited", std::uint64_t seed = 0) {
    const std::unique_ptr<engine::Scene> scene = engine_test::loadPeerScene("cornell", edits, variant);
    const engine::Image image = engine_test::renderGoldenFrame(*scene, seed);
    const engine::Image& reference = mitsubaReference();
    EXPECT_EQ(image.width, reference.width);
    EXPECT_EQ(image.height, reference.height);
    EXPECT_GE(reference.channels, 3);
    if (image.width != reference.width || image.height != reference.height || reference.channels < 3) return {1.0, 1.0};
    const Difference difference = compare(image, reference);
    std::cout << "cornell" << (edits.empty() ? "" : " (" + variant + ")") << ": " << difference.describe() << "\n";
    return difference;
}

TEST(MitsubaAgreement, PathTracedImageMatchesThePeerWithinNoise) {
    const Difference difference = differenceFromPeer();
    EXPECT_TRUE(difference.within()) << difference.describe();
}

// The comparison can fail: each of these regressions of the scene exceeds the limits.
TEST(MitsubaRegressions, CatchesALightTenPercentDarker) {
    const Difference darker = differenceFromPeer({{"\"radiance\": [17, 12, 4]", "\"radiance\": [15.3, 10.8, 3.6]"}}, "darker-light");
    EXPECT_FALSE(darker.within()) << darker.describe();
}

TEST(MitsubaRegressions, CatchesMissingIndirectLight) {
    const Difference direct = differenceFromPeer({{"\"max_depth\": 5", "\"max_depth\": 2"}}, "two-bounces");
    EXPECT_FALSE(direct.within()) << direct.describe();
}

TEST(MitsubaRegressions, CatchesAWallColourChange) {
    const Difference wall = differenceFromPeer({{"[0.63, 0.065, 0.05]", "[0.57, 0.065, 0.05]"}}, "darker-red-wall");
    EXPECT_FALSE(wall.within()) << wall.describe();
}

// Prints the seed-to-seed statistics the limits above come from (about a second per seed).
TEST(MitsubaAgreement, DISABLED_MeasureEngineNoise) {
    const std::unique_ptr<engine::Scene> scene = engine_test::loadPeerScene("cornell");
    const engine::Image base = engine_test::renderGoldenFrame(*scene, 0);
    Difference worst;
    std::cout << "seed 0 against the peer: " << compare(base, mitsubaReference()).describe() << "\n";
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const engine::Image image = engine_test::renderGoldenFrame(*scene, seed);
        const Difference difference = compare(image, base);
        std::cout << "seed " << seed << " against seed 0: " << difference.describe() << "; against the peer: "
                  << compare(image, mitsubaReference()).describe() << "\n";
        worst.worstBlock = std::max(worst.worstBlock, difference.worstBlock);
        worst.worstMean = std::max(worst.worstMean, difference.worstMean);
    }
    std::cout << "largest block difference " << worst.worstBlock << ", largest image-mean difference " << worst.worstMean << "\n";
}

}  // namespace

// The engine's path tracer against Mitsuba 3's: tests/peers/cornell.json and its translation
// cornell.xml, a diffuse box lit by an area light, with interreflections. The reference
// references/cornell.exr is Mitsuba's image at 4096 samples per pixel (converged: its noise
// is an eighth of the engine's at the 64 the test renders), made by tests/peers/make-references.
// Both estimate the same integral, so the engine's image may differ from it only by its own
// Monte Carlo noise. Compared in linear radiance relative to the reference's mean of each
// channel (so that the dim blue channel counts as much as the red one):
//   - the mean of every 8x8 block of pixels (4096 samples; catches a region that is wrong:
//     a shadow, a wall colour, a mirrored image);
//   - the mean of the whole image (catches a change of brightness too small for any block:
//     a dimmer light, missing indirect light).

#include "golden_support.h"
#include "peer_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>

namespace {

using engine_test::SceneEdit;

constexpr int kBlock = 8;

// The limits, from the engine's seed-to-seed noise (MitsubaAgreement.DISABLED_MeasureEngineNoise:
// seeds 1 to 4 against seed 0). Two engine renders differ by twice the variance one render has
// around the converged image, so the largest difference measured between seeds is already about
// 1.4 times what noise gives against the reference; 1.25 times that again is the limit.
//   largest block difference between seeds: 0.0; largest image-mean difference: 0.0
constexpr double kBlockLimit = 0.0;
constexpr double kMeanLimit = 0.0;

struct Difference {
    double worstBlock = 0.0;  // largest |block mean difference| of a channel / the channel's image mean
    double worstMean = 0.0;   // largest |image mean difference| of a channel / the channel's image mean
    bool within() const { return worstBlock <= kBlockLimit && worstMean <= kMeanLimit; }
    std::string describe() const {
        std::ostringstream text;
        text << "worst 8x8 block differs by " << 100.0 * worstBlock << "% of its channel's mean (allowed " << 100.0 * kBlockLimit
             << "%), the image mean by " << 100.0 * worstMean << "% (allowed " << 100.0 * kMeanLimit << "%)";
        return text.str();
    }
};

Difference compare(const engine::Image& image, const engine::Image& reference) {
    Difference difference;
    const int blocksX = reference.width / kBlock, blocksY = reference.height / kBlock;
    for (int c = 0; c < 3; ++c) {
        const double referenceMean = engine_test::channelMean(reference, c);
        difference.worstMean = std::max(difference.worstMean, std::abs(engine_test::channelMean(image, c) - referenceMean) / referenceMean);
        for (int by = 0; by < blocksY; ++by)
            for (int bx = 0; bx < blocksX; ++bx) {
                double sum = 0.0;
                for (int y = by * kBlock; y < (by + 1) * kBlock; ++y)
                    for (int x = bx * kBlock; x < (bx + 1) * kBlock; ++x) sum += double(image.at(x, y)[c]) - double(reference.at(x, y)[c]);
                difference.worstBlock = std::max(difference.worstBlock, std::abs(sum) / (kBlock * kBlock) / referenceMean);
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
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const Difference difference = compare(engine_test::renderGoldenFrame(*scene, seed), base);
        std::cout << "seed " << seed << " against seed 0: " << difference.describe() << "\n";
        worst.worstBlock = std::max(worst.worstBlock, difference.worstBlock);
        worst.worstMean = std::max(worst.worstMean, difference.worstMean);
    }
    std::cout << "largest block difference " << worst.worstBlock << ", largest image-mean difference " << worst.worstMean << "\n";
}

}  // namespace

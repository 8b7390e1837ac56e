// Measures the golden limits of every scene by the rule of golden_limits.h and prints one
// table row per scene, to paste into golden_limits.h when a scene is added or its noise
// changes. Not part of the suite (about two minutes); run it on purpose:
//
//   build/bin/golden_tests --gtest_also_run_disabled_tests --gtest_filter='*MeasureLimits*'

#include "golden_support.h"

#include <engine/scene_loader.h>

#include <cstdio>

namespace {

constexpr int kSeeds = 4;  // seeds 1 to kSeeds against the reference's seed 0

// The 99.9th percentile of each pixel's largest channel difference, in levels.
int pixelPercentile999(const engine::Image& a, const engine::Image& b) {
    std::vector<int> differences;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            int worst = 0;
            for (int c = 0; c < std::min(a.channels, 3); ++c)
                worst = std::max(worst, std::abs(engine_test::level(a.at(x, y)[c]) - engine_test::level(b.at(x, y)[c])));
            differences.push_back(worst);
        }
    std::sort(differences.begin(), differences.end());
    return differences[differences.size() * 999 / 1000];
}

double roundUp(double value, double step) { return std::ceil(value / step) * step; }

TEST(GoldenLimits, DISABLED_MeasureLimits) {
    for (const std::string& name : engine_test::goldenScenes()) {
        const auto scene = engine::loadScene(engine_test::kGoldenSceneFolder / (name + ".json"), engine_test::fullRegistry());
        const engine::Image reference = engine::readDataImage(engine_test::kGoldenSceneFolder / "references" / (name + ".png"));
        std::vector<engine::Image> renders;
        int pixelLevels = 0;
        for (int seed = 1; seed <= kSeeds; ++seed) {
            renders.push_back(engine_test::displayImage(engine_test::renderGoldenFrame(*scene, std::uint64_t(seed)),
                                                        engine_test::testOutputFolder("golden-limits") / (name + ".png")));
            pixelLevels = std::max(pixelLevels, pixelPercentile999(renders.back(), reference));
        }
        double over = 0.0, mean = 0.0, bias = 0.0, block = 0.0;
        for (const engine::Image& render : renders) {
            const engine_test::DisplayDifference d = engine_test::compareDisplay(render, reference, pixelLevels);
            over = std::max(over, d.failingFraction());
            mean = std::max(mean, d.meanAbsolute);
            bias = std::max(bias, std::abs(d.bias));
            block = std::max(block, d.worstBlock);
        }
        std::printf("    {\"%s\", {%d, 0.002, %.2f, %.2f, %.1f, \"%d spp; seeds 1-%d: p99.9 %d, over it %.2f%%, mean %.2f, bias %.3f, block %.1f\"}},\n",
                    name.c_str(), pixelLevels, roundUp(1.05 * mean, 0.01), roundUp(1.5 * bias, 0.01), roundUp(1.25 * block, 0.1),
                    scene->settings.samplesPerPixel, kSeeds, pixelLevels, 100.0 * over, mean, bias, block);
    }
}

}  // namespace

#pragma once

// The golden limits of each scene in tests/golden/, measured from its Monte Carlo noise
// (docs/testing.md): the scene rendered with seeds 1 to 4 and compared with its reference
// (seed 0) in display space (golden_support.h), and per scene
//   pixelLevels     = the largest 99.9th percentile of the per-pixel difference,
//   failingFraction = 0.2%, twice the 0.1% of pixels noise puts over pixelLevels,
//   meanLevels      = 1.05 x the largest mean difference,
//   biasLevels      = 1.5 x the largest |mean signed difference| of a channel,
//   blockLevels     = 1.25 x the largest |mean signed difference| of a 4x4 block,
// each rounded up. The reason column keeps the measured values. A limit loosened past these
// lets one of the harness's regressions through (harness_test.cpp fails).

#include "golden_support.h"

namespace engine_test {

inline const std::map<std::string, GoldenLimits> kGoldenLimits = {
    {"animated-frame5", {84, 0.002, 13.62, 0.44, 29.5, "16 spp; seeds 1-4: p99.9 84, over it 0.09%, mean 12.97, bias 0.292, block 23.6"}},
    {"cesium-man-frame", {70, 0.002, 6.35, 0.25, 31.6, "16 spp; seeds 1-4: p99.9 70, over it 0.09%, mean 6.04, bias 0.161, block 25.2"}},
    {"cornell-path", {103, 0.002, 6.31, 0.19, 30.4, "32 spp; seeds 1-4: p99.9 103, over it 0.10%, mean 6.01, bias 0.124, block 24.3"}},
    {"cornell-whitted", {193, 0.002, 2.06, 0.14, 35.0, "32 spp; seeds 1-4: p99.9 193, over it 0.01%, mean 1.96, bias 0.088, block 28.0"}},
    {"csg-glass-lens", {47, 0.002, 2.35, 0.07, 19.6, "32 spp; seeds 1-4: p99.9 47, over it 0.09%, mean 2.23, bias 0.046, block 15.6"}},
    {"csg-machined-part", {86, 0.002, 2.73, 0.11, 34.0, "16 spp; seeds 1-4: p99.9 86, over it 0.10%, mean 2.60, bias 0.070, block 27.1"}},
    {"csg-notes", {44, 0.002, 1.57, 0.04, 13.1, "16 spp; seeds 1-4: p99.9 44, over it 0.09%, mean 1.49, bias 0.026, block 10.4"}},
    {"fox-walk-run-frame", {44, 0.002, 5.00, 0.11, 14.3, "40 spp; seeds 1-4: p99.9 44, over it 0.09%, mean 4.75, bias 0.069, block 11.4"}},
    {"materials", {131, 0.002, 5.19, 0.11, 34.6, "32 spp; seeds 1-4: p99.9 131, over it 0.09%, mean 4.94, bias 0.072, block 27.6"}},
    {"mesh-obj", {38, 0.002, 4.33, 0.14, 12.1, "16 spp; seeds 1-4: p99.9 38, over it 0.10%, mean 4.12, bias 0.091, block 9.6"}},
    {"terrain-notes", {107, 0.002, 6.64, 0.29, 37.6, "8 spp; seeds 1-4: p99.9 107, over it 0.10%, mean 6.32, bias 0.190, block 30.1"}},
    {"terrain-notes-heightfield", {107, 0.002, 6.64, 0.29, 37.6, "8 spp; seeds 1-4: p99.9 107, over it 0.10%, mean 6.32, bias 0.190, block 30.1"}},
    {"terrain-planet", {65, 0.002, 7.00, 0.32, 25.4, "32 spp; seeds 1-4: p99.9 65, over it 0.10%, mean 6.66, bias 0.207, block 20.2"}},
};

}  // namespace engine_test

// The generator against the method's statistics: the displacements of every stage have the
// deviation d_n = (1/2)^(nH/2) d, the structure function grows as lag^H, the normal sampler
// is a standard normal; and the heights are reproducible (threads, runs, a pinned checksum)
// and tile when asked to.

#include <terrain/heightfield.h>
#include <terrain/random.h>

#include <engine/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

using terrain::Boundary;
using terrain::FractalParams;
using terrain::HeightGrid;

FractalParams params(int exponent, double H, double d, std::uint64_t seed, Boundary boundary = Boundary::Edge) {
    FractalParams p;
    p.exponent = exponent;
    p.H = H;
    p.d = d;
    p.seed = seed;
    p.boundary = boundary;
    p.threads = 1;
    return p;
}

// What diamond-square added at point (x, y): its height minus the mean of the neighbours its
// stage averaged (recomputed from the finished grid, since a point never changes once set).
double displacementAt(const HeightGrid& grid, int x, int y, bool wrap) {
    const int n = grid.size - 1;
    const int stage = terrain::pointStage(grid.exponent(), x, y);
    if (stage == 0) return grid.at(x, y);
    const int half = n >> stage;
    const bool square = (x / half) % 2 == 1 && (y / half) % 2 == 1;
    double sum = 0.0;
    int count = 0;
    if (square) {
        for (const int dy : {-half, half})
            for (const int dx : {-half, half}) sum += grid.at(x + dx, y + dy), ++count;
    } else {
        const int offsets[4][2] = {{-half, 0}, {half, 0}, {0, -half}, {0, half}};
        for (const auto& o : offsets) {
            int px = x + o[0], py = y + o[1];
            if (wrap) {
                px = (px + n) % n;
                py = (py + n) % n;
            } else if (px < 0 || px > n || py < 0 || py > n) {
                continue;
            }
            sum += grid.at(px, py), ++count;
        }
    }
    return grid.at(x, y) - sum / count;
}

// Per stage: the sample standard deviation of the displacements, over all points of the stage
// in `grids`.
std::vector<double> stageDeviations(const std::vector<HeightGrid>& grids, bool wrap, std::vector<std::size_t>& counts) {
    const int exponent = grids.front().exponent();
    std::vector<double> sumSquares(std::size_t(exponent) + 1, 0.0);
    counts.assign(std::size_t(exponent) + 1, 0);
    for (const HeightGrid& grid : grids) {
        const int limit = wrap ? grid.size - 1 : grid.size;  // wrapped copies are no new samples
        for (int y = 0; y < limit; ++y) {
            for (int x = 0; x < limit; ++x) {
                const int stage = terrain::pointStage(exponent, x, y);
                if (wrap && stage == 0 && (x | y) != 0) continue;
                const double r = displacementAt(grid, x, y, wrap);
                sumSquares[std::size_t(stage)] += r * r;
                ++counts[std::size_t(stage)];
            }
        }
    }
    std::vector<double> deviations;
    for (std::size_t s = 0; s < sumSquares.size(); ++s) deviations.push_back(std::sqrt(sumSquares[s] / double(counts[s])));
    return deviations;
}

void expectStageDeviations(Boundary boundary, int exponent, int seeds) {
    const FractalParams p0 = params(exponent, 1.25, 15.0, 0, boundary);
    std::vector<HeightGrid> grids;
    for (int s = 0; s < seeds; ++s) {
        FractalParams p = p0;
        p.seed = std::uint64_t(1000 + s);
        grids.push_back(terrain::generate(p));
    }
    std::vector<std::size_t> counts;
    const std::vector<double> measured = stageDeviations(grids, boundary == Boundary::Wrap, counts);
    for (int stage = 0; stage <= exponent; ++stage) {
        const double expected = terrain::stageDeviation(p0, stage);
        EXPECT_NEAR(expected, 15.0 * std::pow(0.5, stage * 1.25 / 2.0), 1e-12 * expected);
        // The sample deviation of N normals has a relative standard error of 1 / sqrt(2N):
        // allow 4 of them (a false alarm about once in 16,000 stages).
        const double tolerance = 4.0 / std::sqrt(2.0 * double(counts[std::size_t(stage)]));
        EXPECT_NEAR(measured[std::size_t(stage)] / expected, 1.0, tolerance)
            << "stage " << stage << " (" << counts[std::size_t(stage)] << " displacements)";
    }
}

TEST(TerrainStatistics, EveryStageHasTheFormulasDeviation) {
    // Early stages have few points: pool many small grids for them, and check the late stages
    // on one large grid.
    expectStageDeviations(Boundary::Edge, 4, 400);
    expectStageDeviations(Boundary::Edge, 10, 1);
}

TEST(TerrainStatistics, WrappedStagesHaveTheFormulasDeviation) {
    expectStageDeviations(Boundary::Wrap, 4, 400);
    expectStageDeviations(Boundary::Wrap, 10, 1);
}

// Least-squares slope of log E[(h(x + lag) - h(x))^2] against log lag, lags 1, 2, 4 .. 32,
// along both axes.
double structureFunctionSlope(const HeightGrid& grid) {
    std::vector<double> logLag, logValue;
    for (int lag = 1; lag <= 32; lag *= 2) {
        double sum = 0.0;
        std::size_t count = 0;
        for (int y = 0; y < grid.size; ++y) {
            for (int x = 0; x + lag < grid.size; ++x) {
                const double dx = grid.at(x + lag, y) - grid.at(x, y);
                const double dy = grid.at(y, x + lag) - grid.at(y, x);
                sum += dx * dx + dy * dy;
                count += 2;
            }
        }
        logLag.push_back(std::log(double(lag)));
        logValue.push_back(std::log(sum / double(count)));
    }
    const double n = double(logLag.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < logLag.size(); ++i) mx += logLag[i] / n, my += logValue[i] / n;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < logLag.size(); ++i) {
        sxy += (logLag[i] - mx) * (logValue[i] - my);
        sxx += (logLag[i] - mx) * (logLag[i] - mx);
    }
    return sxy / sxx;
}

TEST(TerrainStatistics, StructureFunctionGrowsAsLagToTheH) {
    for (const double H : {0.5, 0.8, 1.0, 1.25, 1.6}) {
        for (const Boundary boundary : {Boundary::Edge, Boundary::Wrap}) {
            // One 1025^2 grid each: over 12 seeds the slope of such a grid varied by less than
            // +-3% around its mean, well inside the 15% allowed.
            const double slope = structureFunctionSlope(terrain::generate(params(10, H, 1.0, 77, boundary)));
            std::printf("H = %.2f (%s): structure function slope %.3f\n", H, boundary == Boundary::Wrap ? "wrap" : "edge", slope);
            EXPECT_NEAR(slope, H, 0.15 * H) << "H = " << H << (boundary == Boundary::Wrap ? " (wrap)" : " (edge)");
        }
    }
}

TEST(TerrainStatistics, NormalSamplerIsStandardNormal) {
    constexpr int kSamples = 2'000'000;
    double sum = 0, sum2 = 0, sum4 = 0;
    int beyondTail = 0, beyondOne = 0;
    for (int i = 0; i < kSamples; ++i) {
        terrain::SplitMix64 stream = terrain::pointStream(42, std::uint64_t(i));
        const double z = terrain::standardNormal(stream);
        sum += z, sum2 += z * z, sum4 += z * z * z * z;
        beyondTail += std::fabs(z) > terrain::ZigguratTables::kTailStart;
        beyondOne += std::fabs(z) > 1.0;
    }
    const double mean = sum / kSamples, variance = sum2 / kSamples - mean * mean;
    EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(double(kSamples)));
    EXPECT_NEAR(variance, 1.0, 4.0 * std::sqrt(2.0 / kSamples));
    EXPECT_NEAR(sum4 / kSamples, 3.0, 4.0 * std::sqrt(96.0 / kSamples));  // Var(z^4) = 105 - 9
    // P(|z| > 1) = 0.317311, P(|z| > R) = 5.7629e-4 (the ziggurat's tail branch).
    const auto expectFraction = [](int hits, double p) {
        EXPECT_NEAR(double(hits) / kSamples, p, 5.0 * std::sqrt(p * (1 - p) / kSamples));
    };
    expectFraction(beyondOne, 0.3173105078629141);
    expectFraction(beyondTail, 5.762892e-4);
}

TEST(TerrainDeterminism, OwnExpAndLogMatchTheLibrary) {
    for (double x = -40.0; x <= 40.0; x += 0.37) EXPECT_NEAR(terrain::deterministicExp(x), std::exp(x), 4e-16 * std::exp(x)) << x;
    for (double x = 1e-300; x < 1e300; x *= 7.3) EXPECT_NEAR(terrain::deterministicLog(x), std::log(x), 4e-16 * std::fabs(std::log(x)) + 1e-300) << x;
}

TEST(TerrainDeterminism, SameHeightsForEveryThreadCountAndRun) {
    for (const terrain::Method method : {terrain::Method::DiamondSquare, terrain::Method::Ridged}) {
        FractalParams p = params(9, 1.1, 10.0, 5);
        p.method = method;
        const HeightGrid reference = terrain::generate(p);
        for (const int threads : {1, 2, 3, 8, 0}) {
            p.threads = threads;
            const HeightGrid again = terrain::generate(p);
            ASSERT_EQ(again.heights.size(), reference.heights.size());
            EXPECT_EQ(std::memcmp(again.heights.data(), reference.heights.data(), reference.heights.size() * sizeof(float)), 0)
                << "threads = " << threads;
        }
    }
}

// The method as docs/terrain.md states it, written plainly and apart from the generator: a
// standard normal by the ziggurat with every wedge decided by deterministicExp and the tail by
// Marsaglia's method, each point's r from its own stream, every stage's square step and then
// its diamond step over the whole grid, one point at a time. The generator (row batches,
// vector loops, the multi-stage sweep, threads, the library's exp deciding wedges) must give
// these heights bit for bit.
double plainStandardNormal(terrain::SplitMix64& stream) {
    const terrain::ZigguratTables& z = terrain::kZiggurat;
    std::uint64_t bits = stream.next();
    for (;;) {
        const int layer = int(bits & 127u);
        const double u = 2.0 * terrain::uniformOpen(bits) - 1.0;
        if (std::fabs(u) < z.ratio[layer]) return u * z.x[layer];
        if (layer == 0) {
            const double R = terrain::ZigguratTables::kTailStart;
            double x = 0.0, y = 0.0;
            do {
                x = terrain::deterministicLog(terrain::uniformOpen(stream.next())) / R;
                y = terrain::deterministicLog(terrain::uniformOpen(stream.next()));
            } while (-2.0 * y < x * x);
            return u < 0.0 ? x - R : R - x;
        }
        const double x = u * z.x[layer];
        const double f0 = terrain::deterministicExp(-0.5 * (z.x[layer] * z.x[layer] - x * x));
        const double f1 = terrain::deterministicExp(-0.5 * (z.x[layer + 1] * z.x[layer + 1] - x * x));
        if (f1 + terrain::uniformOpen(stream.next()) * (f0 - f1) < 1.0) return x;
        bits = stream.next();
    }
}

HeightGrid plainDiamondSquare(const FractalParams& p) {
    HeightGrid grid(p.exponent);
    const int n = grid.size - 1;
    const bool wrap = p.boundary == Boundary::Wrap;
    const std::uint64_t base = terrain::streamBase(p.seed);
    const auto r = [&](int x, int y, int stage) {
        terrain::SplitMix64 stream = terrain::pointStreamFromBase(base, std::uint64_t(y) * std::uint64_t(grid.size) + std::uint64_t(x));
        return float(terrain::stageDeviation(p, stage) * plainStandardNormal(stream));
    };
    if (wrap) {
        grid.at(0, 0) = grid.at(n, 0) = grid.at(0, n) = grid.at(n, n) = r(0, 0, 0);
    } else {
        for (const int y : {0, n})
            for (const int x : {0, n}) grid.at(x, y) = r(x, y, 0);
    }
    for (int stage = 1; stage <= p.exponent; ++stage) {
        const int half = n >> stage, step = 2 * half;
        for (int y = half; y < n; y += step)
            for (int x = half; x < n; x += step)
                grid.at(x, y) = (grid.at(x - half, y - half) + grid.at(x + half, y - half) + grid.at(x - half, y + half) +
                                 grid.at(x + half, y + half)) * 0.25f + r(x, y, stage);
        for (int y = 0; y <= (wrap ? n - half : n); y += half) {
            for (int x = (y / half) % 2 == 0 ? half : 0; x <= (wrap ? n - half : n); x += step) {
                // Left, right, up, down: 4 inside, 3 on an edge, or wrapped around.
                float sum = 0.0f;
                int count = 0;
                const int neighbours[4][2] = {{x - half, y}, {x + half, y}, {x, y - half}, {x, y + half}};
                const bool inside = x > 0 && x < n && y > 0 && y < n;
                for (const auto& [px, py] : neighbours) {
                    if (inside || wrap) {
                        const float value = inside ? grid.at(px, py) : grid.at((px + n) % n, (py + n) % n);
                        sum = count == 0 ? value : sum + value;
                        ++count;
                    } else if (px >= 0 && px <= n && py >= 0 && py <= n) {
                        sum += grid.at(px, py), ++count;
                    }
                }
                grid.at(x, y) = (count == 4 ? sum * 0.25f : sum / float(count)) + r(x, y, stage);
            }
        }
        if (wrap) {
            for (int i = 0; i <= n; i += half) grid.at(n, i) = grid.at(0, i), grid.at(i, n) = grid.at(i, 0);
        }
    }
    return grid;
}

TEST(TerrainDeterminism, SameHeightsAsAPlainImplementation) {
    // Sizes from 3^2 to 2049^2 (the sweep's bands, and rows longer than a batch of normals),
    // both boundaries, one thread and several, rough and smooth.
    for (const Boundary boundary : {Boundary::Edge, Boundary::Wrap}) {
        for (int exponent = 1; exponent <= 11; ++exponent) {
            const FractalParams p = params(exponent, exponent % 2 ? 0.7 : 1.6, 12.0, std::uint64_t(100 + exponent), boundary);
            const HeightGrid expected = plainDiamondSquare(p);
            for (const int threads : {1, 2}) {
                if (exponent == 11 && threads == 2) continue;  // the same code as for smaller grids
                FractalParams q = p;
                q.threads = threads;
                const HeightGrid grid = terrain::generate(q);
                ASSERT_EQ(grid.heights.size(), expected.heights.size());
                std::size_t differing = 0;
                for (std::size_t i = 0; i < grid.heights.size(); ++i)
                    differing += std::memcmp(&grid.heights[i], &expected.heights[i], sizeof(float)) != 0;
                EXPECT_EQ(differing, 0u) << "exponent " << exponent << (boundary == Boundary::Wrap ? " wrap" : " edge")
                                         << ", " << threads << " threads";
            }
        }
    }
}

TEST(TerrainDeterminism, BatchedNormalsEqualOneByOne) {
    // Enough points for about 2,400 wedge cases and 115 tail ones.
    constexpr int kCount = 200'000;
    const std::uint64_t base = terrain::streamBase(9), first = 12'345, step = 3;
    std::vector<float> batch(kCount);
    terrain::pointNormals(base, first, step, kCount, 2.5, batch.data());
    int differing = 0, tail = 0;
    for (int i = 0; i < kCount; ++i) {
        terrain::SplitMix64 stream = terrain::pointStreamFromBase(base, first + std::uint64_t(i) * step);
        const float expected = float(2.5 * plainStandardNormal(stream));
        differing += std::memcmp(&expected, &batch[std::size_t(i)], sizeof(float)) != 0;
        tail += std::fabs(expected) > 2.5 * terrain::ZigguratTables::kTailStart;
    }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(tail, 50);
}

// FNV-1a over the heights' bytes.
std::uint64_t checksum(const HeightGrid& grid) {
    std::uint64_t hash = 0xCBF29CE484222325ull;
    const auto* bytes = reinterpret_cast<const unsigned char*>(grid.heights.data());
    for (std::size_t i = 0; i < grid.heights.size() * sizeof(float); ++i) hash = (hash ^ bytes[i]) * 0x100000001B3ull;
    return hash;
}

TEST(TerrainDeterminism, PinnedHeightsOfTheNotesExample) {
    // The notes' example as scenes/terrain-notes.json configures it. The same seed must give
    // these heights on every machine and compiler; a change here changes every saved scene.
    const HeightGrid grid = terrain::generate(params(6, 1.25, 15.0, 7));
    EXPECT_EQ(checksum(grid), 0x3cce9ef4bf58e46cull) << std::hex << checksum(grid);
}

TEST(TerrainTiling, WrappedTerrainTiles) {
    for (const terrain::Method method : {terrain::Method::DiamondSquare, terrain::Method::Fbm}) {
        FractalParams p = params(7, 1.0, 5.0, 9, Boundary::Wrap);
        p.method = method;
        const HeightGrid grid = terrain::generate(p);
        const int n = grid.size - 1;
        for (int i = 0; i <= n; ++i) {
            ASSERT_EQ(grid.at(0, i), grid.at(n, i)) << "row " << i;
            ASSERT_EQ(grid.at(i, 0), grid.at(i, n)) << "column " << i;
        }
        // Across the seam the surface is as rough as anywhere else: the step from the last
        // column to the next tile's second is an ordinary lag-2 difference.
        double seam = 0.0, inside = 0.0;
        for (int y = 0; y <= n; ++y) {
            seam += std::pow(grid.at(1, y) - grid.at(n - 1, y), 2.0);
            inside += std::pow(grid.at(n / 2 + 1, y) - grid.at(n / 2 - 1, y), 2.0);
        }
        EXPECT_LT(seam, 3.0 * inside);
        EXPECT_GT(seam, inside / 3.0);
    }
    // Without wrapping the edges are unrelated.
    const HeightGrid edge = terrain::generate(params(7, 1.0, 5.0, 9));
    EXPECT_NE(edge.at(0, 64), edge.at(128, 64));
}

TEST(TerrainErrors, GeneratorRefusesBadParameters) {
    const double nan = std::nan("");
    for (const double H : {0.0, -1.0, nan}) EXPECT_THROW(terrain::generate(params(4, H, 1.0, 1)), engine::Error) << H;
    for (const double d : {-0.5, nan, double(INFINITY)}) EXPECT_THROW(terrain::generate(params(4, 1.0, d, 1)), engine::Error) << d;
    EXPECT_THROW(terrain::generate(params(terrain::kMaxExponent + 1, 1.0, 1.0, 1)), engine::Error);
    EXPECT_THROW(terrain::generate(params(0, 1.0, 1.0, 1)), engine::Error);
}

TEST(TerrainStages, PointStageMatchesTheSubdivision) {
    EXPECT_EQ(terrain::pointStage(3, 0, 0), 0);
    EXPECT_EQ(terrain::pointStage(3, 8, 8), 0);
    EXPECT_EQ(terrain::pointStage(3, 4, 4), 1);  // centre
    EXPECT_EQ(terrain::pointStage(3, 4, 0), 1);  // edge midpoint
    EXPECT_EQ(terrain::pointStage(3, 2, 6), 2);
    EXPECT_EQ(terrain::pointStage(3, 1, 4), 3);
}

}  // namespace

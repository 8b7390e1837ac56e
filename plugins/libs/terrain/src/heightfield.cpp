#include <terrain/heightfield.h>

#include <terrain/random.h>

#include <engine/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace terrain {

int exponentForSize(long long size) {
    for (int n = 0; n <= 62; ++n) {
        const long long candidate = (1ll << n) + 1;
        if (candidate == size) return n;
        if (candidate > size) break;
    }
    return -1;
}

HeightGrid::HeightGrid(int exponent) {
    if (exponent < kMinExponent || exponent > kMaxExponent)
        throw engine::Error("grid exponent " + std::to_string(exponent) + " is outside [" +
                            std::to_string(kMinExponent) + ", " + std::to_string(kMaxExponent) + "]");
    size = sizeForExponent(exponent);
    const std::size_t count = std::size_t(size) * std::size_t(size);
    heights.reserve(count);
#ifdef MADV_HUGEPAGE
    // Large grids in 2 MB pages where the kernel allows it (transparent huge pages, "madvise"
    // mode): touching 64 MB of fresh 4 KB pages costs 16,000 page faults, which took longer
    // than generating the 4097^2 terrain. Only the advice; the pages are as before otherwise.
    constexpr std::uintptr_t kHugePage = std::uintptr_t(2) << 20;
    const auto begin = reinterpret_cast<std::uintptr_t>(heights.data());
    const std::uintptr_t alignedBegin = (begin + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t alignedEnd = (begin + count * sizeof(float)) & ~(kHugePage - 1);
    if (alignedEnd > alignedBegin) madvise(reinterpret_cast<void*>(alignedBegin), alignedEnd - alignedBegin, MADV_HUGEPAGE);
#endif
    heights.assign(count, 0.0f);
}

int HeightGrid::exponent() const { return exponentForSize(size); }

double stageDeviation(const FractalParams& params, int stage) {
    return deterministicPow(0.5, 0.5 * stage * params.H) * params.d;
}

int pointStage(int exponent, int x, int y) {
    // Stage n sets the points one of whose coordinates is an odd multiple of its half-spacing
    // 2^(exponent - n) (the other being a multiple of it), so the stage follows from the lowest
    // set bit of x | y.
    const int bits = x | y;
    if (bits == 0) return 0;
    int trailing = 0;
    while (((bits >> trailing) & 1) == 0) ++trailing;
    return std::max(0, exponent - trailing);
}

namespace {

void checkParams(const FractalParams& params) {
    if (!(params.H > 0.0) || !std::isfinite(params.H)) throw engine::Error("H must be a finite number > 0");
    if (!(params.d >= 0.0) || !std::isfinite(params.d)) throw engine::Error("d must be a finite number >= 0");
    if (params.exponent < kMinExponent || params.exponent > kMaxExponent)
        throw engine::Error("grid exponent must be in [" + std::to_string(kMinExponent) + ", " +
                            std::to_string(kMaxExponent) + "]");
    if (params.threads < 0) throw engine::Error("threads must be >= 0");
}

// Runs body(rowBegin, rowEnd) over rows [0, rows) on the arena's threads. Every point draws
// from its own stream, so the split does not change any height.
template <class Body>
void forRows(tbb::task_arena& arena, int rows, const Body& body) {
    constexpr int kRowsPerTask = 8;
    if (rows <= kRowsPerTask || arena.max_concurrency() == 1) {
        body(0, rows);
        return;
    }
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, rows, kRowsPerTask),
                          [&](const tbb::blocked_range<int>& range) { body(range.begin(), range.end()); });
    });
}

// r for one point; `base` is streamBase(seed).
float displacement(std::uint64_t base, std::size_t index, double deviation) {
    SplitMix64 stream = pointStreamFromBase(base, index);
    return float(deviation * standardNormal(stream));
}

// The mean-plus-displacement loops over a row's points, also compiled for x86-64-v4 (see
// pointNormals in random.cpp: the same bits either way). The points written are never the
// ones read (they are a stage's new points, the neighbours older ones or the other kind), so
// the pointers may be restrict even where two of them are the same row.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TERRAIN_ROW_CLONES __attribute__((target_clones("arch=x86-64-v4", "default")))
#else
#define TERRAIN_ROW_CLONES
#endif

// Square step of `count` centres x = half, half + 2 half, ...: the mean of the 4 corners (rows
// above and below, half to either side) plus r[k]. kHalf > 0 fixes the spacing at compile
// time, so that the strided loads become vector shuffles for the finest stages, which hold
// most of the points; kHalf = 0 takes it from `half`. Inlined into squareMeans, and so compiled
// for each of its versions.
template <int kHalf>
[[gnu::always_inline]] inline void squareMeansLoop(const float* __restrict above, const float* __restrict below,
                                                   float* __restrict centre, int half, int count,
                                                   const float* __restrict r) {
    if constexpr (kHalf > 0) half = kHalf;
    const int step = 2 * half;
    for (int k = 0; k < count; ++k) {
        const int x = half + k * step;
        const float mean = (above[x - half] + above[x + half] + below[x - half] + below[x + half]) * 0.25f;
        centre[x] = mean + r[k];
    }
}

// Diamond step of `count` points x = first, first + 2 half, ... that have all 4 neighbours:
// left and right on their own row, up and down on the rows half above and below.
template <int kHalf>
[[gnu::always_inline]] inline void diamondMeansLoop(const float* __restrict row, const float* __restrict up,
                                                    const float* __restrict down, float* __restrict out, int first,
                                                    int half, int count, const float* __restrict r) {
    if constexpr (kHalf > 0) half = kHalf;
    const int step = 2 * half;
    for (int k = 0; k < count; ++k) {
        const int x = first + k * step;
        const float mean = (((row[x - half] + row[x + half]) + up[x]) + down[x]) * 0.25f;
        out[x] = mean + r[k];
    }
}

TERRAIN_ROW_CLONES
void squareMeans(const float* above, const float* below, float* centre, int half, int count, const float* r) {
    switch (half) {
        case 1: return squareMeansLoop<1>(above, below, centre, half, count, r);
        case 2: return squareMeansLoop<2>(above, below, centre, half, count, r);
        default: return squareMeansLoop<0>(above, below, centre, half, count, r);
    }
}

TERRAIN_ROW_CLONES
void diamondMeans(const float* row, const float* up, const float* down, float* out, int first, int half, int count,
                  const float* r) {
    switch (half) {
        case 1: return diamondMeansLoop<1>(row, up, down, out, first, half, count, r);
        case 2: return diamondMeansLoop<2>(row, up, down, out, first, half, count, r);
        default: return diamondMeansLoop<0>(row, up, down, out, first, half, count, r);
    }
}

// One stage of diamond-square on a grid: which points it sets and how. Every point draws r
// from its own stream (keyed by its index), so rows may be done in any order that has their
// neighbours ready, and each row's points are done together.
struct DiamondSquareStage {
    float* h;
    int n;  // size - 1
    std::size_t size;
    int half;  // n >> stage
    int step;  // 2 * half
    double deviation;
    std::uint64_t base;  // streamBase(seed)
    bool wrap;

    std::size_t index(int x, int y) const { return std::size_t(y) * size + std::size_t(x); }
    float* row(int y) const { return h + index(0, y); }
    int squareRows() const { return n / step; }                     // y = half + i * step
    int diamondRows() const { return wrap ? n / half : n / half + 1; }  // y = i * half

    // `scratch` holds n / 2 + 1 floats.
    void squareRow(int y, float* scratch) const {
        const int count = n / step;
        pointNormals(base, index(half, y), std::uint64_t(step), count, deviation, scratch);
        squareMeans(row(y - half), row(y + half), row(y), half, count, scratch);
    }

    // Rows that are multiples of step have points at x = half, half + step, ...; the others at
    // x = 0, step, ... With wrapping, column n is left to copy column 0.
    void diamondRow(int y, float* scratch) const {
        const int first = (y / half) % 2 == 0 ? half : 0;
        const int count = ((wrap ? n - 1 : n) - first) / step + 1;
        pointNormals(base, index(first, y), std::uint64_t(step), count, deviation, scratch);
        // Points with 4 neighbours inside the grid: all of them, but those on the border.
        int inside = 0, insideEnd = 0;
        if (y > 0 && y < n) {
            inside = first == 0 ? 1 : 0;
            insideEnd = first + (count - 1) * step == n ? count - 1 : count;
        }
        if (insideEnd > inside) {
            diamondMeans(row(y), row(y - half), row(y + half), row(y), first + inside * step, half, insideEnd - inside,
                         scratch + inside);
        }
        for (int k = 0; k < count; ++k) {
            if (k >= inside && k < insideEnd) continue;
            const int x = first + k * step;
            h[index(x, y)] = borderMean(x, y) + scratch[k];
        }
    }

    // The mean of a border point's neighbours: 3 of them, or 4 wrapped around.
    float borderMean(int x, int y) const {
        float sum = 0.0f;
        int count = 0;
        if (wrap) {
            // The same order as inside the grid.
            sum = ((h[index((x - half + n) % n, y)] + h[index((x + half) % n, y)]) + h[index(x, (y - half + n) % n)]) +
                  h[index(x, (y + half) % n)];
            count = 4;
        } else {
            // Left, right, up, down in that order so that the float sum is the same for every
            // point with the same neighbours.
            if (x >= half) sum += h[index(x - half, y)], ++count;
            if (x + half <= n) sum += h[index(x + half, y)], ++count;
            if (y >= half) sum += h[index(x, y - half)], ++count;
            if (y + half <= n) sum += h[index(x, y + half)], ++count;
        }
        return count == 4 ? sum * 0.25f : sum / float(count);
    }
};

// A stage done down the grid a few rows at a time: diamond rows in order, each after the
// square rows it needs (those up to half below it).
class StageSweep {
public:
    explicit StageSweep(const DiamondSquareStage& stage) : stage_(stage) {}
    const DiamondSquareStage& stage() const { return stage_; }

    // Sets every diamond row y <= limit and the square rows up to limit + half. Needs the
    // earlier stages' points on the rows up to limit + step.
    void advance(int limit, float* scratch) {
        while (nextDiamond_ < stage_.diamondRows() && nextDiamond_ * stage_.half <= limit) {
            const int y = nextDiamond_ * stage_.half;
            while (nextSquare_ < stage_.squareRows() && stage_.half + nextSquare_ * stage_.step <= y + stage_.half) {
                stage_.squareRow(stage_.half + nextSquare_ * stage_.step, scratch);
                ++nextSquare_;
            }
            stage_.diamondRow(y, scratch);
            ++nextDiamond_;
        }
    }

private:
    DiamondSquareStage stage_;
    int nextSquare_ = 0;
    int nextDiamond_ = 0;
};

// Stages whose half-spacing is at most this go down the grid together in one sweep (below),
// so that each row is fetched from memory about once for all of them, not once per stage.
constexpr int kSweptHalf = 8;
// Rows each sweep step moves the first swept stage on by.
constexpr int kSweepRows = 16;

void diamondSquare(HeightGrid& grid, const FractalParams& params, tbb::task_arena& arena) {
    const int size = grid.size;
    const int n = size - 1;
    const int exponent = grid.exponent();
    const bool wrap = params.boundary == Boundary::Wrap;
    float* h = grid.heights.data();
    const std::uint64_t base = streamBase(params.seed);
    auto index = [size](int x, int y) { return std::size_t(y) * std::size_t(size) + std::size_t(x); };

    // Stage 0: the corners (one shared value when the terrain wraps).
    const double d0 = stageDeviation(params, 0);
    if (wrap) {
        const float corner = displacement(base, 0, d0);
        h[index(0, 0)] = h[index(n, 0)] = h[index(0, n)] = h[index(n, n)] = corner;
    } else {
        for (const int y : {0, n})
            for (const int x : {0, n}) h[index(x, y)] = displacement(base, index(x, y), d0);
    }

    const std::size_t scratchFloats = std::size_t(n / 2 + 1);
    std::vector<DiamondSquareStage> stages;
    for (int stage = 1; stage <= exponent; ++stage) {
        stages.push_back({h, n, std::size_t(size), n >> stage, 2 * (n >> stage), stageDeviation(params, stage), base, wrap});
    }

    // One thread without wrapping: the coarse stages one after the other, then the fine ones
    // (most of the points) in one sweep, each stage following the one before it a few rows
    // behind: stage s sets the rows up to Y once stage s - 1 has those up to Y + its half.
    // (Wrapped diamonds of row 0 need the last square row, so wrapping goes stage by stage.)
    if (!wrap && arena.max_concurrency() == 1) {
        std::vector<float> scratch(scratchFloats);
        std::vector<StageSweep> swept;
        for (const DiamondSquareStage& stage : stages) {
            if (stage.half > kSweptHalf) {
                StageSweep(stage).advance(n, scratch.data());
            } else {
                swept.emplace_back(stage);
            }
        }
        for (int end = kSweepRows;; end += kSweepRows) {
            const bool last = end >= n;
            int limit = std::min(end, n);
            for (StageSweep& sweep : swept) {
                sweep.advance(last ? n : limit, scratch.data());
                limit -= sweep.stage().half;
            }
            if (last) break;
        }
        return;
    }

    // Otherwise stage by stage, the rows of each step split between the threads: every square
    // row, then every diamond row. With wrapping, row n and column n then copy row 0 and
    // column 0.
    for (const DiamondSquareStage& stage : stages) {
        forRows(arena, stage.squareRows(), [&](int begin, int end) {
            std::vector<float> scratch(scratchFloats);
            for (int row = begin; row < end; ++row) stage.squareRow(stage.half + row * stage.step, scratch.data());
        });
        forRows(arena, stage.diamondRows(), [&](int begin, int end) {
            std::vector<float> scratch(scratchFloats);
            for (int row = begin; row < end; ++row) stage.diamondRow(row * stage.half, scratch.data());
        });
        if (wrap) {
            for (int y = 0; y < n; y += stage.half) h[index(n, y)] = h[index(0, y)];
            for (int x = 0; x <= n; x += stage.half) h[index(x, n)] = h[index(x, 0)];
        }
    }
}

// Gradient noise (Perlin 2002, "Improving noise") on the integer lattice with gradients chosen
// by hashing the lattice point: no permutation table, so any seed and period work. `period`
// > 0 wraps the lattice so the noise tiles with that period.
double gradientNoise(double x, double y, std::uint64_t seed, long long period) {
    static constexpr double kDiagonal = 0.70710678118654752440;
    static constexpr double kGradients[8][2] = {{1, 0},  {kDiagonal, kDiagonal},   {0, 1},  {-kDiagonal, kDiagonal},
                                                {-1, 0}, {-kDiagonal, -kDiagonal}, {0, -1}, {kDiagonal, -kDiagonal}};
    const double fx = std::floor(x), fy = std::floor(y);
    const long long ix = (long long)fx, iy = (long long)fy;
    const double tx = x - fx, ty = y - fy;
    auto corner = [&](long long cx, long long cy, double dx, double dy) {
        if (period > 0) {
            cx = ((cx % period) + period) % period;
            cy = ((cy % period) + period) % period;
        }
        const std::uint64_t key = (std::uint64_t(cx) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(cy) + 0x632BE59BD9B4E019ull);
        const double* g = kGradients[SplitMix64::mix(seed ^ key) & 7u];
        return g[0] * dx + g[1] * dy;
    };
    auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
    const double n00 = corner(ix, iy, tx, ty), n10 = corner(ix + 1, iy, tx - 1.0, ty);
    const double n01 = corner(ix, iy + 1, tx, ty - 1.0), n11 = corner(ix + 1, iy + 1, tx - 1.0, ty - 1.0);
    const double u = fade(tx), v = fade(ty);
    const double bottom = n00 + u * (n10 - n00), top = n01 + u * (n11 - n01);
    return bottom + v * (top - bottom);
}

// fBm and Musgrave's ridged multifractal ("Texturing and Modeling", 3rd ed., ch. 16). Octave i
// has lattice frequency frequency * lacunarity^i and amplitude lacunarity^(-i H / 2), so that,
// as for diamond-square, halving the scale divides the amplitude by 2^(H / 2).
void noise(HeightGrid& grid, const FractalParams& params, tbb::task_arena& arena) {
    const int n = grid.size - 1;
    int octaves = params.octaves;
    if (octaves == 0) {
        // Enough octaves for the finest to have 2 grid points per lattice cell.
        octaves = 1;
        for (double f = params.frequency; f * params.lacunarity <= n / 2.0 && octaves < 30; f *= params.lacunarity) ++octaves;
    }
    const auto count = static_cast<std::size_t>(octaves);
    std::vector<double> frequencies(count), amplitudes(count);
    std::vector<long long> periods(count, 0);
    const double ratio = deterministicPow(params.lacunarity, -0.5 * params.H);
    for (int i = 0; i < octaves; ++i) {
        frequencies[std::size_t(i)] = i == 0 ? params.frequency : frequencies[std::size_t(i) - 1] * params.lacunarity;
        amplitudes[std::size_t(i)] = i == 0 ? 1.0 : amplitudes[std::size_t(i) - 1] * ratio;
        // Tiling needs a whole number of lattice cells across the grid at every octave.
        if (params.boundary == Boundary::Wrap) periods[std::size_t(i)] = std::llround(frequencies[std::size_t(i)]);
    }
    const bool ridged = params.method == Method::Ridged;
    forRows(arena, grid.size, [&](int begin, int end) {
        for (int y = begin; y < end; ++y) {
            for (int x = 0; x < grid.size; ++x) {
                const double px = double(x) / n, py = double(y) / n;
                double sum = 0.0, weight = 1.0;
                for (int i = 0; i < octaves; ++i) {
                    const std::uint64_t octaveSeed = SplitMix64::mix(params.seed + std::uint64_t(i));
                    const double value = gradientNoise(px * frequencies[std::size_t(i)], py * frequencies[std::size_t(i)],
                                                       octaveSeed, periods[std::size_t(i)]);
                    if (!ridged) {
                        sum += amplitudes[std::size_t(i)] * value;
                        continue;
                    }
                    // Ridges where the noise crosses zero, sharpened by squaring; each octave is
                    // weighted by the previous one's signal so valleys stay smooth.
                    double signal = params.offset - std::fabs(value);
                    signal *= signal;
                    signal *= weight;
                    weight = std::clamp(signal * params.gain, 0.0, 1.0);
                    sum += amplitudes[std::size_t(i)] * signal;
                }
                grid.at(x, y) = float(params.d * sum);
            }
        }
    });
}

}  // namespace

HeightGrid generate(const FractalParams& params) {
    checkParams(params);
    HeightGrid grid(params.exponent);
    tbb::task_arena arena(params.threads == 0 ? tbb::task_arena::automatic : params.threads);
    if (params.method == Method::DiamondSquare) {
        diamondSquare(grid, params, arena);
    } else {
        noise(grid, params, arena);
    }
    return grid;
}

void addBase(HeightGrid& grid, const float* values, int width, int height, int stride, float scale) {
    const int n = grid.size - 1;
    for (int y = 0; y < grid.size; ++y) {
        const double sy = double(y) / n * (height - 1);
        const int y0 = std::min(int(sy), height - 1), y1 = std::min(y0 + 1, height - 1);
        const double ty = sy - y0;
        for (int x = 0; x < grid.size; ++x) {
            const double sx = double(x) / n * (width - 1);
            const int x0 = std::min(int(sx), width - 1), x1 = std::min(x0 + 1, width - 1);
            const double tx = sx - x0;
            auto sample = [&](int ix, int iy) { return double(values[(std::size_t(iy) * std::size_t(width) + std::size_t(ix)) * std::size_t(stride)]); };
            const double top = sample(x0, y0) + tx * (sample(x1, y0) - sample(x0, y0));
            const double bottom = sample(x0, y1) + tx * (sample(x1, y1) - sample(x0, y1));
            grid.at(x, y) += float(scale * (top + ty * (bottom - top)));
        }
    }
}

void clampToSeaLevel(HeightGrid& grid, float level) {
    for (float& h : grid.heights) h = std::max(h, level);
}

}  // namespace terrain

#include <terrain/heightfield.h>

#include <terrain/random.h>

#include <engine/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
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
    heights.assign(std::size_t(size) * std::size_t(size), 0.0f);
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

    for (int stage = 1; stage <= exponent; ++stage) {
        const int half = n >> stage;
        const int step = 2 * half;
        const double deviation = stageDeviation(params, stage);

        // Square step: the centre of each square gets the mean of its 4 corners plus r.
        const int squareRows = n / step;
        forRows(arena, squareRows, [&](int begin, int end) {
            for (int row = begin; row < end; ++row) {
                const int y = half + row * step;
                const float* above = h + index(0, y - half);
                const float* below = h + index(0, y + half);
                float* centre = h + index(0, y);
                for (int x = half; x < n; x += step) {
                    const float mean = (above[x - half] + above[x + half] + below[x - half] + below[x + half]) * 0.25f;
                    centre[x] = mean + displacement(base, index(x, y), deviation);
                }
            }
        });

        // Diamond step: each edge midpoint gets the mean of its 4 neighbours (3 on the border,
        // or the wrapped-around one) plus r. Rows alternate between starting at x = half and
        // x = 0. With wrapping, row n and column n copy row 0 and column 0.
        const int diamondRows = wrap ? n / half : n / half + 1;
        forRows(arena, diamondRows, [&](int begin, int end) {
            for (int row = begin; row < end; ++row) {
                const int y = row * half;
                const bool onSquareRow = (row % 2) == 0;  // y is a multiple of step
                const int xEnd = wrap ? n - 1 : n;
                for (int x = onSquareRow ? half : 0; x <= xEnd; x += step) {
                    float sum = 0.0f;
                    int count = 0;
                    if (x > 0 && x < n && y > 0 && y < n) {
                        // Inside: the same sum, in the same order, as the border code below.
                        sum = ((h[index(x - half, y)] + h[index(x + half, y)]) + h[index(x, y - half)]) + h[index(x, y + half)];
                        count = 4;
                    } else if (wrap) {
                        sum = ((h[index((x - half + n) % n, y)] + h[index((x + half) % n, y)]) +
                               h[index(x, (y - half + n) % n)]) + h[index(x, (y + half) % n)];
                        count = 4;
                    } else {
                        // Left, right, up, down in that order so that the float sum is the
                        // same for every point with the same neighbours.
                        if (x >= half) sum += h[index(x - half, y)], ++count;
                        if (x + half <= n) sum += h[index(x + half, y)], ++count;
                        if (y >= half) sum += h[index(x, y - half)], ++count;
                        if (y + half <= n) sum += h[index(x, y + half)], ++count;
                    }
                    const float mean = count == 4 ? sum * 0.25f : sum / float(count);
                    h[index(x, y)] = mean + displacement(base, index(x, y), deviation);
                }
            }
        });
        if (wrap) {
            for (int y = 0; y < n; y += half) h[index(n, y)] = h[index(0, y)];
            for (int x = 0; x <= n; x += half) h[index(x, n)] = h[index(x, 0)];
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

#pragma once

// Height fields: a square grid of (2^n + 1) x (2^n + 1) float heights, and the generators
// that fill it (diamond-square midpoint displacement, fBm and ridged multifractal noise).
//
// Grid point (x, y) is heights[y * size + x]; x grows along the world x axis, y along the
// world z axis, and heights are metres along +y (see docs/terrain.md).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace terrain {

// Largest grid exponent: 2^13 + 1 = 8193 points a side, 8193^2 * 4 bytes = 268 MB of heights.
// Checked before anything is allocated.
inline constexpr int kMinExponent = 1;
inline constexpr int kMaxExponent = 13;
inline constexpr int sizeForExponent(int exponent) { return (1 << exponent) + 1; }
// The exponent n with size = 2^n + 1, or -1 if size has no such form.
int exponentForSize(long long size);
// Bytes the heights of a grid of this exponent take.
inline constexpr std::size_t heightBytes(int exponent) {
    return std::size_t(sizeForExponent(exponent)) * std::size_t(sizeForExponent(exponent)) * sizeof(float);
}

struct HeightGrid {
    int size = 0;  // points a side, 2^n + 1
    std::vector<float> heights;

    HeightGrid() = default;
    explicit HeightGrid(int exponent);  // zero heights; throws engine::Error above kMaxExponent
    float at(int x, int y) const { return heights[std::size_t(y) * std::size_t(size) + std::size_t(x)]; }
    float& at(int x, int y) { return heights[std::size_t(y) * std::size_t(size) + std::size_t(x)]; }
    int exponent() const;
};

enum class Boundary {
    Edge,  // points on the border average the 3 neighbours that exist
    Wrap,  // neighbours wrap around: opposite edges are equal and the terrain tiles
};

enum class Method { DiamondSquare, Fbm, Ridged };

struct FractalParams {
    int exponent = 6;
    double H = 1.25;  // smoothness: the structure function E[(h(x + D) - h(x))^2] grows as D^H
    double d = 15.0;  // scale: standard deviation of the stage-0 values (metres)
    std::uint64_t seed = 1;
    Boundary boundary = Boundary::Edge;
    Method method = Method::DiamondSquare;
    // Noise methods: lattice cells across the grid for the first octave, the frequency ratio
    // between octaves, the number of octaves (0: as many as the grid resolves), and the ridged
    // multifractal's offset and gain (Musgrave's defaults 1 and 2).
    int frequency = 4;
    double lacunarity = 2.0;
    int octaves = 0;
    double offset = 1.0;
    double gain = 2.0;
    // Worker threads (0: every core). The heights do not depend on it.
    int threads = 0;
};

// The standard deviation of the displacements added at stage n (n = 0 for the corners):
// d_n = (1/2)^(n H / 2) d, as in the notes.
double stageDeviation(const FractalParams& params, int stage);

// Fills a grid by params.method. Throws engine::Error for parameters outside the documented
// ranges (the plugin checks them first, with scene-file locations).
HeightGrid generate(const FractalParams& params);

// Stage at which diamond-square sets point (x, y) of a grid of this exponent (0: corners).
int pointStage(int exponent, int x, int y);

// Adds a base height map, resampled bilinearly: `values` holds width x height samples, row 0
// at grid row 0, `stride` floats apart; each is multiplied by `scale`. The fractal then is
// the detail on the map's large-scale shape.
void addBase(HeightGrid& grid, const float* values, int width, int height, int stride, float scale);

// Heights below `level` become `level`: flat water.
void clampToSeaLevel(HeightGrid& grid, float level);

}  // namespace terrain

#pragma once

// The 8 symmetries of the square (the dihedral group D4), as maps from a pixel (i, j) of an
// n x n range to the pixel of the shrunk domain it takes its value from. Bit 2 transposes,
// bit 0 mirrors the column, bit 1 mirrors the row (in that order): 0 is the identity,
// 3 the half turn, 4 the transpose.

#include <vector>

namespace fic {

inline constexpr int kIsometries = 8;

struct Pixel {
    int x, y;
};

inline Pixel isometrySource(int isometry, int i, int j, int n) {
    int u = i, v = j;
    if (isometry & 4) u = j, v = i;
    if (isometry & 1) u = n - 1 - u;
    if (isometry & 2) v = n - 1 - v;
    return {u, v};
}

// For every pixel p = j * n + i of an n x n range, the offset v * stride + u of its source.
std::vector<int> isometryOffsets(int isometry, int n, int stride);

}  // namespace fic

#include "isometry.h"

#include <cstddef>

namespace fic {

std::vector<int> isometryOffsets(int isometry, int n, int stride) {
    std::vector<int> offsets(std::size_t(n) * std::size_t(n));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Pixel s = isometrySource(isometry, i, j, n);
            offsets[std::size_t(j) * std::size_t(n) + std::size_t(i)] = s.y * stride + s.x;
        }
    return offsets;
}

}  // namespace fic

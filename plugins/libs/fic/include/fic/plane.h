#pragma once

// One channel of an image as the coder sees it: grey levels in [0, 255] (8-bit code values,
// not linear light), rows top to bottom.

#include <cstddef>
#include <vector>

namespace fic {

struct Plane {
    int width = 0;
    int height = 0;
    std::vector<float> values;

    Plane() = default;
    Plane(int w, int h, float fill = 0.0f) : width(w), height(h), values(std::size_t(w) * std::size_t(h), fill) {}
    float& at(int x, int y) { return values[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    float at(int x, int y) const { return values[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// Peak signal-to-noise ratio 10 log10(255^2 / MSE) of b against a, after rounding both to
// 8-bit levels; infinity when they are equal. The planes must have the same size.
double psnr(const Plane& a, const Plane& b);
// Mean squared error in 8-bit levels after rounding, for pooling several planes.
double meanSquaredError(const Plane& a, const Plane& b);
double psnrFromMse(double mse);

}  // namespace fic

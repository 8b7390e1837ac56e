#include <fic/plane.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fic {

namespace {

double toLevel(float v) { return std::round(std::clamp(double(v), 0.0, 255.0)); }

}  // namespace

double meanSquaredError(const Plane& a, const Plane& b) {
    if (a.width != b.width || a.height != b.height) throw std::invalid_argument("fic::meanSquaredError: planes differ in size");
    double sum = 0.0;
    for (std::size_t i = 0; i < a.values.size(); ++i) {
        const double d = toLevel(a.values[i]) - toLevel(b.values[i]);
        sum += d * d;
    }
    return a.values.empty() ? 0.0 : sum / double(a.values.size());
}

double psnrFromMse(double mse) {
    return mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
}

double psnr(const Plane& a, const Plane& b) { return psnrFromMse(meanSquaredError(a, b)); }

}  // namespace fic

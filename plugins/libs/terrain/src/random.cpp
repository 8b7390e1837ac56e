#include <terrain/random.h>

#include <cmath>

namespace terrain {

namespace {

constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 split so that k * kLn2Hi is exact
constexpr double kLn2Lo = 1.90821492927058770002e-10;

}  // namespace

double deterministicExp(double x) {
    if (x > 709.0) return HUGE_VAL;
    if (x < -745.0) return 0.0;
    // x = k ln2 + r with |r| <= ln2 / 2, exp(x) = 2^k exp(r); exp(r) by its Taylor series,
    // whose 18th term is below 2^-53 for |r| <= 0.35.
    const double k = std::nearbyint(x * 1.44269504088896338700);
    const double r = (x - k * kLn2Hi) - k * kLn2Lo;
    double sum = 1.0;
    for (int n = 17; n >= 1; --n) sum = 1.0 + sum * r / n;
    return std::ldexp(sum, int(k));
}

double deterministicLog(double x) {
    if (!(x > 0.0)) return -HUGE_VAL;
    if (std::isinf(x)) return x;
    // x = m 2^e with m in [sqrt(1/2), sqrt(2)); log m = 2 atanh(s), s = (m - 1) / (m + 1),
    // |s| <= 0.1716, and the odd series of atanh converges by a factor s^2 <= 0.0295 a term.
    int e = 0;
    double m = std::frexp(x, &e);  // m in [0.5, 1), exact
    if (m < 0.70710678118654752440) {
        m *= 2.0;
        e -= 1;
    }
    const double s = (m - 1.0) / (m + 1.0);
    const double s2 = s * s;
    double series = 0.0;
    for (int n = 12; n >= 0; --n) series = 1.0 / (2 * n + 1) + s2 * series;
    return 2.0 * s * series + e * kLn2Lo + e * kLn2Hi;
}

double deterministicPow(double base, double exponent) { return deterministicExp(exponent * deterministicLog(base)); }

namespace {

// Layers of equal area V under the normal density f(x) = exp(-x^2 / 2), the base strip
// including the tail beyond R (Doornik 2005, "An improved ziggurat method to generate normal
// random samples").
ZigguratTables buildZiggurat() {
    constexpr int kLayers = ZigguratTables::kLayers;
    constexpr double kR = ZigguratTables::kTailStart;
    constexpr double kV = 9.91256303526217e-3;
    ZigguratTables tables{};
    double f = deterministicExp(-0.5 * kR * kR);
    tables.x[0] = kV / f;
    tables.x[1] = kR;
    tables.x[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
        tables.x[i] = std::sqrt(-2.0 * deterministicLog(kV / tables.x[i - 1] + f));
        f = deterministicExp(-0.5 * tables.x[i] * tables.x[i]);
    }
    for (int i = 0; i < kLayers; ++i) tables.ratio[i] = tables.x[i + 1] / tables.x[i];
    return tables;
}

// The tail beyond R, by Marsaglia's exact method.
double normalTail(SplitMix64& stream, bool negative) {
    constexpr double kR = ZigguratTables::kTailStart;
    double x = 0.0, y = 0.0;
    do {
        x = deterministicLog(uniformOpen(stream.next())) / kR;
        y = deterministicLog(uniformOpen(stream.next()));
    } while (-2.0 * y < x * x);
    return negative ? x - kR : kR - x;
}

}  // namespace

const ZigguratTables kZiggurat = buildZiggurat();

double standardNormalSlow(SplitMix64& stream, std::uint64_t bits) {
    for (;;) {
        const int layer = int(bits & 127u);
        const double u = 2.0 * uniformOpen(bits) - 1.0;
        if (std::fabs(u) < kZiggurat.ratio[layer]) return u * kZiggurat.x[layer];
        if (layer == 0) return normalTail(stream, u < 0.0);
        // The wedge between this layer's rectangle and the density curve.
        const double x = u * kZiggurat.x[layer];
        const double x0 = kZiggurat.x[layer], x1 = kZiggurat.x[layer + 1];
        const double f0 = deterministicExp(-0.5 * (x0 * x0 - x * x));
        const double f1 = deterministicExp(-0.5 * (x1 * x1 - x * x));
        if (f1 + uniformOpen(stream.next()) * (f0 - f1) < 1.0) return x;
        bits = stream.next();
    }
}

}  // namespace terrain

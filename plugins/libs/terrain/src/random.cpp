#include <terrain/random.h>

#include <algorithm>
#include <cmath>
#include <cstring>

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

// Whether a point at x of the layer between edges x0 > |x| >= x1 lies under the density:
// f1 + uniform (f0 - f1) < 1 with f0 = exp(-(x0^2 - x^2) / 2), f1 = exp(-(x1^2 - x^2) / 2),
// both exps deterministicExp's. The library's exp decides it first: both exps differ from the
// exact values by an ulp or two and f1 is below 2.1 for every layer, so the sum moves by less
// than 1e-14, and wherever it lies over 1e-9 from 1 the answer is the one deterministicExp
// gives. Only the other cases (fewer than one in 10^7) pay for deterministicExp's series.
bool insideWedge(double x, double x0, double x1, double uniform) {
    const double a0 = -0.5 * (x0 * x0 - x * x), a1 = -0.5 * (x1 * x1 - x * x);
    const double quick1 = std::exp(a1);
    const double quick = quick1 + uniform * (std::exp(a0) - quick1);
    if (std::fabs(quick - 1.0) > 1e-9) return quick < 1.0;
    const double f1 = deterministicExp(a1);
    return f1 + uniform * (deterministicExp(a0) - f1) < 1.0;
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
        if (insideWedge(x, kZiggurat.x[layer], kZiggurat.x[layer + 1], uniformOpen(stream.next()))) return x;
        bits = stream.next();
    }
}

namespace {

// The batch loop below is also compiled for x86-64-v4 (AVX-512: 64-bit multiplies, conversions
// and gathers in vector registers) and the loader picks the version the processor runs. Both
// compute the same bits: the loop has only integer operations and exactly rounded IEEE ones, in
// the same order, and -ffp-contract=off keeps the compiler from fusing any of them.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TERRAIN_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "default")))
#else
#define TERRAIN_BATCH_CLONES
#endif

// The ziggurat's fast path for the points whose first stream states are state0 + i * stateStep:
// out[i] as standardNormal() returns it when slow[i] is 0; slow[i] = 1 marks the points that
// need the wedge or the tail.
TERRAIN_BATCH_CLONES
void fastNormals(std::uint64_t state0, std::uint64_t stateStep, int count, double deviation, float* __restrict out,
                 unsigned char* __restrict slow) {
    const double* __restrict edges = kZiggurat.x;
    const double* __restrict ratios = kZiggurat.ratio;
    for (int i = 0; i < count; ++i) {
        const std::uint64_t bits = SplitMix64::mix(state0 + std::uint64_t(i) * stateStep);
        const std::int64_t layer = std::int64_t(bits & 127u);
        const double u = 2.0 * uniformOpen(bits) - 1.0;
        out[i] = float(deviation * (u * edges[layer]));
        // Bitwise, not &&: no branch in the loop.
        slow[i] = static_cast<unsigned char>(!(u < ratios[layer]) | !(u > -ratios[layer]));
    }
}

}  // namespace

void pointNormals(std::uint64_t base, std::uint64_t firstKey, std::uint64_t keyStep, int count, double deviation,
                  float* out) {
    constexpr int kBatch = 256;  // a multiple of 8: the flags are scanned a word at a time
    alignas(8) unsigned char slow[kBatch];
    const std::uint64_t stateStep = keyStep * kPointKeyMultiplier;
    for (int begin = 0; begin < count; begin += kBatch) {
        const int batch = std::min(kBatch, count - begin);
        // The state of point i's stream after its first next().
        const std::uint64_t state0 =
            base + (firstKey + std::uint64_t(begin) * keyStep) * kPointKeyMultiplier + SplitMix64::kIncrement;
        fastNormals(state0, stateStep, batch, deviation, out + begin, slow);
        std::fill(slow + batch, slow + kBatch, static_cast<unsigned char>(0));
        for (int word = 0; word < batch; word += 8) {
            std::uint64_t flags = 0;
            std::memcpy(&flags, slow + word, sizeof flags);
            if (flags == 0) continue;
            for (int i = word; i < word + 8; ++i) {
                if (!slow[i]) continue;
                const std::uint64_t state = state0 + std::uint64_t(i) * stateStep;
                SplitMix64 stream(state);  // continues after the word the fast path used
                out[begin + i] = float(deviation * standardNormalSlow(stream, SplitMix64::mix(state)));
            }
        }
    }
}

}  // namespace terrain

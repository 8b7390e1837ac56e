#pragma once

// Reproducible random numbers for terrain generation.
//
// The same seed must give the same heights on every machine, compiler and thread count, so
// nothing here uses <random>'s distributions (whose output is implementation-defined) or the
// C library's exp/log (which may differ in the last bit between libm versions). Everything
// is built from integer arithmetic and IEEE-754 +, -, *, / and sqrt, which are exactly
// rounded everywhere; the plugin is compiled with -ffp-contract=off so that no compiler
// fuses a multiply and an add into an FMA behind our back.
//
// Each grid point draws its numbers from its own stream, keyed by (seed, point index):
// the result does not depend on the order in which points are computed.

#include <cstdint>

namespace terrain {

// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
// OOPSLA 2014): a 64-bit counter passed through a strong bit mixer.
class SplitMix64 {
public:
    static constexpr std::uint64_t kIncrement = 0x9E3779B97F4A7C15ull;  // the golden ratio, 2^64 / phi

    explicit SplitMix64(std::uint64_t state) : state_(state) {}
    std::uint64_t next() {
        state_ += kIncrement;
        return mix(state_);
    }
    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }

private:
    std::uint64_t state_;
};

// The stream of one grid point: distinct (seed, key) pairs give unrelated streams. The
// seed's part can be computed once per grid with streamBase().
inline constexpr std::uint64_t kPointKeyMultiplier = 0xD1B54A32D192ED03ull;
inline std::uint64_t streamBase(std::uint64_t seed) { return SplitMix64::mix(seed ^ 0x5851F42D4C957F2Dull); }
inline SplitMix64 pointStreamFromBase(std::uint64_t base, std::uint64_t key) {
    return SplitMix64(base + key * kPointKeyMultiplier);
}
inline SplitMix64 pointStream(std::uint64_t seed, std::uint64_t key) { return pointStreamFromBase(streamBase(seed), key); }

// A double uniform in the open interval (0, 1) from the top 53 bits of a word.
inline double uniformOpen(std::uint64_t bits) { return (double(bits >> 11) + 0.5) * 0x1.0p-53; }

// exp and log from IEEE basic operations only (see the file comment). Accurate to a few
// units in the last place of a double, which is all the normal sampler needs.
double deterministicExp(double x);
double deterministicLog(double x);  // x > 0
// base^exponent for base > 0.
double deterministicPow(double base, double exponent);

// The ziggurat's layers: x[i] are the layer edges (x[1] = R, the tail start; x[128] = 0),
// ratio[i] = x[i + 1] / x[i]. Built once at load time by random.cpp.
struct ZigguratTables {
    static constexpr int kLayers = 128;
    static constexpr double kTailStart = 3.442619855899;  // R
    double x[kLayers + 1];
    double ratio[kLayers];
};
extern const ZigguratTables kZiggurat;

// The rare wedge and tail cases of standardNormal().
double standardNormalSlow(SplitMix64& stream, std::uint64_t bits);

// A standard normal variate (mean 0, standard deviation 1) by the ziggurat method
// (Marsaglia and Tsang 2000, in Doornik's 2005 formulation with 128 layers and a uniform that
// carries its own sign). About 97.2% of calls use one 64-bit word, one table lookup and one
// multiplication; the rest fall back to the exact wedge and tail tests.
inline double standardNormal(SplitMix64& stream) {
    const std::uint64_t bits = stream.next();
    const int layer = int(bits & 127u);
    const double u = 2.0 * uniformOpen(bits) - 1.0;  // uses bits 11..63, disjoint from the layer
    if (u < kZiggurat.ratio[layer] && u > -kZiggurat.ratio[layer]) return u * kZiggurat.x[layer];
    return standardNormalSlow(stream, bits);
}

// The displacements of `count` grid points at once: out[i] = float(deviation * standardNormal(
// pointStreamFromBase(base, firstKey + i * keyStep))), bit for bit, for a row of points
// keyStep apart. The fast path of the ziggurat runs over the whole batch in a loop without
// branches, which compilers vectorise (on x86-64 it is also compiled for AVX-512 and chosen at
// run time; integer and IEEE arithmetic give the same bits either way); the few points that
// need the wedge or the tail are redone one by one. `out` holds at least count floats.
void pointNormals(std::uint64_t base, std::uint64_t firstKey, std::uint64_t keyStep, int count, double deviation,
                  float* out);

}  // namespace terrain

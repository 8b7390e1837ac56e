#pragma once

// A partitioned iterated function system (PIFS): what a .fic file holds.
//
// A plane is cut by a quadtree into square ranges of 2^k pixels (minRangeLog2 <= k <=
// maxRangeLog2). Each range R is the image of a domain D twice its size under one map
//     R(x, y) = s * (shrink(D))(isometry(x, y)) + o,
// where shrink averages 2x2 pixels, the isometry is one of the 8 symmetries of the square,
// s is the contrast and o the brightness. |s| <= kMaxScaleIndex / kScaleSteps < 1, so the
// map of the whole plane is a contraction in the sup norm and has one fixed point, which the
// decoder reaches from any start image.
//
// The plane is coded padded to whole top-level blocks (edge pixels repeated); domains lie
// on a lattice inside the padded plane whose step depends on the range size (domainLattice).

#include <cstdint>
#include <vector>

namespace fic {

// Contrast s = scaleIndex / kScaleSteps, |scaleIndex| <= kMaxScaleIndex.
inline constexpr int kScaleSteps = 16;
inline constexpr int kMaxScaleIndex = 15;
// Brightness: o + kOffsetPivot * s (the value a mid-grey domain maps to) is quantised with
// step offsetStep over [kOffsetLow, kOffsetHigh).
inline constexpr double kOffsetPivot = 128.0;
inline constexpr int kOffsetLow = -128;
inline constexpr int kOffsetHigh = 384;
// Each range size has at most this many domains; larger planes get a coarser lattice.
inline constexpr int kMaxDomainsPerSize = 1 << 16;
// Range sizes 2^kMinRangeLog2 .. 2^kMaxRangeLog2 may be chosen.
inline constexpr int kMinRangeLog2 = 2;
inline constexpr int kMaxRangeLog2 = 6;

// How a plane was cut and coded; stored in the file header.
struct CodingParameters {
    int minRangeLog2 = 2;     // smallest range: 4x4
    int maxRangeLog2 = 5;     // largest range: 32x32
    int domainStepShift = 0;  // domain lattice step = range size >> shift (at least 2)
    int offsetStep = 4;       // brightness quantisation step in grey levels
};

// One range's map.
struct Transform {
    int x = 0, y = 0;        // range position in the padded plane, pixels
    int sizeLog2 = 2;        // range side = 1 << sizeLog2
    int domainX = 0, domainY = 0;  // domain's top-left, pixels; side 2 << sizeLog2
    int isometry = 0;        // 0..7, see isometry.h
    int scaleIndex = 0;      // s = scaleIndex / kScaleSteps (0: no domain, the range is flat)
    int offsetIndex = 0;     // see offset()

    double scale() const { return double(scaleIndex) / kScaleSteps; }
    double offset(int offsetStep) const { return kOffsetLow + double(offsetIndex) * offsetStep - kOffsetPivot * scale(); }
};

struct EncodedPlane {
    int width = 0, height = 0;  // of the plane, before padding
    std::vector<Transform> transforms;  // in quadtree order (top blocks in raster order, depth first)
};

enum class ColourModel : std::uint8_t {
    Grey = 0,      // one plane
    YCbCr420 = 1,  // Y at full size, Cb and Cr at half size (JPEG's full-range BT.601)
};

struct EncodedImage {
    int width = 0, height = 0;
    ColourModel colour = ColourModel::Grey;
    CodingParameters parameters;
    std::vector<EncodedPlane> planes;
};

// The padded plane side: `side` rounded up to whole blocks of 2^maxRangeLog2.
int paddedSide(int side, const CodingParameters& parameters);

// The domains of one range size: positions x = i * step, y = j * step (i < countX, j < countY)
// of 2B x 2B blocks inside the padded plane. Both encoder and decoder derive it from the
// plane size and parameters, so it is not stored.
struct DomainLattice {
    int step = 0;
    int countX = 0, countY = 0;
    int count() const { return countX * countY; }
};
DomainLattice domainLattice(int paddedWidth, int paddedHeight, int rangeLog2, const CodingParameters& parameters);

// Number of brightness symbols for a step.
int offsetSymbols(int offsetStep);

}  // namespace fic

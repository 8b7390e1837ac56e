#pragma once

// The search half of the encoder for one plane: the best map for every block of every
// range size, found once, from which partitions for any tolerance or rate are then cut.

#include <fic/encoder.h>
#include <fic/ifs.h>
#include <fic/plane.h>

#include <cstdint>
#include <vector>

namespace fic {

class PlaneEncoder {
public:
    PlaneEncoder(const Plane& plane, const EncodeOptions& options);

    // Fisher's rule: split while the RMS collage error exceeds `tolerance`.
    EncodedPlane partitionByTolerance(double tolerance) const;
    // The partition minimising collage squared error + lambda * estimated bits.
    EncodedPlane partitionByCost(double lambda) const;

private:
    struct Fit {
        std::uint32_t domain = 0;
        std::uint8_t isometry = 0;
        std::int8_t scaleIndex = 0;  // 0: flat, o only
        std::int16_t offsetIndex = 0;
        float error = 0.0f;  // sum of squared differences over the range, quantised s and o
    };
    // A range's two choices: the flat fit costs few bits, the best map fewer errors.
    struct RangeFits {
        Fit flat, mapped;  // mapped.error is infinite if no domain was found
        const Fit& leastError() const { return mapped.error < flat.error ? mapped : flat; }
    };
    struct Level {
        int rangeLog2 = 0;
        int rangesX = 0, rangesY = 0;
        DomainLattice lattice;
        std::vector<RangeFits> fits;  // ranges in raster order
    };

    void searchLevel(Level& level, const EncodeOptions& options);
    const RangeFits& fits(int levelIndex, int x, int y) const;
    double leafBits(int levelIndex, const Fit& f) const;
    void splitByTolerance(int levelIndex, int x, int y, double tolerance, EncodedPlane& out) const;
    double splitByCost(int levelIndex, int x, int y, double lambda, EncodedPlane& out) const;
    void appendLeaf(int levelIndex, int x, int y, const Fit& f, EncodedPlane& out) const;
    template <typename EachBlock>
    EncodedPlane forEachTopBlock(EachBlock each) const;

    int width_, height_;
    CodingParameters parameters_;
    Plane padded_;
    Plane half_;  // padded_ shrunk by 2x2 averaging: the domains at range size
    std::vector<Level> levels_;  // smallest range size first
};

}  // namespace fic

#include <fic/ifs.h>

#include <algorithm>

namespace fic {

int paddedSide(int side, const CodingParameters& parameters) {
    const int block = 1 << parameters.maxRangeLog2;
    return (side + block - 1) / block * block;
}

DomainLattice domainLattice(int paddedWidth, int paddedHeight, int rangeLog2, const CodingParameters& parameters) {
    const int domainSide = 2 << rangeLog2;
    DomainLattice lattice;
    // Even steps keep every domain on whole pixels of the half-size image.
    lattice.step = std::max(2, (1 << rangeLog2) >> parameters.domainStepShift);
    if (paddedWidth < domainSide || paddedHeight < domainSide) return lattice;
    for (;;) {
        lattice.countX = (paddedWidth - domainSide) / lattice.step + 1;
        lattice.countY = (paddedHeight - domainSide) / lattice.step + 1;
        if (lattice.count() <= kMaxDomainsPerSize) return lattice;
        lattice.step *= 2;
    }
}

int offsetSymbols(int offsetStep) { return (kOffsetHigh - kOffsetLow + offsetStep - 1) / offsetStep; }

}  // namespace fic

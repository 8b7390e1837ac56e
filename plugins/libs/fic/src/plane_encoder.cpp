#include "plane_encoder.h"

#include "feature_tree.h"
#include "isometry.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace fic {

namespace {

// Blocks whose 4x4 cell means vary less than this (RMS over the cells, grey levels) are
// coded flat (s = 0) without a search, and flat domains are left out of the tree: they can
// only give s = 0 fits, which need no domain.
constexpr float kFlatCellDeviation = 0.5f;

Plane padToBlocks(const Plane& plane, const CodingParameters& parameters) {
    Plane padded(paddedSide(plane.width, parameters), paddedSide(plane.height, parameters));
    for (int y = 0; y < padded.height; ++y)
        for (int x = 0; x < padded.width; ++x)
            padded.at(x, y) = plane.at(std::min(x, plane.width - 1), std::min(y, plane.height - 1));
    return padded;
}

Plane shrink(const Plane& plane) {
    Plane half(plane.width / 2, plane.height / 2);
    for (int y = 0; y < half.height; ++y)
        for (int x = 0; x < half.width; ++x)
            half.at(x, y) = 0.25f * (plane.at(2 * x, 2 * y) + plane.at(2 * x + 1, 2 * y) + plane.at(2 * x, 2 * y + 1) +
                                     plane.at(2 * x + 1, 2 * y + 1));
    return half;
}

int quantiseOffset(double offset, double scale, int offsetStep) {
    const long q = std::lround((offset + kOffsetPivot * scale - kOffsetLow) / offsetStep);
    return int(std::clamp(q, 0L, long(offsetSymbols(offsetStep) - 1)));
}

}  // namespace

PlaneEncoder::PlaneEncoder(const Plane& plane, const EncodeOptions& options)
    : width_(plane.width), height_(plane.height), parameters_(options.parameters) {
    padded_ = padToBlocks(plane, parameters_);
    half_ = shrink(padded_);
    for (int log2 = parameters_.minRangeLog2; log2 <= parameters_.maxRangeLog2; ++log2) {
        Level level;
        level.rangeLog2 = log2;
        level.rangesX = padded_.width >> log2;
        level.rangesY = padded_.height >> log2;
        level.lattice = domainLattice(padded_.width, padded_.height, log2, parameters_);
        searchLevel(level, options);
        levels_.push_back(std::move(level));
    }
}

void PlaneEncoder::searchLevel(Level& level, const EncodeOptions& options) {
    const int n = 1 << level.rangeLog2;
    const int area = n * n;
    const float minimumNorm = kFlatCellDeviation * float(kFeatureSide);  // RMS over 16 cells
    const DomainLattice& lattice = level.lattice;
    const int halfStride = half_.width;
    const int offsetStep = parameters_.offsetStep;

    // The domains: sums for the least-squares fit, and normalised features in all 8
    // orientations for the tree (id = domain * 8 + isometry).
    std::vector<double> domainSum(std::size_t(lattice.count())), domainSquares(std::size_t(lattice.count()));
    std::vector<FeatureTree::Point> points;
    points.reserve(std::size_t(lattice.count()) * kIsometries);
    for (int j = 0; j < lattice.countY; ++j)
        for (int i = 0; i < lattice.countX; ++i) {
            const int d = j * lattice.countX + i;
            const float* block = &half_.values[std::size_t(j * lattice.step / 2) * std::size_t(halfStride) +
                                               std::size_t(i * lattice.step / 2)];
            double sum = 0.0, squares = 0.0;
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const double v = block[y * halfStride + x];
                    sum += v;
                    squares += v * v;
                }
            domainSum[std::size_t(d)] = sum;
            domainSquares[std::size_t(d)] = squares;
            Feature feature;
            if (!normalisedFeature(block, n, halfStride, minimumNorm, feature)) continue;
            for (int t = 0; t < kIsometries; ++t) {
                FeatureTree::Point& point = points.emplace_back();
                point.id = std::uint32_t(d * kIsometries + t);
                for (int v = 0; v < kFeatureSide; ++v)
                    for (int u = 0; u < kFeatureSide; ++u) {
                        const Pixel s = isometrySource(t, u, v, kFeatureSide);
                        point.feature[std::size_t(v * kFeatureSide + u)] = feature[std::size_t(s.y * kFeatureSide + s.x)];
                    }
            }
        }
    const FeatureTree tree(std::move(points));
    std::vector<std::vector<int>> offsets;
    for (int t = 0; t < kIsometries; ++t) offsets.push_back(isometryOffsets(t, n, halfStride));

    level.fits.assign(std::size_t(level.rangesX) * std::size_t(level.rangesY), RangeFits{});
    std::vector<float> range(static_cast<std::size_t>(area));
    std::vector<std::uint32_t> candidates;
    for (int ry = 0; ry < level.rangesY; ++ry)
        for (int rx = 0; rx < level.rangesX; ++rx) {
            double sumR = 0.0, squaresR = 0.0;
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const float v = padded_.at(rx * n + x, ry * n + y);
                    range[std::size_t(y * n + x)] = v;
                    sumR += v;
                    squaresR += double(v) * v;
                }
            // The flat fit, always possible: o = the mean.
            RangeFits& result = level.fits[std::size_t(ry * level.rangesX + rx)];
            result.flat.offsetIndex = std::int16_t(quantiseOffset(sumR / area, 0.0, offsetStep));
            const double flat = kOffsetLow + double(result.flat.offsetIndex) * offsetStep;
            result.flat.error = float(std::max(squaresR - 2.0 * flat * sumR + area * flat * flat, 0.0));
            Fit& best = result.mapped;
            best.error = std::numeric_limits<float>::infinity();

            Feature feature;
            candidates.clear();
            if (normalisedFeature(range.data(), n, n, minimumNorm, feature)) {
                tree.nearest(feature, options.candidates, options.maxLeaves, candidates);
                for (float& v : feature) v = -v;
                tree.nearest(feature, options.candidates, options.maxLeaves, candidates);
            }
            for (const std::uint32_t id : candidates) {
                const int d = int(id / kIsometries), t = int(id % kIsometries);
                const int di = d % lattice.countX, dj = d / lattice.countX;
                const float* block = &half_.values[std::size_t(dj * lattice.step / 2) * std::size_t(halfStride) +
                                                   std::size_t(di * lattice.step / 2)];
                const int* offset = offsets[std::size_t(t)].data();
                double product = 0.0;
                for (int p = 0; p < area; ++p) product += double(range[std::size_t(p)]) * block[offset[p]];
                const double sumD = domainSum[std::size_t(d)], squaresD = domainSquares[std::size_t(d)];
                const double denominator = area * squaresD - sumD * sumD;
                if (denominator <= 0.0) continue;
                const double s = (area * product - sumR * sumD) / denominator;
                const long scaleIndex = std::clamp(std::lround(s * kScaleSteps), long(-kMaxScaleIndex), long(kMaxScaleIndex));
                if (scaleIndex == 0) continue;  // that is the flat fit
                const double sq = double(scaleIndex) / kScaleSteps;
                const int offsetIndex = quantiseOffset((sumR - sq * sumD) / area, sq, offsetStep);
                const double o = kOffsetLow + double(offsetIndex) * offsetStep - kOffsetPivot * sq;
                const double error = squaresR + sq * sq * squaresD + area * o * o - 2.0 * sq * product - 2.0 * o * sumR +
                                     2.0 * sq * o * sumD;
                if (error < best.error) {
                    best.domain = std::uint32_t(d);
                    best.isometry = std::uint8_t(t);
                    best.scaleIndex = std::int8_t(scaleIndex);
                    best.offsetIndex = std::int16_t(offsetIndex);
                    best.error = float(std::max(error, 0.0));
                }
            }
        }
}

const PlaneEncoder::RangeFits& PlaneEncoder::fits(int levelIndex, int x, int y) const {
    const Level& level = levels_[std::size_t(levelIndex)];
    return level.fits[std::size_t((y >> level.rangeLog2) * level.rangesX + (x >> level.rangeLog2))];
}

double PlaneEncoder::leafBits(int levelIndex, const Fit& f) const {
    // Rough costs of the entropy-coded fields (measured on test images): a flat range codes
    // s and o; others add the domain, uniform over the lattice, and the isometry.
    constexpr double kFlatBits = 6.0, kMapBits = 11.0, kIsometryBits = 3.0;
    if (f.scaleIndex == 0) return kFlatBits;
    return kMapBits + kIsometryBits + std::log2(double(std::max(levels_[std::size_t(levelIndex)].lattice.count(), 1)));
}

void PlaneEncoder::appendLeaf(int levelIndex, int x, int y, const Fit& f, EncodedPlane& out) const {
    const Level& level = levels_[std::size_t(levelIndex)];
    Transform t;
    t.x = x;
    t.y = y;
    t.sizeLog2 = level.rangeLog2;
    t.domainX = int(f.domain) % std::max(level.lattice.countX, 1) * level.lattice.step;
    t.domainY = int(f.domain) / std::max(level.lattice.countX, 1) * level.lattice.step;
    t.isometry = f.isometry;
    t.scaleIndex = f.scaleIndex;
    t.offsetIndex = f.offsetIndex;
    if (t.scaleIndex == 0) t.domainX = t.domainY = t.isometry = 0;
    out.transforms.push_back(t);
}

template <typename EachBlock>
EncodedPlane PlaneEncoder::forEachTopBlock(EachBlock each) const {
    EncodedPlane out;
    out.width = width_;
    out.height = height_;
    const int top = int(levels_.size()) - 1;
    const int side = 1 << parameters_.maxRangeLog2;
    for (int y = 0; y < padded_.height; y += side)
        for (int x = 0; x < padded_.width; x += side) each(top, x, y, out);
    return out;
}

void PlaneEncoder::splitByTolerance(int levelIndex, int x, int y, double tolerance, EncodedPlane& out) const {
    const int n = 1 << levels_[std::size_t(levelIndex)].rangeLog2;
    const RangeFits& f = fits(levelIndex, x, y);
    // The cheaper flat fit whenever it is within the tolerance.
    const double allowed = tolerance * tolerance * n * n;
    if (f.flat.error <= allowed || levelIndex == 0 || f.mapped.error <= allowed) {
        appendLeaf(levelIndex, x, y, f.flat.error <= allowed ? f.flat : f.leastError(), out);
        return;
    }
    const int h = n / 2;
    for (int q = 0; q < 4; ++q) splitByTolerance(levelIndex - 1, x + (q & 1) * h, y + (q >> 1) * h, tolerance, out);
}

double PlaneEncoder::splitByCost(int levelIndex, int x, int y, double lambda, EncodedPlane& out) const {
    const RangeFits& f = fits(levelIndex, x, y);
    const double flagBits = levelIndex > 0 ? 1.0 : 0.0;
    const double flatCost = f.flat.error + lambda * (leafBits(levelIndex, f.flat) + flagBits);
    const double mappedCost = f.mapped.error + lambda * (leafBits(levelIndex, f.mapped) + flagBits);
    const Fit& leaf = mappedCost < flatCost ? f.mapped : f.flat;
    const double leafCost = std::min(flatCost, mappedCost);
    if (levelIndex == 0) {
        appendLeaf(levelIndex, x, y, leaf, out);
        return leafCost;
    }
    const std::size_t mark = out.transforms.size();
    const int h = 1 << (levels_[std::size_t(levelIndex)].rangeLog2 - 1);
    double splitCost = lambda * flagBits;
    for (int q = 0; q < 4; ++q) splitCost += splitByCost(levelIndex - 1, x + (q & 1) * h, y + (q >> 1) * h, lambda, out);
    if (splitCost < leafCost) return splitCost;
    out.transforms.resize(mark);
    appendLeaf(levelIndex, x, y, leaf, out);
    return leafCost;
}

EncodedPlane PlaneEncoder::partitionByTolerance(double tolerance) const {
    return forEachTopBlock([&](int level, int x, int y, EncodedPlane& out) { splitByTolerance(level, x, y, tolerance, out); });
}

EncodedPlane PlaneEncoder::partitionByCost(double lambda) const {
    return forEachTopBlock([&](int level, int x, int y, EncodedPlane& out) { splitByCost(level, x, y, lambda, out); });
}

}  // namespace fic

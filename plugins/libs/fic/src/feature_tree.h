#pragma once

// Saupe's fast search ("Accelerating fractal image compression by multi-dimensional nearest
// neighbor search", DCC 1995). With means removed and scaled to unit length (r^, d^), the
// least-squares collage error of a range r from a domain d is |r - mean r|^2 (1 - <r^, d^>^2),
// and <r^, d^> = 1 - |r^ - d^|^2 / 2: the best domains are the nearest neighbours of r^
// (s > 0) or of -r^ (s < 0). Blocks are compared through their 4x4 cell means, a kd-tree
// answers approximate k-nearest-neighbour queries, and the caller checks the candidates
// at full size with quantised s and o.

#include <array>
#include <cstdint>
#include <vector>

namespace fic {

inline constexpr int kFeatureSide = 4;
inline constexpr int kFeatureSize = kFeatureSide * kFeatureSide;
using Feature = std::array<float, kFeatureSize>;

// The 4x4 cell means of an n x n block (n a multiple of 4) at `block` with row stride
// `stride`, mean removed and normalised to unit length. False if the block is flat (its
// variation is below `minimumNorm`), leaving `feature` unspecified.
bool normalisedFeature(const float* block, int n, int stride, float minimumNorm, Feature& feature);

class FeatureTree {
public:
    struct Point {
        Feature feature;
        std::uint32_t id;
    };

    explicit FeatureTree(std::vector<Point> points);

    // Appends the ids of up to k points near `query` (at most 16): exact nearest neighbours
    // unless the search stops after visiting maxLeaves leaves.
    void nearest(const Feature& query, int k, int maxLeaves, std::vector<std::uint32_t>& ids) const;

private:
    static constexpr int kLeafSize = 16;
    struct Node {
        int dimension;  // < 0: a leaf holding points [begin, end)
        float split;
        int begin, end;
        int left, right;
    };
    int build(int begin, int end);
    std::vector<Point> points_;
    std::vector<Node> nodes_;
};

}  // namespace fic

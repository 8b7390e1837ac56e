#pragma once

// Feature-line warping after Beier and Neely, "Feature-Based Image Metamorphosis" (SIGGRAPH
// 1992). A pixel X of the image being built is placed relative to each of its feature lines
// PQ by u (the fraction along the line) and v (the signed distance from it); the same (u, v)
// relative to the corresponding line P'Q' of the image sampled gives a position X'. The
// displacements X' - X of all lines are averaged with the weight
//     (length^p / (a + dist))^b,
// where dist is the distance from X to the segment: p > 0 lets long lines pull harder, a > 0
// keeps the weight finite on the line and smooths the warp, b sets how fast a line's pull
// falls off with distance.
//
// Coordinates are in pixels of the image: x to the right, y down, the top-left corner of the
// image at (0, 0), so the centre of pixel (i, j) is (i + 0.5, j + 0.5) (OpenImageIO's
// convention).

#include <glm/vec2.hpp>

#include <filesystem>
#include <span>
#include <vector>

namespace anim2d {

struct FeatureLine {
    glm::dvec2 p{0.0};
    glm::dvec2 q{0.0};
};

// The line at fraction t of the way from `from` (t = 0) to `to` (t = 1), endpoint by endpoint;
// exactly `from` at t = 0 and exactly `to` at t = 1.
FeatureLine interpolate(const FeatureLine& from, const FeatureLine& to, double t);

struct LineWeights {
    double a = 1.0;  // pixels, > 0
    double b = 2.0;  // >= 0
    double p = 0.5;  // >= 0
};

// A feature in two images: where it lies in the first (`source`) and in the second (`target`).
struct LinePair {
    FeatureLine source;
    FeatureLine target;
};

struct FeatureLineSet {
    std::vector<LinePair> pairs;
    LineWeights weights;
};

// Throws engine::Error if a line has zero length (it has no direction to measure u and v
// along), a weight is out of range, or there are more than kMaxFeatureLines pairs.
void validate(const FeatureLineSet& lines);

// Reads a line set from a JSON file (docs/2d-animation.md, "Feature lines"). Bad input
// throws engine::SceneError naming file:line:column and the key.
FeatureLineSet readFeatureLines(const std::filesystem::path& path);

// The displacements of one point by several lines, summed by weight. add() takes a line of
// the image being built (`built`) and the same feature's line in the image sampled
// (`sampled`); sampledPoint() is then where the point comes from.
class DisplacementField {
public:
    DisplacementField(glm::dvec2 point, const LineWeights& weights) : point_(point), weights_(weights) {}
    void add(const FeatureLine& built, const FeatureLine& sampled);
    glm::dvec2 sampledPoint() const;

private:
    glm::dvec2 point_;
    LineWeights weights_;
    glm::dvec2 weightedDisplacement_{0.0};
    double totalWeight_ = 0.0;
};

}  // namespace anim2d

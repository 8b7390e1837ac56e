// Beier–Neely feature-line warping and the JSON files that hold line sets.

#include <anim2d/feature_lines.h>
#include <anim2d/limits.h>

#include "json_file.h"

#include <engine/error.h>
#include <engine/properties.h>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include <cmath>
#include <string>

namespace anim2d {

FeatureLine interpolate(const FeatureLine& from, const FeatureLine& to, double t) {
    // (1 - t) a + t b rather than a + t (b - a): the ends come out exact at t = 0 and t = 1.
    return {(1.0 - t) * from.p + t * to.p, (1.0 - t) * from.q + t * to.q};
}

namespace {

bool hasLength(const FeatureLine& line) { return line.p != line.q; }

// A line's frame: its start, its direction (unnormalised, as u is measured in line lengths)
// and its unit normal (v is measured in pixels).
struct LineFrame {
    explicit LineFrame(const FeatureLine& line)
        : start(line.p), direction(line.q - line.p), length(glm::length(direction)),
          normal(glm::dvec2(-direction.y, direction.x) / length) {}
    glm::dvec2 start, direction;
    double length;
    glm::dvec2 normal;
};

}  // namespace

void DisplacementField::add(const FeatureLine& built, const FeatureLine& sampled) {
    const LineFrame from(built), to(sampled);
    const glm::dvec2 offset = point_ - from.start;
    const double u = glm::dot(offset, from.direction) / (from.length * from.length);
    const double v = glm::dot(offset, from.normal);
    // X' - X for X = P + u d + v n and X' = P' + u d' + v n', written as differences of the
    // two frames rather than X' minus X: a line that did not move displaces by exactly zero
    // and a translated one by exactly the translation, so identity warps are exact.
    const glm::dvec2 displacement =
        (to.start - from.start) + u * (to.direction - from.direction) + v * (to.normal - from.normal);
    const double distance = u < 0.0 ? glm::length(offset) : u > 1.0 ? glm::length(point_ - built.q) : std::abs(v);
    const double weight = std::pow(std::pow(from.length, weights_.p) / (weights_.a + distance), weights_.b);
    if (!(weight > 0.0)) return;  // underflow far from a short line: no pull
    // A running weighted mean: equal displacements average to exactly themselves, which a
    // sum divided by the total weight would round.
    totalWeight_ += weight;
    weightedDisplacement_ += (weight / totalWeight_) * (displacement - weightedDisplacement_);
}

glm::dvec2 DisplacementField::sampledPoint() const { return point_ + weightedDisplacement_; }

void validate(const FeatureLineSet& lines) {
    if (lines.pairs.size() > std::size_t(kMaxFeatureLines))
        throw engine::Error(std::to_string(lines.pairs.size()) + " feature lines: at most " +
                            std::to_string(kMaxFeatureLines) + " are allowed");
    for (std::size_t i = 0; i < lines.pairs.size(); ++i) {
        if (!hasLength(lines.pairs[i].source) || !hasLength(lines.pairs[i].target))
            throw engine::Error("feature line " + std::to_string(i) + " has zero length");
    }
    const LineWeights& w = lines.weights;
    if (!(w.a > 0.0 && std::isfinite(w.a)) || !(w.b >= 0.0 && std::isfinite(w.b)) || !(w.p >= 0.0 && std::isfinite(w.p)))
        throw engine::Error("line weights must have a > 0, b >= 0 and p >= 0");
}

namespace {

FeatureLine readLine(const engine::Properties& pair, std::string_view key) {
    const glm::vec4 ends = pair.getRequired<glm::vec4>(key);
    const FeatureLine line{{ends.x, ends.y}, {ends.z, ends.w}};
    if (!hasLength(line)) throw pair.error(key, "the line's two ends are the same point; a feature line needs a length");
    return line;
}

}  // namespace

FeatureLineSet readFeatureLines(const std::filesystem::path& path) {
    const engine::Properties root = detail::readObjectFile(path);
    FeatureLineSet lines;
    lines.weights.a = root.get<double>("a", lines.weights.a, engine::Range::positive());
    lines.weights.b = root.get<double>("b", lines.weights.b, engine::Range{0.0, 16.0});
    lines.weights.p = root.get<double>("p", lines.weights.p, engine::Range{0.0, 4.0});
    detail::checkArraySize(root, "lines", kMaxFeatureLines);
    if (!root.has("lines")) throw root.error("lines", "required key is missing (an array of {\"source\": [x0, y0, x1, y1], \"target\": [...]})");
    for (const engine::Properties& pair : root.getObjectArray("lines"))
        lines.pairs.push_back({readLine(pair, "source"), readLine(pair, "target")});
    root.checkAllUsed();
    return lines;
}

}  // namespace anim2d

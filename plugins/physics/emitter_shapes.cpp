#include "emitter_shapes.h"

#include "invalid_setting.h"

#include <csg/solid.h>

#include <algorithm>
#include <cmath>

namespace physics {

SurfaceSampler::SurfaceSampler(const engine::TriangleMesh& mesh) {
    double total = 0.0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 &a = mesh.positions[mesh.indices[3 * t]], &b = mesh.positions[mesh.indices[3 * t + 1]],
                        &c = mesh.positions[mesh.indices[3 * t + 2]];
        const double area = 0.5 * glm::length(glm::cross(glm::dvec3(b - a), glm::dvec3(c - a)));
        if (!(area > 0.0)) continue;  // degenerate: it could never be drawn, and has no normal
        corners_.insert(corners_.end(), {a, b, c});
        total += area;
        cumulativeArea_.push_back(total);
    }
    if (cumulativeArea_.empty()) throw InvalidSetting("mesh", "the mesh has no triangle of positive area to emit from");
}

SurfaceSampler::Point SurfaceSampler::sample(float u, float a, float b) const {
    // The first triangle whose running sum exceeds u times the total area.
    const double target = double(u) * area();
    const auto found = std::upper_bound(cumulativeArea_.begin(), cumulativeArea_.end(), target);
    const std::size_t t = std::min<std::size_t>(std::size_t(found - cumulativeArea_.begin()), cumulativeArea_.size() - 1);
    const glm::vec3 &p0 = corners_[3 * t], &p1 = corners_[3 * t + 1], &p2 = corners_[3 * t + 2];
    // Uniform in the triangle: fold the unit square's upper half onto the lower one.
    if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
    return {p0 + a * (p1 - p0) + b * (p2 - p0), glm::normalize(glm::cross(p1 - p0, p2 - p0))};
}

VolumeSampler::VolumeSampler(std::shared_ptr<const csg::Solid> solid) : solid_(std::move(solid)) {
    const csg::Box& bounds = solid_->bounds();
    if (bounds.empty() || !bounds.finite())
        throw InvalidSetting("solid", "the solid must be bounded and not empty to emit from its inside");
    lower_ = glm::vec3(bounds.lower);
    upper_ = glm::vec3(bounds.upper);
}

bool VolumeSampler::contains(const glm::vec3& position) const { return solid_->contains(glm::dvec3(position)); }

}  // namespace physics

#pragma once

// Where particles are born beyond a point or a disk: uniformly by area over a triangle mesh's
// surface, or uniformly by volume inside a CSG solid (the csg library's own inside test). Both
// turn uniform numbers in [0, 1) into points, so the emitter stays a pure function of its
// seeded draws (StepContext::random).

#include <engine/geometry.h>

#include <memory>
#include <vector>

namespace csg {
class Solid;
}

namespace physics {

// Area-weighted sampling of a triangle mesh: a triangle with probability proportional to its
// area (binary search in the running sums of the areas), then a point uniform in it.
class SurfaceSampler {
public:
    // Throws InvalidSetting("mesh") if the mesh has no triangle of positive area.
    explicit SurfaceSampler(const engine::TriangleMesh& mesh);

    struct Point {
        glm::vec3 position;
        glm::vec3 normal;  // the triangle's unit normal (counter-clockwise winding faces it)
    };
    // u picks the triangle, (a, b) the point in it; each uniform in [0, 1).
    Point sample(float u, float a, float b) const;
    double area() const { return cumulativeArea_.back(); }

private:
    std::vector<glm::vec3> corners_;       // 3 per triangle of positive area
    std::vector<double> cumulativeArea_;  // running sums, one per kept triangle
};

// Volume-uniform sampling inside a CSG solid by rejection from its bounding box: uniform
// points of the box, the first the solid contains (csg::Solid::contains) is taken. A solid
// filling a fraction f of its box takes 1 / f tries on average; after kTries misses the
// particle is not born (probability (1 - f)^kTries).
class VolumeSampler {
public:
    static constexpr int kTries = 64;
    // Throws InvalidSetting("solid") if the solid's bounds are empty or unbounded.
    explicit VolumeSampler(std::shared_ptr<const csg::Solid> solid);

    // `draw(i)` gives the i-th uniform number (3 a try). False if every try missed.
    template <class Draw>
    bool sample(Draw&& draw, glm::vec3& position) const {
        for (int t = 0; t < kTries; ++t) {
            const glm::vec3 u(draw(3 * t), draw(3 * t + 1), draw(3 * t + 2));
            position = lower_ + u * (upper_ - lower_);
            if (contains(position)) return true;
        }
        return false;
    }
    bool contains(const glm::vec3& position) const;

private:
    std::shared_ptr<const csg::Solid> solid_;
    glm::vec3 lower_, upper_;
};

}  // namespace physics

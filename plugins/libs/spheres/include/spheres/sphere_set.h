#pragma once

// Many spheres as one engine Shape: procedural geometry for ray tracing (one primitive per
// sphere, hit by engine::nearestSphereHit) and an octahedron per sphere for rasterizing
// backends. The spheres share one radius or each has its own, and each may have a colour
// (ShapeHit::color, TriangleMesh::colors: it tints the material). The mesh plugin's point
// clouds and the physics plugin's particles are drawn with it.

#include <engine/geometry.h>
#include <engine/raster.h>

#include <cstdint>
#include <vector>

namespace spheres {

class SphereSetShape final : public engine::Shape, public engine::RasterShape {
public:
    // Spheres of one radius. `slots` is empty (every sphere uses slot 0) or the material slot
    // of each sphere.
    SphereSetShape(std::vector<glm::vec3> centers, float radius, std::vector<std::uint32_t> slots = {});
    // Spheres of their own radius (`radii`, one per centre, each > 0) and colour (`colors`,
    // empty for white or one linear RGB colour per centre), all with material slot 0.
    // Throws engine::Error if the counts differ from the centres'.
    SphereSetShape(std::vector<glm::vec3> centers, std::vector<float> radii, std::vector<glm::vec3> colors);

    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint32_t primitiveCount() const override { return static_cast<std::uint32_t>(centers_.size()); }
    engine::Bounds3 primitiveBounds(std::uint32_t sphere) const override;
    bool intersect(const engine::Ray& ray, std::uint32_t sphere, engine::ShapeHit& hit) const override;
    bool occluded(const engine::Ray& ray, std::uint32_t sphere) const override;
    // An octahedron per sphere (6 vertices on the sphere, smooth radial normals, 8 triangles,
    // the sphere's colour on its vertices), whatever the tolerance: these are many small
    // spheres, for which more triangles would cost far more than they show.
    engine::TriangleMesh tessellate(float tolerance) const override;

    float radius(std::uint32_t sphere) const { return radii_.empty() ? radius_ : radii_[sphere]; }
    glm::vec3 color(std::uint32_t sphere) const { return colors_.empty() ? glm::vec3(1.0f) : colors_[sphere]; }

private:
    void computeBounds();

    std::vector<glm::vec3> centers_;
    float radius_ = 0.0f;            // every sphere's when radii_ is empty
    std::vector<float> radii_;       // empty, or one per sphere
    std::vector<glm::vec3> colors_;  // empty (white), or one per sphere
    std::vector<std::uint32_t> slots_;
    engine::Bounds3 bounds_;
};

}  // namespace spheres

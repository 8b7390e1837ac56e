#pragma once

// Many spheres of one radius as one engine Shape: procedural geometry for ray tracing (one
// primitive per sphere, hit by engine::nearestSphereHit) and an octahedron per sphere for
// rasterizing backends. The mesh plugin's point clouds and the physics plugin's particles
// are drawn with it.

#include <engine/geometry.h>
#include <engine/raster.h>

#include <cstdint>
#include <vector>

namespace spheres {

class SphereSetShape final : public engine::Shape, public engine::RasterShape {
public:
    // `slots` is empty (every sphere uses slot 0) or the material slot of each sphere.
    SphereSetShape(std::vector<glm::vec3> centers, float radius, std::vector<std::uint32_t> slots = {});

    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint32_t primitiveCount() const override { return static_cast<std::uint32_t>(centers_.size()); }
    engine::Bounds3 primitiveBounds(std::uint32_t sphere) const override;
    bool intersect(const engine::Ray& ray, std::uint32_t sphere, engine::ShapeHit& hit) const override;
    bool occluded(const engine::Ray& ray, std::uint32_t sphere) const override;
    // An octahedron per sphere (6 vertices on the sphere, smooth radial normals, 8 triangles),
    // whatever the tolerance: these are many small spheres, for which more triangles would
    // cost far more than they show.
    engine::TriangleMesh tessellate(float tolerance) const override;

    float radius() const { return radius_; }

private:
    std::vector<glm::vec3> centers_;
    float radius_;
    std::vector<std::uint32_t> slots_;
    engine::Bounds3 bounds_;
};

}  // namespace spheres

#pragma once

// Point clouds (a PLY or OBJ file with vertices only) as spheres of one radius: procedural
// geometry for ray tracing, one primitive per point, and octahedra for rasterizing backends.

#include "imported_mesh.h"

#include <engine/geometry.h>
#include <engine/raster.h>

#include <cstdint>
#include <vector>

namespace meshio {

class PointCloudShape final : public engine::Shape, public engine::RasterShape {
public:
    // `slots` is empty (every point uses slot 0) or the material slot of each point.
    PointCloudShape(std::vector<glm::vec3> centers, float radius, std::vector<std::uint32_t> slots);

    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint32_t primitiveCount() const override { return static_cast<std::uint32_t>(centers_.size()); }
    engine::Bounds3 primitiveBounds(std::uint32_t point) const override;
    bool intersect(const engine::Ray& ray, std::uint32_t point, engine::ShapeHit& hit) const override;
    bool occluded(const engine::Ray& ray, std::uint32_t point) const override;
    // An octahedron per point (6 vertices on the sphere, smooth radial normals, 8 triangles),
    // whatever the tolerance: a point cloud is many small spheres, for which more triangles
    // would cost far more than they show.
    engine::TriangleMesh tessellate(float tolerance) const override;

    float radius() const { return radius_; }

private:
    std::vector<glm::vec3> centers_;
    float radius_;
    std::vector<std::uint32_t> slots_;
    engine::Bounds3 bounds_;
};

// The radius used when the scene gives none: half a percent of the cloud's bounding-box
// diagonal (1 for a cloud of one point).
float defaultPointRadius(const std::vector<glm::vec3>& positions);

// Material slots for the points' colours: equal colours share a slot. Up to kMaxColorSlots
// distinct colours are kept exactly; beyond, each channel is rounded to 8 levels (512
// colours). `palette` receives the colour of each slot.
inline constexpr std::size_t kMaxColorSlots = 1024;
std::vector<std::uint32_t> colorSlots(const std::vector<glm::vec3>& colors, std::vector<glm::vec3>& palette);

}  // namespace meshio

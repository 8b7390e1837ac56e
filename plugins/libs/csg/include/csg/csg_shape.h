#pragma once

// A CSG solid as an engine Shape: one Embree user-geometry primitive whose intersect and
// occluded callbacks evaluate the tree's interval booleans; for rasterizers, the same program
// ray-cast in GLSL (csg/shader_program.h) and a trimmed tessellation for solids too large for it.

#include <csg/parse.h>
#include <csg/solid.h>

#include <engine/geometry.h>
#include <engine/raster.h>

#include <memory>

namespace csg {

class CsgShape final : public engine::Shape, public engine::RasterShape {
public:
    explicit CsgShape(ParsedSolid parsed);

    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint32_t primitiveCount() const override { return solid_->bounds().empty() ? 0 : 1; }
    engine::Bounds3 primitiveBounds(std::uint32_t) const override { return bounds_; }
    bool intersect(const engine::Ray& ray, std::uint32_t primitive, engine::ShapeHit& hit) const override;
    bool occluded(const engine::Ray& ray, std::uint32_t primitive) const override;
    engine::TriangleMesh tessellate(float tolerance) const override;
    std::optional<engine::ShaderShape> shaderShape() const override;

    const Solid& solid() const { return *solid_; }

private:
    std::shared_ptr<const Solid> solid_;
    engine::Bounds3 bounds_;
};

}  // namespace csg

#pragma once

// An exact sphere: a procedural shape for ray tracing, tessellated only for backends that
// cannot ray-cast it.
//
// Parameterisation (shared by intersect() and tessellate() so textures match in every
// backend): theta is the polar angle from +y (the engine's up axis), phi the azimuth
// phi = atan2(-z, x) in [0, 2pi), so that u grows to the right when the sphere is seen from
// outside with +y up. u = phi / 2pi, v = 1 - theta / pi: v = 1 at the north pole, so that
// an equirectangular image (uv (0, 0) = its bottom-left corner, as the image texture reads
// it) appears upright, as on the engine's sphere lights and the other shapes.

#include <engine/geometry.h>
#include <engine/raster.h>

namespace shapes {

class SphereShape final : public engine::Shape, public engine::RasterShape {
public:
    // Limits of tessellate(): above them the tolerance is not met, but the mesh stays a
    // reasonable size (about one million triangles).
    static constexpr int kMaxRings = 512;
    static constexpr int kMaxSegments = 1024;

    SphereShape(glm::vec3 center, float radius);

    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint32_t primitiveCount() const override { return 1; }
    engine::Bounds3 primitiveBounds(std::uint32_t) const override { return bounds_; }
    bool intersect(const engine::Ray& ray, std::uint32_t primitive, engine::ShapeHit& hit) const override;
    bool occluded(const engine::Ray& ray, std::uint32_t primitive) const override;
    engine::TriangleMesh tessellate(float tolerance) const override;
    // The exact sphere for ray-casting rasterizers: shapeParameters = centre x, y, z, radius.
    std::optional<engine::ShaderShape> shaderShape() const override;

    // The ring and segment counts tessellate() uses for a tolerance.
    struct Resolution {
        int rings;     // divisions of theta
        int segments;  // divisions of phi
    };
    Resolution resolutionFor(float tolerance) const;

private:
    glm::vec3 center_;
    float radius_;
    engine::Bounds3 bounds_;
};

}  // namespace shapes

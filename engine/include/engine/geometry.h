#pragma once

// Geometry as plugins provide it, for every backend.
//
// A Geometry is what the scene file declares ("type": "mesh", ...). Evaluating it at a time t
// gives a Shape, an immutable snapshot the backends consume: the Embree renderer takes its
// triangles or calls its ray-intersection methods (as Embree user geometry), and the OpenGL
// viewer draws triangles, or what a procedural shape's rasterizer extension gives
// (engine::RasterShape in <engine/raster.h>: tessellate, GLSL, level of detail). Geometry that changes with time (skinning, cloth)
// returns a new Shape for each t; static geometry returns the same one, so backends can keep
// their buffers and BVHs when the pointer has not changed.
//
// Plugins never include Embree or OpenGL headers.

#include <engine/api.h>
#include <engine/math.h>
#include <engine/registry.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace engine {

class Material;

// An indexed triangle mesh in the shape's local space. normals and uvs are either empty or
// one per position. faceMaterials is empty (every face uses slot 0) or one slot per triangle.
// colors is empty (white) or one linear RGB colour per position, interpolated over each
// triangle into SurfaceInteraction::color, which tints the material (<engine/material.h>).
struct ENGINE_API TriangleMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise seen from outside
    std::vector<std::uint32_t> faceMaterials;
    std::vector<glm::vec3> colors;  // last, so that aggregate initialisers written before it still hold

    std::size_t triangleCount() const { return indices.size() / 3; }
    Bounds3 bounds() const;
};

// The hit record a procedural shape fills, in the shape's local space.
struct ShapeHit {
    float t = kInfinity;
    glm::vec3 geometricNormal{0.0f};  // need not be unit length; faces the outside
    glm::vec3 shadingNormal{0.0f};    // unit; zero means "use the geometric normal"
    glm::vec2 uv{0.0f};
    std::uint32_t materialSlot = 0;
    glm::vec3 color{1.0f};  // linear RGB tint of the material at the hit (SurfaceInteraction::color)
};

// A geometry evaluated at one time.
class ENGINE_API Shape {
public:
    virtual ~Shape();

    virtual Bounds3 bounds() const = 0;

    // Shapes evaluated from one deforming geometry at different times that return the same
    // non-zero topologyId() have the same vertex count, triangle indices, uvs, colours and
    // face materials; only positions and normals differ. Backends keep their buffers and BVH per
    // id and update vertex data in place (Embree refits; the GL backend re-uploads only the
    // positions and normals). Ids come from engine::newTopologyId() and are never reused.
    virtual std::uint64_t topologyId() const { return 0; }

    // Triangle shapes return their mesh: backends use it directly (and the engine interpolates
    // normals and uvs). Procedural shapes return nullptr and implement the methods below.
    virtual const TriangleMesh* triangles() const { return nullptr; }

    // Procedural interface. The ray is in local space; a hit must satisfy
    // ray.tMin < t < ray.tMax. Methods are called concurrently from many threads. For
    // rasterizing backends a procedural shape also implements engine::RasterShape
    // (<engine/raster.h>); without it they refuse the shape, naming its type.
    virtual std::uint32_t primitiveCount() const { return 0; }
    virtual Bounds3 primitiveBounds(std::uint32_t primitive) const;
    virtual bool intersect(const Ray& ray, std::uint32_t primitive, ShapeHit& hit) const;
    virtual bool occluded(const Ray& ray, std::uint32_t primitive) const;

    // Materials this shape brings (e.g. from an MTL file), by slot. A scene node's "material"
    // overrides them; a slot without a material falls back to the scene default.
    std::vector<std::shared_ptr<const Material>> materials;
    std::vector<std::string> materialNames;
};

class ENGINE_API Geometry : public SceneObject {
public:
    static constexpr Category kCategory = Category::Geometry;

    // True if evaluate() gives different shapes at different times.
    virtual bool isAnimated() const { return false; }
    // Must be cheap for static geometry (return a cached shape). Called from one thread.
    virtual std::shared_ptr<const Shape> evaluate(double time) const = 0;
};

// A shape made from a fixed triangle mesh: what most plugins return. A deforming geometry
// gives each of its meshes the topology id it keeps for its lifetime (see topologyId()).
class ENGINE_API MeshShape : public Shape {
public:
    explicit MeshShape(TriangleMesh mesh, std::uint64_t topologyId = 0);
    Bounds3 bounds() const override { return bounds_; }
    std::uint64_t topologyId() const override { return topologyId_; }
    const TriangleMesh* triangles() const override { return &mesh_; }

private:
    TriangleMesh mesh_;
    Bounds3 bounds_;
    std::uint64_t topologyId_;
};

// A fresh id for Shape::topologyId(), unique in the process (thread-safe; never 0).
ENGINE_API std::uint64_t newTopologyId();

// A geometry whose shape never changes.
class ENGINE_API StaticGeometry : public Geometry {
public:
    explicit StaticGeometry(std::shared_ptr<const Shape> shape) : shape_(std::move(shape)) {}
    std::shared_ptr<const Shape> evaluate(double) const override { return shape_; }

private:
    std::shared_ptr<const Shape> shape_;
};

// Checks a mesh a plugin built: index range, counts of normals/uvs/faceMaterials, finite
// positions. Throws engine::Error with `what` (e.g. the file name) in the message.
ENGINE_API void validateMesh(const TriangleMesh& mesh, const std::string& what);

}  // namespace engine

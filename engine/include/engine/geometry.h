#pragma once

// Geometry as plugins provide it, for every backend.
//
// A Geometry is what the scene file declares ("type": "mesh", ...). Evaluating it at a time t
// gives a Shape, an immutable snapshot the backends consume: the Embree renderer takes its
// triangles or calls its ray-intersection methods (as Embree user geometry), and the OpenGL
// viewer draws triangles or tessellate()s. Geometry that changes with time (skinning, cloth)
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
struct ENGINE_API TriangleMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise seen from outside
    std::vector<std::uint32_t> faceMaterials;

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
};

// A shape a rasterizing backend can ray-cast in a fragment shader instead of drawing triangles:
// exact silhouettes, normals and uvs at any zoom. `source` is GLSL 3.30 (no #version) defining
//
//     bool shapeIntersect(vec3 origin, vec3 direction, out float t, out vec3 normal, out vec2 uv);
//
// the nearest hit t >= 0 of the ray origin + t direction in the shape's local space
// (direction is not unit length), its outward normal (any length) and uv, as intersect()
// computes them. The shape's numbers are in `uniform float shapeParameters[16]`, filled from
// `parameters`. Shapes of one type share `source` (one program each); only `parameters`
// differ. Materials: the shape's slot 0. See docs/plugins.md.
struct ShaderShape {
    static constexpr std::size_t kMaxParameters = 16;
    std::string source;
    std::vector<float> parameters;  // at most kMaxParameters
};

// What a rasterizing backend's camera sees of a shape, in the shape's local space, for
// view-dependent level of detail (Shape::viewTessellation).
struct ShapeView {
    glm::vec3 eye{0.0f};  // the camera's position (orthographic: far behind the film)
    // Pixels a local length of 1 covers, face-on, at a distance of 1 (perspective:
    // viewportHeight / (2 tan(fov / 2)) times the instance's scale) or at any distance
    // (orthographic).
    float pixelsPerUnit = 1.0f;
    bool orthographic = false;
    float pixelError = 1.0f;  // the largest screen-space error wanted, pixels
    // The view's clip space from local space, if the backend draws only what is inside its
    // frustum: parts wholly outside need no detail (the backend culls each piece by its
    // bounds). Without it the whole shape counts as seen.
    std::optional<glm::mat4> clipFromLocal;
    // The most triangles wanted, 0 for no limit: past it a shape gives up detail where its
    // screen-space error is smallest, so pixelError is then not met everywhere.
    std::size_t triangleBudget = 0;
    bool operator==(const ShapeView&) const = default;
};

// A view-dependent form of a shape (Shape::viewTessellation): pieces that together make one
// crack-free mesh. A backend keeps each piece's buffers for as long as the shape keeps
// returning that same pointer, and culls pieces against its frustum by their bounds.
using ViewPieces = std::vector<std::shared_ptr<const TriangleMesh>>;

// A geometry evaluated at one time.
class ENGINE_API Shape {
public:
    virtual ~Shape();

    virtual Bounds3 bounds() const = 0;

    // Shapes evaluated from one deforming geometry at different times that return the same
    // non-zero topologyId() have the same vertex count, triangle indices, uvs and face
    // materials; only positions and normals differ. Backends keep their buffers and BVH per
    // id and update vertex data in place (Embree refits; the GL backend re-uploads only the
    // positions and normals). Ids come from engine::newTopologyId() and are never reused.
    virtual std::uint64_t topologyId() const { return 0; }

    // Triangle shapes return their mesh: backends use it directly (and the engine interpolates
    // normals and uvs). Procedural shapes return nullptr and implement the methods below.
    virtual const TriangleMesh* triangles() const { return nullptr; }

    // Procedural interface. The ray is in local space; a hit must satisfy
    // ray.tMin < t < ray.tMax. Methods are called concurrently from many threads.
    virtual std::uint32_t primitiveCount() const { return 0; }
    virtual Bounds3 primitiveBounds(std::uint32_t primitive) const;
    virtual bool intersect(const Ray& ray, std::uint32_t primitive, ShapeHit& hit) const;
    virtual bool occluded(const Ray& ray, std::uint32_t primitive) const;

    // Triangles for backends that cannot ray-cast this shape (the OpenGL viewer).
    // `tolerance` is the allowed distance to the true surface in local units.
    virtual TriangleMesh tessellate(float tolerance) const;
    // Optional: the shape as GLSL for ray-casting backends; nothing (the default) means
    // tessellate(). The viewer draws the shape's bounds and ray-casts each fragment.
    virtual std::optional<ShaderShape> shaderShape() const { return std::nullopt; }
    // Optional: triangles for this view, within view.pixelError pixels of the true surface on
    // screen (level of detail for huge shapes, e.g. a terrain's quadtree), in pieces (ViewPieces).
    // Empty (the default) means "no view-dependent form": the backend uses triangles() or
    // tessellate(), and it also draws those into shadow maps and other views that are not the
    // camera's. Backends call it from one thread whenever the view changes; a piece that stays
    // must come back as the same pointer (the one place a shape may keep a cache, guarded for
    // its own thread safety), so that only new pieces are uploaded. The pieces must fit
    // together without cracks and use intersect()'s uv parameterisation.
    virtual ViewPieces viewTessellation(const ShapeView&) const { return {}; }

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
    TriangleMesh tessellate(float) const override { return mesh_; }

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

#pragma once

// Extensions for rasterizing backends (the OpenGL viewer), outside the core interfaces.
//
// The core says what an object is for every backend: a Shape's triangles() or its
// ray-intersection methods, a Material's BSDF and preview(). What only a rasterizer needs
// lives here, in small interfaces a shape or material adds by multiple inheritance:
//
//     class MyShape final : public engine::Shape, public engine::RasterShape { ... };
//
// and a backend finds with engine::rasterShape(shape) / engine::rasterMaterial(material)
// (null when the object has none). A change to one of these interfaces changes its own
// version below, not those of the core interfaces, so plugins that do not implement it
// (textures, lights, triangle shapes) keep loading. See docs/plugins.md.

#include <engine/api.h>
#include <engine/geometry.h>
#include <engine/material.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace engine {

// A shape a rasterizing backend can ray-cast in a fragment shader instead of drawing triangles:
// exact silhouettes, normals and uvs at any zoom. `source` is GLSL 3.30 (no #version) defining
//
//     bool shapeIntersect(vec3 origin, vec3 direction, out float t, out vec3 normal, out vec2 uv);
//
// the nearest hit t >= 0 of the ray origin + t direction in the shape's local space
// (direction is not unit length), its outward normal (any length) and uv, as intersect()
// computes them. The shape's numbers are in `uniform float shapeParameters[16]`, filled from
// `parameters`. Shapes of one type share `source` (one program each); only `parameters`
// differ. Shapes that need more numbers (a CSG solid's program) put them in `data`, which the
// shader reads as `uniform samplerBuffer shapeData` (one float per texel: texelFetch(shapeData,
// i).r). Materials: the shape's slot 0, unless `materialSlots` > 1: then the backend draws the
// shape once per slot with `uniform int shapeMaterialSlot` set to it, and shapeIntersect()
// returns false when the nearest hit belongs to another slot (-1 means any: masks and shadows).
// See docs/plugins.md.
struct ShaderShape {
    static constexpr std::size_t kMaxParameters = 16;
    std::string source;
    std::vector<float> parameters;  // at most kMaxParameters
    std::vector<float> data;        // any size the GL implementation's texture buffers allow
    std::uint32_t materialSlots = 1;
    // Far slower to ray-cast than to draw as triangles (a CSG solid's program runs per fragment):
    // a backend ray-casts it only when asked (the GL backend's DrawOptions::raycastCostly).
    bool costly = false;
};

// What a rasterizing backend's camera sees of a shape, in the shape's local space, for
// view-dependent level of detail (RasterShape::viewTessellation).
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

// A view-dependent form of a shape (RasterShape::viewTessellation): pieces that together make
// one crack-free mesh. A backend keeps each piece's buffers for as long as the shape keeps
// returning that same pointer, and culls pieces against its frustum by their bounds.
using ViewPieces = std::vector<std::shared_ptr<const TriangleMesh>>;

// What a procedural shape (one without triangles()) gives a rasterizer. Triangle shapes need
// none of it. A procedural shape without it cannot be drawn by a rasterizing backend, which
// then refuses the scene, naming the shape's type.
class ENGINE_API RasterShape {
public:
    // Its entry in the plugin's interface versions (ENGINE_RASTER_SHAPE_INTERFACE_VERSION): a
    // plugin with shapes that implement it declares registrar.uses<engine::RasterShape>().
    static constexpr const char* kInterface = "raster.shape";
    virtual ~RasterShape();

    // Triangles within `tolerance` (local units) of the true surface, with intersect()'s uv
    // parameterisation: what the backend draws when it does not ray-cast the shape, and its
    // shadow caster. Only rasterizers call it (the B-rep conversion tessellates CSG solids
    // itself), which is why it is here rather than in Shape.
    virtual TriangleMesh tessellate(float tolerance) const = 0;
    // Optional: the shape as GLSL for ray-casting backends; nothing (the default) means
    // tessellate(). The viewer draws the shape's bounds and ray-casts each fragment.
    virtual std::optional<ShaderShape> shaderShape() const { return std::nullopt; }
    // Optional: triangles for this view, within view.pixelError pixels of the true surface on
    // screen (level of detail for huge shapes, e.g. a terrain's quadtree), in pieces (ViewPieces).
    // Empty (the default) means "no view-dependent form": the backend uses tessellate(), and
    // it also draws that into shadow maps and other views that are not the camera's. Backends
    // call it from one thread whenever the view changes; a piece that stays must come back as
    // the same pointer (the one place a shape may keep a cache, guarded for its own thread
    // safety), so that only new pieces are uploaded. The pieces must fit together without
    // cracks and use intersect()'s uv parameterisation.
    virtual ViewPieces viewTessellation(const ShapeView&) const { return {}; }
};

// Optional GLSL that computes a Diffuse or Glossy preview's base colour per fragment, for
// materials whose colour depends on where the surface is (e.g. terrain coloured by altitude).
// `source` is GLSL 3.30 without #version defining
//     vec3 materialColor(vec3 worldPosition, vec3 shadingNormal, vec2 uv, vec3 textureColor);
// (shadingNormal: unit, world space, turned towards the viewer; textureColor: the preview's
// `color` sampled at uv) and may read `parameters` as materialParameters[0 .. kMaxParameters - 1].
// Materials of one type share `source` (the backend compiles one program per distinct
// source); only `parameters` differ. See docs/plugins.md.
struct MaterialShader {
    static constexpr std::size_t kMaxParameters = 32;
    std::string source;
    std::vector<float> parameters;  // at most kMaxParameters
};

// What a material gives a rasterizer beyond its preview(): per-fragment colour in GLSL.
class ENGINE_API RasterMaterial {
public:
    // Its entry in the plugin's interface versions (ENGINE_RASTER_MATERIAL_INTERFACE_VERSION):
    // a plugin with materials that implement it declares registrar.uses<engine::RasterMaterial>().
    static constexpr const char* kInterface = "raster.material";
    virtual ~RasterMaterial();
    // Used with preview() when that is Diffuse or Glossy.
    virtual MaterialShader previewShader() const = 0;
};

// The rest form of a skinned mesh, which a rasterizer uploads once and skins in its vertex
// shader: every shape one deforming geometry evaluates to shares it (the same pointer), and
// only the palette (RasterSkin::skinPalette) changes between them.
struct SkinnedMeshRest {
    // Rest (bind-space) positions and normals, with the indices, uvs and face materials every
    // posed shape has: what triangles() holds once skinned. Without normals the rasterizer
    // shades each posed triangle with its face normal, as it does triangles() without them.
    TriangleMesh mesh;
    std::vector<glm::u16vec4> joints;  // per vertex: four entries of the palette
    std::vector<glm::vec4> weights;    // per vertex: their weights, summing to 1
    std::size_t paletteSize = 0;       // every joint index is below it
};

// A deforming triangle shape a rasterizer may skin on the GPU (linear blend skinning with
// four influences) instead of drawing triangles(), and the skeleton it is posed by, for an
// overlay. The shape's triangles() stay what every backend without this extension draws,
// computed by the same formula:
//
//     C = sum_i weights[v][i] * palette[joints[v][i]]        (the blended matrix)
//     position' = C * position
//     normal'   = sign(det C) * normalize(cofactor(mat3(C)) * normal)   (the inverse
//                 transpose up to scale; a collapsed C with no cofactor keeps the rest normal)
//
// A shape that implements it should make its triangles() lazily (when a backend first asks),
// so that a rasterizer skinning on the GPU costs the CPU only the palette.
class ENGINE_API RasterSkin {
public:
    // Its entry in the plugin's interface versions (ENGINE_RASTER_SKIN_INTERFACE_VERSION): a
    // plugin with shapes that implement it declares registrar.uses<engine::RasterSkin>().
    static constexpr const char* kInterface = "raster.skin";
    virtual ~RasterSkin();

    // The rest mesh and its influences, or null when this shape is not GPU-skinnable (the
    // backend then draws triangles()). Must be the same pointer for every shape of one
    // Shape::topologyId().
    virtual std::shared_ptr<const SkinnedMeshRest> skinRest() const = 0;
    // The skinning matrices at this shape's time (rest space to the shape's local space),
    // skinRest()->paletteSize of them.
    virtual std::span<const glm::mat4> skinPalette() const = 0;
    // The posed skeleton in the shape's local space, for a skeleton overlay: each joint's
    // position and its parent's index (-1 for a root; parents come before their children).
    virtual std::span<const glm::vec3> jointPositions() const = 0;
    virtual std::span<const int> jointParents() const = 0;
};

// The extensions of an object, or null when it does not implement them: a dynamic_cast,
// cheap next to what a backend does with the answer (once per shape or material slot).
inline const RasterShape* rasterShape(const Shape& shape) { return dynamic_cast<const RasterShape*>(&shape); }
inline const RasterMaterial* rasterMaterial(const Material& material) { return dynamic_cast<const RasterMaterial*>(&material); }
inline const RasterSkin* rasterSkin(const Shape& shape) { return dynamic_cast<const RasterSkin*>(&shape); }

}  // namespace engine

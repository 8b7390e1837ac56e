#pragma once

// A triangle mesh's buffers on the GPU: a vertex buffer of positions and normals (what a
// deforming shape changes), one of uvs, and an index buffer ordered by material slot.

#include "engine_gl/gl.h"
#include "engine_gl/shader.h"

#include <engine/geometry.h>
#include <engine/raster.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace engine::gl {

struct LineVertex {
    glm::vec3 position;
    glm::vec3 color;
};

// Sets attributes 0 (position) and 1 (colour) of the bound vertex array to LineVertex.
void lineVertexLayout();

// The vertex attribute of a mesh's colours (TriangleMesh::colors; scene.vert.glsl's inColor).
// A mesh without colours leaves it disabled, and drawing sets its constant value to white
// (useWhiteWhereMeshesHaveNoColors).
constexpr GLuint kColorAttribute = 7;
void useWhiteWhereMeshesHaveNoColors();

// The faces of one material slot: a range of the index buffer.
struct SlotRange {
    std::uint32_t slot = 0;
    GLsizei first = 0;
    GLsizei count = 0;
};

// Holding the Shape keeps its address from being reused by a different shape while a cache
// is keyed by it.
struct GpuMesh {
    std::shared_ptr<const Shape> shape;
    GLuint vao = 0, surfaceBuffer = 0, uvBuffer = 0, indexBuffer = 0;
    GLuint colorBuffer = 0;  // TriangleMesh::colors at attribute kColorAttribute; 0 if the mesh has none
    std::size_t vertices = 0;  // in each vertex buffer
    std::vector<SlotRange> slots;
    std::size_t triangles = 0;
    glm::vec3 firstFaceNormal{0.0f, 0.0f, 1.0f};  // local; the front of area-light surfaces
    // Normal lines, made when first shown.
    GLuint normalVao = 0, normalBuffer = 0;
    GLsizei normalVertices = 0;
    std::uint64_t lastUsed = 0;
    float diagonal = 1.0f;
    Bounds3 bounds;  // local
    // A view piece (RasterShape::viewTessellation): the mesh these buffers hold, kept alive so that
    // the cache keyed by its address stays right.
    std::shared_ptr<const TriangleMesh> piece;
    // The shadow caster of a shape with level of detail: its tolerance, local units.
    float casterTolerance = 0.0f;
    // A mesh skinned on the GPU (engine::RasterSkin): the rest mesh the vertex buffers hold,
    // the buffer of its joints and weights (attributes 3 and 4), and the palette's texture
    // buffer, the one thing a new pose uploads. Null and 0 for meshes drawn as they are.
    std::shared_ptr<const SkinnedMeshRest> skinRest;
    GLuint influenceBuffer = 0, paletteBuffer = 0, paletteTexture = 0;

    void release() const;
    // Draws every triangle (the vertex array bound).
    void drawAll() const;
};

// The rasterizer extension of a shape without triangles(). A shape with neither cannot be
// drawn: throws engine::Error naming its type and this backend.
const RasterShape& rasterExtension(const Shape& shape);

// Uploads `mesh` as `shape`'s buffers.
GpuMesh uploadMesh(const std::shared_ptr<const Shape>& shape, const TriangleMesh& mesh);

// Makes gpu `shape`'s buffers by re-uploading only the positions and normals of `mesh` into
// them, for a deforming shape whose earlier form gpu holds (the same Shape::topologyId()).
// False, with nothing changed, if the mesh does not have gpu's vertex and triangle counts
// (a shape that broke the topologyId contract): it then needs a full upload.
bool updateMeshVertices(GpuMesh& gpu, const std::shared_ptr<const Shape>& shape, const TriangleMesh& mesh);

// Uploads the rest mesh of a shape skinned on the GPU (skin.skinRest(), not null), its joints
// and weights, and its palette. Throws engine::Error if the rest mesh's influences do not
// fit it (sizes, joint indices) or the palette is past what the context can hold.
GpuMesh uploadSkinnedMesh(const std::shared_ptr<const Shape>& shape, const RasterSkin& skin);

// Makes gpu `shape`'s buffers by uploading only its palette, for a shape of the deforming
// geometry whose earlier pose gpu holds. False, with nothing changed, if gpu holds another
// rest mesh (or none): it then needs a full upload.
bool updateSkinPalette(GpuMesh& gpu, const std::shared_ptr<const Shape>& shape, const RasterSkin& skin);

// The texture unit skinning.glsl's palette is read from: none of a program's other samplers use it.
inline constexpr GLint kSkinPaletteUnit = 4;

// Sets a program of skinning.glsl for drawing gpu: whether it is skinned (and, without vertex
// normals, shaded with its posed face normals), and its palette on kSkinPaletteUnit. Every
// draw of a mesh with such a program calls it.
void bindSkin(const ShaderProgram& program, const GpuMesh& gpu);

// Makes gpu's normal lines (a short line along each vertex normal, or each face's for flat
// meshes) unless it has them.
void buildNormalLines(GpuMesh& gpu);

}  // namespace engine::gl

#pragma once

// The triangles the GPU holds for the scene's shapes: one mesh per Shape (its triangles(),
// else its tessellation, or the rest mesh of a shape skinned on the GPU; a deforming shape's
// new Shape takes over the buffers of the one with its topologyId() and re-uploads only
// positions and normals, or only the palette), and for shapes with level of detail (RasterShape::viewTessellation) the
// pieces each instance's view selects, with their shape's view-independent mesh kept as its
// shadow caster.

#include "frame.h"
#include "gpu_mesh.h"
#include "raycast_shapes.h"

#include <engine/scene.h>

#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace engine::gl {

class MeshCache {
public:
    // Counts its uploads and view changes in `stats`; skips the shapes `raycast` draws.
    MeshCache(FrameStats& stats, RaycastShapes& raycast) : stats_(stats), raycast_(raycast) {}
    ~MeshCache();
    MeshCache(const MeshCache&) = delete;
    MeshCache& operator=(const MeshCache&) = delete;

    void beginFrame(std::uint64_t frame) { frame_ = frame; }
    // The texels across the shadow maps (DrawOptions::shadowMapSize), which set the detail of
    // the shadow casters uploaded from then on.
    void setShadowMapSize(int size) { shadowMapSize_ = size; }
    // Whether shapes that offer it (engine::RasterSkin) are skinned on the GPU
    // (DrawOptions::gpuSkinning); else their triangles() are drawn.
    void setGpuSkinning(bool on) { gpuSkinning_ = on; }

    // The shape's one mesh, uploaded on first use.
    GpuMesh& mesh(const std::shared_ptr<const Shape>& shape);

    // Asks shapes with a view-dependent form for each instance's view of them and uploads the
    // pieces not yet on the GPU. Call once per frame (camera pass or mask) before instanceMeshes.
    void updateViewMeshes(const EvaluatedScene& scene, const FrameCamera& camera, int viewportHeight, const DrawOptions& options);

    // What instance number `index` draws in the camera's passes: its view pieces inside the
    // frustum, nearest first (so that early depth tests spare the shading of what is hidden),
    // or its shape's one mesh. Valid until the next call.
    const std::vector<GpuMesh*>& instanceMeshes(const EvaluatedScene& scene, std::size_t index, const FrameCamera& camera);

    // How much further off the surface an instance looks its shadows up: its own shadow
    // caster's tolerance (world units) when it has one apart from what the camera sees.
    float shadowSlack(const Instance& instance) const;

    // Drops the buffers of shapes the frame no longer uses (animated geometry's old shapes),
    // and of pieces it no longer shows.
    void dropUnused();
    std::size_t residentMeshes() const { return meshes_.size(); }
    std::size_t residentPieces() const { return pieces_.size(); }

private:
    // One instance's view of a shape with a view-dependent form and the pieces it was given
    // (buffers in pieces_).
    struct InstanceView {
        ShapeView view;
        std::vector<GpuMesh*> pieces;
        std::uint64_t lastUsed = 0;
    };

    // A shape with a view-dependent form, or that turned out to have none.
    struct ViewShape {
        std::shared_ptr<const Shape> shape;
        bool hasViewForm = false;  // false: the shape returned no pieces, draw it as any other
        std::map<std::size_t, InstanceView> instances;  // by index in EvaluatedScene::instances
        std::uint64_t lastUsed = 0;
    };

    GpuMesh upload(const std::shared_ptr<const Shape>& shape);
    // The shape's GPU skin when it is to be skinned on the GPU, else null.
    const RasterSkin* gpuSkin(const Shape& shape) const;
    // The buffers of an earlier Shape of `shape`'s deforming geometry (same topologyId()),
    // moved to `shape` with its vertices re-uploaded; null if there are none to take.
    GpuMesh* takeOverDeformed(const std::shared_ptr<const Shape>& shape);
    GpuMesh upload(const std::shared_ptr<const Shape>& shape, const TriangleMesh& mesh);
    GpuMesh uploadShadowCaster(const std::shared_ptr<const Shape>& shape);

    FrameStats& stats_;
    RaycastShapes& raycast_;
    std::unordered_map<const Shape*, GpuMesh> meshes_;
    // The shape whose entry in meshes_ holds each deforming topology's buffers.
    std::unordered_map<std::uint64_t, const Shape*> deforming_;
    std::unordered_map<const Shape*, ViewShape> viewShapes_;
    std::unordered_map<const TriangleMesh*, GpuMesh> pieces_;
    std::vector<GpuMesh*> drawList_;  // instanceMeshes()'s result
    std::uint64_t frame_ = 0;
    int shadowMapSize_ = 1024;
    bool gpuSkinning_ = true;
};

}  // namespace engine::gl

#include "mesh_cache.h"

#include <algorithm>
#include <cmath>

namespace engine::gl {

namespace {

constexpr std::size_t kMaxShadowCasterTriangles = 1000000;

// The view for a shape's level of detail: the eye in its local space, the pixels per local
// unit (the instance's scale included) and the frustum.
ShapeView shapeView(const Instance& instance, const FrameCamera& camera, int viewportHeight, const DrawOptions& options) {
    const glm::mat4 projection = camera.projection();
    ShapeView result;
    const glm::mat4 localFromWorld = glm::inverse(instance.worldFromLocal);
    result.eye = glm::vec3(localFromWorld * camera.worldFromEye[3]);
    const float scale = std::cbrt(std::abs(glm::determinant(glm::mat3(instance.worldFromLocal))));
    result.pixelsPerUnit = 0.5f * float(viewportHeight) * std::abs(projection[1][1]) * scale;
    result.orthographic = projection[3][3] == 1.0f;
    result.pixelError = options.pixelError;
    result.clipFromLocal = camera.clipFromWorld * instance.worldFromLocal;
    result.triangleBudget = options.triangleBudget;
    return result;
}

}  // namespace

MeshCache::~MeshCache() {
    for (auto& [shape, mesh] : meshes_) mesh.release();
    for (auto& [piece, mesh] : pieces_) mesh.release();
}

const RasterSkin* MeshCache::gpuSkin(const Shape& shape) const {
    const RasterSkin* skin = gpuSkinning_ ? rasterSkin(shape) : nullptr;
    return skin && skin->skinRest() ? skin : nullptr;
}

GpuMesh& MeshCache::mesh(const std::shared_ptr<const Shape>& shape) {
    const RasterSkin* skin = gpuSkin(*shape);
    auto it = meshes_.find(shape.get());
    // A shape's mesh stays unless DrawOptions::gpuSkinning changed how it is drawn.
    if (it != meshes_.end() && (it->second.skinRest != nullptr) != (skin != nullptr)) {
        it->second.release();
        meshes_.erase(it);
        it = meshes_.end();
    }
    if (it != meshes_.end()) {
        it->second.lastUsed = frame_;
        return it->second;
    }
    if (GpuMesh* deformed = takeOverDeformed(shape)) return *deformed;
    GpuMesh& gpu = meshes_.emplace(shape.get(), skin ? uploadSkinnedMesh(shape, *skin) : upload(shape)).first->second;
    if (skin) ++stats_.meshUploads;
    gpu.lastUsed = frame_;
    if (const std::uint64_t id = shape->topologyId(); id != 0 && (skin || shape->triangles())) deforming_[id] = shape.get();
    return gpu;
}

GpuMesh* MeshCache::takeOverDeformed(const std::shared_ptr<const Shape>& shape) {
    const std::uint64_t id = shape->topologyId();
    const RasterSkin* skin = gpuSkin(*shape);
    const TriangleMesh* triangles = skin ? nullptr : shape->triangles();
    if (id == 0 || !(skin || triangles)) return nullptr;
    const auto owner = deforming_.find(id);
    if (owner == deforming_.end()) return nullptr;
    const auto previous = meshes_.find(owner->second);
    // Still drawn this frame (the geometry evaluated at two times at once): it keeps them.
    if (previous == meshes_.end() || previous->second.lastUsed == frame_) return nullptr;
    auto node = meshes_.extract(previous);
    // Skinned on the GPU: the new pose is its palette. Else its positions and normals (a mesh
    // that held a skin has no room for them: the shape is then uploaded afresh).
    const bool updated = skin ? updateSkinPalette(node.mapped(), shape, *skin)
                              : !node.mapped().skinRest && updateMeshVertices(node.mapped(), shape, *triangles);
    if (!updated) {
        meshes_.insert(std::move(node));
        return nullptr;
    }
    ++(skin ? stats_.skinPaletteUpdates : stats_.meshVertexUpdates);
    node.key() = shape.get();
    node.mapped().lastUsed = frame_;
    owner->second = shape.get();
    return &meshes_.insert(std::move(node)).position->second;
}

GpuMesh MeshCache::upload(const std::shared_ptr<const Shape>& shape, const TriangleMesh& mesh) {
    GpuMesh gpu = uploadMesh(shape, mesh);
    ++stats_.meshUploads;
    return gpu;
}

GpuMesh MeshCache::upload(const std::shared_ptr<const Shape>& shape) {
    const TriangleMesh* triangles = shape->triangles();
    if (triangles) return upload(shape, *triangles);
    const auto view = viewShapes_.find(shape.get());
    if (view != viewShapes_.end() && view->second.hasViewForm) return uploadShadowCaster(shape);
    return upload(shape, rasterExtension(*shape).tessellate(tessellationTolerance(shape->bounds())));
}

// A shape with level of detail shows the camera its view pieces: its one mesh is drawn only
// into the shadow maps. There a texel (about the diagonal over the map's size for a
// directional light) is all the detail that shows, and the mesh must stay small enough to
// redraw into every layer when a light moves: the finest tolerance, halving from a coarse
// one, whose mesh has at most kMaxShadowCasterTriangles. Surfaces that receive shadows from
// it look their shadow up that tolerance further off the surface (shadowSlack).
GpuMesh MeshCache::uploadShadowCaster(const std::shared_ptr<const Shape>& shape) {
    const RasterShape& raster = rasterExtension(*shape);
    const Bounds3 bounds = shape->bounds();
    const float diagonal = bounds.empty() ? 1.0f : glm::length(bounds.extent());
    const float finest = std::max(tessellationTolerance(bounds), diagonal / float(std::max(shadowMapSize_, 1)));
    float tolerance = std::max(finest, diagonal / 16.0f);
    TriangleMesh caster = raster.tessellate(tolerance);
    while (tolerance > finest) {
        const float finer = std::max(0.5f * tolerance, finest);
        TriangleMesh candidate = raster.tessellate(finer);
        if (candidate.triangleCount() > kMaxShadowCasterTriangles) break;
        caster = std::move(candidate);
        tolerance = finer;
    }
    GpuMesh gpu = upload(shape, caster);
    gpu.casterTolerance = tolerance;
    return gpu;
}

void MeshCache::updateViewMeshes(const EvaluatedScene& scene, const FrameCamera& camera, int viewportHeight,
                                 const DrawOptions& options) {
    for (std::size_t index = 0; index < scene.instances.size(); ++index) {
        const Instance& instance = scene.instances[index];
        const Shape* shape = instance.shape.get();
        if (raycast_.find(instance.shape) || gpuSkin(*shape) || shape->triangles()) continue;
        const RasterShape& raster = rasterExtension(*shape);  // or the error, at first sight
        auto [it, isNew] = viewShapes_.try_emplace(shape);
        ViewShape& entry = it->second;
        entry.lastUsed = frame_;
        if (isNew) entry.shape = instance.shape;
        else if (!entry.hasViewForm) continue;
        const ShapeView view = shapeView(instance, camera, viewportHeight, options);
        auto [seen, firstTime] = entry.instances.try_emplace(index);
        InstanceView& instanceView = seen->second;
        if (firstTime || !(instanceView.view == view)) {
            const ViewPieces viewPieces = raster.viewTessellation(view);
            if (isNew && viewPieces.empty()) {
                entry.instances.clear();  // no view-dependent form: drawn as any shape
                continue;
            }
            entry.hasViewForm = true;
            instanceView.view = view;
            std::vector<GpuMesh*> resident;
            resident.reserve(viewPieces.size());
            for (const std::shared_ptr<const TriangleMesh>& piece : viewPieces) {
                auto found = pieces_.find(piece.get());
                if (found == pieces_.end()) {
                    GpuMesh gpu = upload(instance.shape, *piece);
                    gpu.piece = piece;
                    found = pieces_.emplace(piece.get(), std::move(gpu)).first;
                }
                resident.push_back(&found->second);
            }
            if (resident != instanceView.pieces) ++stats_.viewMeshUpdates;
            instanceView.pieces = std::move(resident);
        }
        instanceView.lastUsed = frame_;
        for (GpuMesh* piece : instanceView.pieces) piece->lastUsed = frame_;
        // Its view-independent mesh, drawn into the shadow maps, stays while the shape does.
        if (const auto caster = meshes_.find(shape); caster != meshes_.end()) caster->second.lastUsed = frame_;
    }
}

const std::vector<GpuMesh*>& MeshCache::instanceMeshes(const EvaluatedScene& scene, std::size_t index, const FrameCamera& camera) {
    const Instance& instance = scene.instances[index];
    drawList_.clear();
    const InstanceView* view = nullptr;
    if (const auto shape = viewShapes_.find(instance.shape.get()); shape != viewShapes_.end() && shape->second.hasViewForm)
        if (const auto found = shape->second.instances.find(index); found != shape->second.instances.end()) view = &found->second;
    if (!view) {
        drawList_.push_back(&mesh(instance.shape));
        return drawList_;
    }
    const glm::mat4 clipFromLocal = camera.clipFromWorld * instance.worldFromLocal;
    const glm::vec3 localEye = glm::vec3(glm::inverse(instance.worldFromLocal) * glm::vec4(camera.eye(), 1.0f));
    std::vector<std::pair<float, GpuMesh*>> visible;
    for (GpuMesh* piece : view->pieces) {
        if (outsideClipVolume(piece->bounds, clipFromLocal)) {
            ++stats_.viewPiecesCulled;
            continue;
        }
        const glm::vec3 nearest = glm::clamp(localEye, piece->bounds.lower, piece->bounds.upper);
        visible.emplace_back(glm::length(nearest - localEye), piece);
    }
    std::stable_sort(visible.begin(), visible.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& entry : visible) drawList_.push_back(entry.second);
    stats_.viewPiecesDrawn += visible.size();
    return drawList_;
}

float MeshCache::shadowSlack(const Instance& instance) const {
    const auto it = meshes_.find(instance.shape.get());
    if (it == meshes_.end() || it->second.casterTolerance == 0.0f) return 0.0f;
    return it->second.casterTolerance * std::cbrt(std::abs(glm::determinant(glm::mat3(instance.worldFromLocal))));
}

void MeshCache::dropUnused() {
    const auto nothing = [](const auto&) {};
    gl::dropUnused(meshes_, frame_, [](const GpuMesh& gpu) { gpu.release(); });
    std::erase_if(deforming_, [&](const auto& entry) { return !meshes_.contains(entry.second); });
    gl::dropUnused(viewShapes_, frame_, nothing);
    // Views of instances gone (their pieces may be released below).
    for (auto& [shape, entry] : viewShapes_) gl::dropUnused(entry.instances, frame_, nothing);
    // A piece stays while a selection holds it; the shape caches dropped ones itself.
    gl::dropUnused(pieces_, frame_, [](const GpuMesh& gpu) { gpu.release(); });
}

}  // namespace engine::gl

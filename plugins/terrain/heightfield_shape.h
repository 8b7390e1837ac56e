#pragma once

// The height field as a procedural shape ("representation": "heightfield"): Embree sees one
// user primitive per tile of kTileCells x kTileCells cells, bounded by the tile's lowest and
// highest height, and intersect() walks the ray through the tile's cells (a 2D DDA), testing
// the same two triangles per cell that the mesh has. About 4 bytes per height instead of the
// about 220 bytes per height of a triangle mesh with its Embree BVH (docs/benchmarks.md).
//
// tessellate(tolerance) gives the LOD quadtree's patches within `tolerance` of every height,
// so backends without ray casting (the viewer) draw a mesh whose size follows the tolerance.

#include "lod.h"
#include "surface.h"

#include <engine/geometry.h>
#include <engine/raster.h>

#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace terrain {

class HeightFieldShape final : public engine::Shape, public engine::RasterShape {
public:
    static constexpr int kTileCells = 16;
    // Cap on tessellate(): a tolerance so small that the mesh would exceed this many triangles
    // gives the full-resolution patches of the largest error that fits.
    static constexpr std::size_t kMaxTessellatedTriangles = std::size_t(1) << 25;
    // Patch meshes viewTessellation keeps beyond twice those in use (about 70 KB each).
    static constexpr std::size_t kMinCachedPatches = 1024;

    explicit HeightFieldShape(Surface surface);

    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint32_t primitiveCount() const override { return std::uint32_t(tiles_ * tiles_); }
    engine::Bounds3 primitiveBounds(std::uint32_t primitive) const override;
    bool intersect(const engine::Ray& ray, std::uint32_t primitive, engine::ShapeHit& hit) const override;
    bool occluded(const engine::Ray& ray, std::uint32_t primitive) const override;
    engine::TriangleMesh tessellate(float tolerance) const override;
    // The LOD quadtree's selection for the view (TerrainLod::select), balanced and stitched,
    // one piece per patch. Patches are cached: one selected again gives the same piece.
    engine::ViewPieces viewTessellation(const engine::ShapeView& view) const override;

    const TerrainLod& lod() const { return lod_; }

private:
    // Nearest hit in the tile; fills hit if `hit` is not null, else returns at the first.
    bool trace(const engine::Ray& ray, std::uint32_t primitive, engine::ShapeHit* hit) const;

    Surface surface_;
    TerrainLod lod_;
    int tileCells_;
    int tiles_;  // per side
    std::vector<float> tileLow_, tileHigh_;
    engine::Bounds3 bounds_;

    // viewTessellation's patch meshes by patch (level, x, y, stitch), with the call that last
    // used each. The viewer's thread only; the mutex keeps concurrent callers safe all the same.
    struct CachedPatch {
        std::shared_ptr<const engine::TriangleMesh> mesh;
        std::uint64_t lastUsed = 0;
    };
    mutable std::mutex viewMutex_;
    mutable std::unordered_map<std::uint64_t, CachedPatch> patchCache_;
    mutable std::uint64_t viewCalls_ = 0;
};

}  // namespace terrain

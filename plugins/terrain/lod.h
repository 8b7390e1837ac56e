#pragma once

// Level of detail for large terrains: a quadtree of square patches, each a regular grid of
// kPatchCells x kPatchCells cells taken from the height grid at a stride of 2^(depth - level)
// (the root covers the whole terrain coarsely, the leaves are full resolution).
//
// Selection refines the tree from the root, always splitting the node whose error projected
// to the screen is largest, while that error exceeds a pixel threshold (or, camera-free,
// while its error exceeds a distance) and the triangle budget allows. Nodes wholly outside
// the view's frustum are not refined: nobody sees their detail.
// The selected patches are then balanced so that neighbours differ by at most one level, and
// a patch next to a coarser neighbour is stitched: on that side every odd vertex is collapsed
// onto the even vertex before it, so both patches have exactly the same vertices and
// segments along their shared side. The union of the patches is watertight, without
// T-junctions.
//
// Each node's error is exact and covers stitching: the largest vertical distance between the
// full-resolution heights and any triangle the patch can have, in any of its 16 stitching
// configurations, made monotone (a node's error is at least its children's). Every height of
// the grid therefore lies within a selected patch's error of the mesh drawn.
//
// Meant for the OpenGL viewer: select() per view, patchMesh() per patch (cacheable by
// level, x, y and stitch mask). Terrain shapes use selectByError() for tessellate().

#include "surface.h"

#include <engine/geometry.h>
#include <engine/raster.h>

#include <cstdint>
#include <vector>

namespace terrain {

// Sides of a patch, as bits of Patch::stitch.
enum PatchSide : std::uint8_t { kLowX = 1, kHighX = 2, kLowY = 4, kHighY = 8 };

struct Patch {
    int level = 0;  // 0 = root
    int x = 0, y = 0;  // node index within the level, 0 .. 2^level - 1
    std::uint8_t stitch = 0;  // sides facing a coarser neighbour
};

class TerrainLod {
public:
    static constexpr int kPatchCells = 32;

    // Builds the error and bounds hierarchy. Grids smaller than a patch make a single-level tree.
    explicit TerrainLod(const Surface& surface);

    int depth() const { return depth_; }  // level of the full-resolution leaves
    int patchCells() const { return patchCells_; }
    int stride(int level) const { return 1 << (depth_ - level); }  // grid points between vertices
    float nodeError(int level, int x, int y) const { return errors_[offset(level, x, y)]; }
    engine::Bounds3 nodeBounds(int level, int x, int y) const;
    // The node's error in pixels for this view (perspective: infinite when the eye is inside
    // its bounds; 0 when the bounds are outside view.clipFromLocal).
    float screenError(int level, int x, int y, const engine::ShapeView& view) const;

    // Patches for a view: split while screenError > view.pixelError, worst first, within
    // view.triangleBudget (before balancing, which can add a few patches).
    std::vector<Patch> select(const engine::ShapeView& view) const;
    // Patches whose error is at most `tolerance` metres (camera-free, for tessellate()).
    std::vector<Patch> selectByError(float tolerance) const;
    // Triangles of a patch before stitching (stitching removes one per collapsed vertex).
    std::size_t patchTriangleCount() const { return 2 * std::size_t(patchCells_) * std::size_t(patchCells_); }

    // One patch's triangles (local space, smooth normals, the terrain's uvs).
    engine::TriangleMesh patchMesh(const Patch& patch) const;
    // All patches in one mesh (vertices are not shared between patches).
    engine::TriangleMesh mesh(const std::vector<Patch>& patches) const;

    // Triangles of one patch as vertex coordinates (i, j) in 0..patchCells, for a stitch mask.
    struct LocalTriangle {
        std::uint16_t i[3], j[3];
    };
    std::vector<LocalTriangle> patchTriangles(std::uint8_t stitch) const;

private:
    std::size_t offset(int level, int x, int y) const {
        return levelOffsets_[std::size_t(level)] + std::size_t(y) * (std::size_t(1) << level) + std::size_t(x);
    }
    // Splits coarse patches until neighbours differ by at most one level, then sets the
    // stitch masks.
    std::vector<Patch> balance(std::vector<Patch> leaves) const;
    // Refines worst first while priority(node) > threshold and at most maxPatches leaves
    // result (0: no limit).
    template <class Priority>
    std::vector<Patch> selectWith(const Priority& priority, float threshold, std::size_t maxPatches) const;

    Surface surface_;
    int depth_ = 0;
    int patchCells_ = kPatchCells;
    std::vector<std::size_t> levelOffsets_;
    std::vector<float> errors_;
    std::vector<float> minHeights_, maxHeights_;
};

}  // namespace terrain

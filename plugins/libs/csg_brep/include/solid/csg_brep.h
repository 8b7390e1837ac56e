#pragma once

// From a CSG tree (csg::Solid, see docs/csg.md) to its boundary representation, and the
// hybrid solid that keeps the tree with its derived B-rep and level set (docs/solid-modelling.md).
//
//   exact      every leaf is a box or a half-space: the tree is evaluated with CGAL's
//              corefinement booleans on exact-arithmetic meshes; the result's coplanar
//              triangles merge into polygonal faces with holes. No approximation.
//   level set  any tree: its distance bound is sampled into an OpenVDB narrow band and the
//              zero isosurface meshed (volumeToMesh); the mesh's distance to the exact CSG
//              surface is measured and reported.
// Each triangle gets the material slot of the CSG surface it lies on (found by a short ray
// into the solid along its normal), as the ray tracer would report it.
//
// Target `csg_brep` (links csg_core, brep, levelset and CGAL).

#include <solid/brep.h>
#include <solid/level_set.h>
#include <solid/mesh.h>

#include <csg/solid.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace solid {

enum class BrepMethod : std::uint8_t { Auto, Exact, LevelSet };
const char* brepMethodName(BrepMethod method);

struct CsgBrepOptions {
    BrepMethod method = BrepMethod::Auto;  // Auto: exact when polyhedral()
    // Level-set voxel size, in solid units. If 0: tolerance, if that is positive (the mesh's
    // deviation is then typically well under it on smooth parts and about it at sharp
    // edges); else the bounds' longest side / resolution.
    double voxelSize = 0.0;
    double tolerance = 0.0;
    int resolution = 96;
    double adaptivity = 0.0;  // volumeToMesh's, in [0, 1]
};

// The mesh's distance to the exact CSG surface, sampled at every mesh point: the distance
// along the point's normal to the nearest surface crossing of the tree's ray spans.
struct Deviation {
    double max = 0.0;
    double mean = 0.0;
    std::size_t samples = 0;
};

struct CsgBrep {
    Brep brep;
    Mesh mesh;  // the triangles it was built from, with material slots
    BrepMethod method = BrepMethod::Exact;
    double voxelSize = 0.0;  // level set only
    Deviation deviation;     // zero for the exact method
};

// True if every leaf is a box or a half-space (so the boundary is made of planar faces).
bool polyhedral(const csg::Solid& solid);

// The exact boundary of a polyhedral tree as triangles. Throws engine::Error if the tree has
// a curved primitive, if the result is empty, or if a boolean's result is not manifold (two
// operands touching along an edge or at a point) and so has no valid B-rep.
Mesh exactMesh(const csg::Solid& solid);

// The tree's level set at the given voxel size (the distance bound sampled in the band).
LevelSet levelSetOf(const csg::Solid& solid, double voxelSize, double halfWidth = 3.0);

Deviation surfaceDeviation(const csg::Solid& solid, const Mesh& mesh, double searchDistance);

// Sets mesh.materials from the CSG surface under each triangle: the material of the surface
// crossing nearest to the triangle's centre along its normal, within searchDistance either way
// (0: a small multiple of the tracer's self-hit distance, for meshes on the exact surface; a
// level set's mesh needs about two voxels, the reach of its deviation). A triangle with no
// crossing in reach keeps slot 0.
void assignMaterials(const csg::Solid& solid, Mesh& mesh, double searchDistance = 0.0);

// The B-rep by the chosen method. Throws engine::Error for an empty result (and as exactMesh).
CsgBrep csgToBrep(const csg::Solid& solid, const CsgBrepOptions& options = {});

// The voxel size csgToBrep uses for the level-set method.
double levelSetVoxelSize(const csg::Solid& solid, const CsgBrepOptions& options);

// A solid in the hybrid representation: the CSG tree is the model; the B-rep and the level
// set are derived from it on first use and kept until the tree changes. Replacing the tree
// (an edit) marks both stale; they are rebuilt on their next use. Not thread-safe.
class HybridSolid {
public:
    explicit HybridSolid(std::shared_ptr<const csg::Solid> tree, CsgBrepOptions options = {});

    const csg::Solid& tree() const { return *tree_; }
    void setTree(std::shared_ptr<const csg::Solid> tree);
    void setOptions(const CsgBrepOptions& options);  // also marks the derived forms stale

    const CsgBrep& brep();
    const LevelSet& levelSet();

    bool brepStale() const { return !brep_ || brepRevision_ != revision_; }
    bool levelSetStale() const { return !levelSet_ || levelSetRevision_ != revision_; }
    std::uint64_t revision() const { return revision_; }
    // How many times each derived form was built (for tests and statistics).
    std::size_t brepBuilds() const { return brepBuilds_; }
    std::size_t levelSetBuilds() const { return levelSetBuilds_; }

private:
    std::shared_ptr<const csg::Solid> tree_;
    CsgBrepOptions options_;
    std::uint64_t revision_ = 0;
    std::optional<CsgBrep> brep_;
    std::optional<LevelSet> levelSet_;
    std::uint64_t brepRevision_ = 0, levelSetRevision_ = 0;
    std::size_t brepBuilds_ = 0, levelSetBuilds_ = 0;
};

}  // namespace solid

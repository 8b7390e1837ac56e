// CSG to B-rep by either method, materials and deviation, and the hybrid solid.

#include <solid/csg_brep.h>

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace solid {

const char* brepMethodName(BrepMethod method) {
    switch (method) {
        case BrepMethod::Auto: return "auto";
        case BrepMethod::Exact: return "exact";
        case BrepMethod::LevelSet: return "level-set";
    }
    return "?";
}

bool polyhedral(const csg::Solid& solid) {
    for (const csg::Solid::Leaf& leaf : solid.primitives())
        if (leaf.primitive.kind != csg::PrimitiveKind::Box && leaf.primitive.kind != csg::PrimitiveKind::HalfSpace)
            return false;
    return true;
}

LevelSet levelSetOf(const csg::Solid& solid, double voxelSize, double halfWidth) {
    const csg::Box& b = solid.bounds();
    return LevelSet::fromDistance([&solid](const glm::dvec3& p) { return solid.distanceBound(p); }, b.lower, b.upper,
                                  voxelSize, halfWidth);
}

namespace {

// Area-weighted normals at the mesh's points.
std::vector<glm::dvec3> pointNormals(const Mesh& mesh) {
    std::vector<glm::dvec3> normals(mesh.points.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
        const glm::dvec3 n = glm::cross(mesh.points[b] - mesh.points[a], mesh.points[c] - mesh.points[a]);
        normals[a] += n;
        normals[b] += n;
        normals[c] += n;
    }
    return normals;
}

}  // namespace

Deviation surfaceDeviation(const csg::Solid& solid, const Mesh& mesh, double searchDistance) {
    csg::Workspace workspace;
    workspace.reserve(solid);
    const std::vector<glm::dvec3> normals = pointNormals(mesh);
    Deviation deviation;
    double sum = 0.0;
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const double length = glm::length(normals[i]);
        if (!(length > 0.0)) continue;  // a point no triangle uses
        const glm::dvec3 n = normals[i] / length;
        // The nearest surface crossing along the normal, in both directions.
        double nearest = searchDistance;
        for (const csg::Span& span : solid.spans(mesh.points[i], n, -searchDistance, searchDistance, workspace))
            for (const csg::Boundary* end : {&span.enter, &span.exit})
                if (end->isSurface()) nearest = std::min(nearest, std::abs(end->t));
        deviation.max = std::max(deviation.max, nearest);
        sum += nearest;
        ++deviation.samples;
    }
    deviation.mean = deviation.samples ? sum / double(deviation.samples) : 0.0;
    return deviation;
}

void assignMaterials(const csg::Solid& solid, Mesh& mesh, double searchDistance) {
    csg::Workspace workspace;
    workspace.reserve(solid);
    // Far enough to clear the tracer's self-hit distance, short enough to stay on this side of
    // thin walls.
    const double reach = searchDistance > 0.0 ? searchDistance : 20.0 * solid.selfHitDistance();
    const auto leaves = solid.primitives();
    mesh.materials.assign(mesh.triangleCount(), 0);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::dvec3 &a = mesh.points[mesh.indices[3 * t]], &b = mesh.points[mesh.indices[3 * t + 1]],
                         &c = mesh.points[mesh.indices[3 * t + 2]];
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double length = glm::length(n);
        if (!(length > 0.0)) continue;
        const glm::dvec3 centre = (a + b + c) / 3.0;
        // The spans are the tracer's own (coincident faces already resolved), so the nearest
        // boundary's primitive is the material the ray tracer shows there.
        double nearest = reach;
        for (const csg::Span& span : solid.spans(centre, n / length, -reach, reach, workspace))
            for (const csg::Boundary* end : {&span.enter, &span.exit})
                if (end->isSurface() && std::abs(end->t) <= nearest) {
                    nearest = std::abs(end->t);
                    mesh.materials[t] = leaves[end->primitive].materialSlot;
                }
    }
}

double levelSetVoxelSize(const csg::Solid& solid, const CsgBrepOptions& options) {
    if (options.voxelSize > 0.0) return options.voxelSize;
    if (options.tolerance > 0.0) return options.tolerance;
    if (options.resolution < 4) throw engine::Error("B-rep: the level-set resolution must be at least 4");
    const glm::dvec3 extent = solid.bounds().extent();
    return std::max({extent.x, extent.y, extent.z}) / options.resolution;
}

CsgBrep csgToBrep(const csg::Solid& solid, const CsgBrepOptions& options) {
    CsgBrep result;
    result.method = options.method == BrepMethod::Auto ? (polyhedral(solid) ? BrepMethod::Exact : BrepMethod::LevelSet)
                                                       : options.method;
    if (result.method == BrepMethod::Exact) {
        result.mesh = exactMesh(solid);
    } else {
        result.voxelSize = levelSetVoxelSize(solid, options);
        result.mesh = levelSetOf(solid, result.voxelSize).toMesh(options.adaptivity);
        if (result.mesh.triangleCount() == 0)
            throw engine::Error("level-set B-rep: the solid is empty at voxel size " + std::to_string(result.voxelSize) +
                                " (no surface crosses the grid; is it empty, or thinner than a voxel?)");
    }
    assignMaterials(solid, result.mesh, result.method == BrepMethod::Exact ? 0.0 : 2.0 * result.voxelSize);
    // The exact mesh lies on the CSG surface (to rounding); measuring it too checks that.
    const double reach = result.method == BrepMethod::Exact ? 1e-6 * solid.bounds().diagonal() : 2.0 * result.voxelSize;
    result.deviation = surfaceDeviation(solid, result.mesh, reach);
    result.brep = Brep::fromTriangles(result.mesh.points, result.mesh.indices, result.mesh.materials);
    return result;
}

HybridSolid::HybridSolid(std::shared_ptr<const csg::Solid> tree, CsgBrepOptions options)
    : tree_(std::move(tree)), options_(options) {
    if (!tree_ || !tree_->finalized()) throw engine::Error("hybrid solid: the CSG tree is missing or not finalized");
}

void HybridSolid::setTree(std::shared_ptr<const csg::Solid> tree) {
    if (!tree || !tree->finalized()) throw engine::Error("hybrid solid: the CSG tree is missing or not finalized");
    tree_ = std::move(tree);
    ++revision_;
}

void HybridSolid::setOptions(const CsgBrepOptions& options) {
    options_ = options;
    ++revision_;
}

const CsgBrep& HybridSolid::brep() {
    if (brepStale()) {
        brep_ = csgToBrep(*tree_, options_);
        brepRevision_ = revision_;
        ++brepBuilds_;
    }
    return *brep_;
}

const LevelSet& HybridSolid::levelSet() {
    if (levelSetStale()) {
        levelSet_ = levelSetOf(*tree_, levelSetVoxelSize(*tree_, options_));
        levelSetRevision_ = revision_;
        ++levelSetBuilds_;
    }
    return *levelSet_;
}

}  // namespace solid

// Level sets through OpenVDB: narrow-band sampling of a distance bound, meshing, booleans
// and .vdb files.

#include <solid/level_set.h>

#include <engine/atomic_file.h>
#include <engine/error.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Diagnostics.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <mutex>

namespace solid {

struct LevelSet::Impl {
    openvdb::FloatGrid::Ptr grid;
};

namespace {

// Registers OpenVDB's grid types for file IO, once per process.
void initialiseOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

using Accessor = openvdb::FloatGrid::Accessor;

struct Sampler {
    const LevelSet::DistanceBound& f;
    Accessor accessor;
    double voxel;
    double band;
    openvdb::Coord lo, hi;  // voxels that may hold the band (inclusive)

    // Block of size^3 voxels from `origin`: skipped when the Lipschitz bound keeps all of it
    // out of the band, sampled voxel by voxel when small, subdivided otherwise.
    void block(const openvdb::Coord& origin, int size) {
        for (int axis = 0; axis < 3; ++axis)
            if (origin[axis] > hi[axis] || origin[axis] + size - 1 < lo[axis]) return;
        const double half = 0.5 * (size - 1);
        const glm::dvec3 centre = voxel * (glm::dvec3(origin.x(), origin.y(), origin.z()) + half);
        const double radius = std::sqrt(3.0) * half * voxel;
        if (std::abs(f(centre)) - radius >= band) return;
        if (size <= 4) {
            for (int i = 0; i < size; ++i)
                for (int j = 0; j < size; ++j)
                    for (int k = 0; k < size; ++k) {
                        const openvdb::Coord c = origin.offsetBy(i, j, k);
                        if (c.x() < lo.x() || c.y() < lo.y() || c.z() < lo.z() || c.x() > hi.x() || c.y() > hi.y() ||
                            c.z() > hi.z())
                            continue;
                        const double value = f(voxel * glm::dvec3(c.x(), c.y(), c.z()));
                        if (std::abs(value) < band) accessor.setValue(c, float(value));
                    }
            return;
        }
        const int child = size / 2;
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                for (int k = 0; k < 2; ++k) block(origin.offsetBy(i * child, j * child, k * child), child);
    }
};

openvdb::FloatGrid::Ptr newGrid(double voxelSize, double halfWidth) {
    initialiseOpenVdb();
    // The background is a float: rounded to nearest, background / voxelSize can come out just
    // under halfWidth (0.06f / 0.02 = 2.9999999), and OpenVDB's level-set check then refuses
    // the grid when it is read back. Round up instead.
    float background = float(voxelSize * halfWidth);
    while (double(background) / voxelSize < halfWidth) background = std::nextafter(background, HUGE_VALF);
    openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxelSize));
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setName("surface");
    return grid;
}

void requireSameVoxels(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b) {
    if (a.transform() != b.transform())
        throw engine::Error("level-set boolean: the operands have different voxel sizes (" +
                            std::to_string(a.voxelSize()[0]) + " and " + std::to_string(b.voxelSize()[0]) + ")");
}

}  // namespace

LevelSet::LevelSet() : impl_(std::make_unique<Impl>()) { impl_->grid = newGrid(1.0, 3.0); }
LevelSet::~LevelSet() = default;
LevelSet::LevelSet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LevelSet::LevelSet(const LevelSet& other) : impl_(std::make_unique<Impl>()) { impl_->grid = other.impl_->grid->deepCopy(); }
LevelSet& LevelSet::operator=(const LevelSet& other) {
    if (this != &other) impl_->grid = other.impl_->grid->deepCopy();
    return *this;
}
LevelSet::LevelSet(LevelSet&&) noexcept = default;
LevelSet& LevelSet::operator=(LevelSet&&) noexcept = default;

LevelSet LevelSet::fromDistance(const DistanceBound& f, const glm::dvec3& lower, const glm::dvec3& upper,
                                double voxelSize, double halfWidth, int maxVoxelsPerAxis) {
    if (!(voxelSize > 0.0) || !std::isfinite(voxelSize))
        throw engine::Error("level set: the voxel size must be positive (got " + std::to_string(voxelSize) + ")");
    if (!(halfWidth >= 1.0) || !std::isfinite(halfWidth))
        throw engine::Error("level set: the narrow band's half width must be at least one voxel (got " +
                            std::to_string(halfWidth) + ")");
    for (int axis = 0; axis < 3; ++axis)
        if (!std::isfinite(lower[axis]) || !std::isfinite(upper[axis]) || lower[axis] > upper[axis])
            throw engine::Error("level set: the bounds are empty or not finite");
    const int pad = int(std::ceil(halfWidth)) + 1;
    const glm::dvec3 extent = (upper - lower) / voxelSize;
    for (int axis = 0; axis < 3; ++axis)
        if (extent[axis] + 2 * pad > maxVoxelsPerAxis)
            throw engine::Error("level set: " + std::to_string(long(extent[axis]) + 2 * pad) + " voxels along an axis at voxel size " +
                                std::to_string(voxelSize) + " is more than the limit of " +
                                std::to_string(maxVoxelsPerAxis) + "; choose a larger voxel size");

    openvdb::FloatGrid::Ptr grid = newGrid(voxelSize, halfWidth);
    const openvdb::Coord lo(int(std::floor(lower.x / voxelSize)) - pad, int(std::floor(lower.y / voxelSize)) - pad,
                            int(std::floor(lower.z / voxelSize)) - pad);
    const openvdb::Coord hi(int(std::ceil(upper.x / voxelSize)) + pad, int(std::ceil(upper.y / voxelSize)) + pad,
                            int(std::ceil(upper.z / voxelSize)) + pad);
    int size = 1;
    while (size < hi.x() - lo.x() + 1 || size < hi.y() - lo.y() + 1 || size < hi.z() - lo.z() + 1) size *= 2;
    Sampler sampler{f, grid->getAccessor(), voxelSize, voxelSize * halfWidth, lo, hi};
    sampler.block(lo, size);
    // Voxels and tiles outside the band take the sign of the band next to them.
    openvdb::tools::signedFloodFill(grid->tree());
    openvdb::tools::pruneLevelSet(grid->tree());
    auto impl = std::make_unique<Impl>();
    impl->grid = grid;
    return LevelSet(std::move(impl));
}

LevelSet LevelSet::fromMesh(const Mesh& mesh, double voxelSize, double halfWidth) {
    if (!(voxelSize > 0.0)) throw engine::Error("level set: the voxel size must be positive");
    initialiseOpenVdb();
    std::vector<openvdb::Vec3s> points;
    points.reserve(mesh.points.size());
    for (const glm::dvec3& p : mesh.points) points.emplace_back(float(p.x), float(p.y), float(p.z));
    std::vector<openvdb::Vec3I> triangles;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
        if (a >= points.size() || b >= points.size() || c >= points.size())
            throw engine::Error("level set from mesh: triangle " + std::to_string(t) + " names a point that does not exist");
        triangles.emplace_back(a, b, c);
    }
    const auto transform = openvdb::math::Transform::createLinearTransform(voxelSize);
    auto impl = std::make_unique<Impl>();
    impl->grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*transform, points, triangles, float(halfWidth));
    impl->grid->setName("surface");
    return LevelSet(std::move(impl));
}

LevelSet LevelSet::read(const std::filesystem::path& path, const std::string& gridName) {
    initialiseOpenVdb();
    openvdb::GridPtrVecPtr grids;
    try {
        openvdb::io::File file(path.string());
        file.open();
        grids = file.getGrids();
        file.close();
    } catch (const openvdb::Exception& e) {
        throw engine::Error(path.string() + ": cannot read as an OpenVDB file: " + e.what());
    }
    openvdb::GridBase::Ptr chosen;
    std::string found;
    for (const openvdb::GridBase::Ptr& grid : *grids) {
        found += (found.empty() ? "" : ", ") + ("'" + grid->getName() + "' (" +
                                                openvdb::GridBase::gridClassToString(grid->getGridClass()) + ", " +
                                                grid->valueType() + ")");
        if (gridName.empty() ? grid->getGridClass() == openvdb::GRID_LEVEL_SET && !chosen : grid->getName() == gridName)
            chosen = grid;
    }
    if (!chosen) {
        const std::string what = gridName.empty() ? "no level-set grid" : "no grid named '" + gridName + "'";
        throw engine::Error(path.string() + ": " + what + " (the file holds " + (found.empty() ? "no grids" : found) + ")");
    }
    const std::string name = path.string() + ": grid '" + chosen->getName() + "'";
    if (chosen->getGridClass() != openvdb::GRID_LEVEL_SET)
        throw engine::Error(name + " is not a level set: its class is " +
                            openvdb::GridBase::gridClassToString(chosen->getGridClass()));
    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(chosen);
    if (!grid) throw engine::Error(name + " is not a level set: its values are " + chosen->valueType() + ", not float");
    // OpenVDB's level-set tests 1-8 (type, class, uniform voxels, background, no active tiles,
    // finite values, values within the band, inactive values at +-background). The ninth,
    // |gradient| near 1, is left out: a level set sampled from a CSG distance bound (or any
    // Lipschitz bound that is not an exact distance) is a valid level set but fails it.
    const std::string problem = openvdb::tools::checkLevelSet(*grid, 8);
    if (!problem.empty()) throw engine::Error(name + " is not a valid level set: " + problem);
    auto impl = std::make_unique<Impl>();
    impl->grid = grid;
    return LevelSet(std::move(impl));
}

void LevelSet::write(const std::filesystem::path& path, Grids grids) const {
    openvdb::GridPtrVec out;
    if (grids != Grids::FogVolume) {
        openvdb::FloatGrid::Ptr surface = impl_->grid->deepCopy();
        surface->setName("surface");
        out.push_back(surface);
    }
    if (grids != Grids::LevelSet) {
        openvdb::FloatGrid::Ptr density = impl_->grid->deepCopy();
        openvdb::tools::sdfToFogVolume(*density);
        density->setName("density");
        out.push_back(density);
    }
    engine::writeAtomically(path, [&](const std::filesystem::path& temporary) {
        try {
            openvdb::io::File file(temporary.string());
            file.write(out);
            file.close();
        } catch (const openvdb::Exception& e) {
            throw engine::Error(path.string() + ": cannot write the OpenVDB file: " + e.what());
        }
    });
}

Mesh LevelSet::toMesh(double adaptivity, double isovalue) const {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*impl_->grid, points, triangles, quads, isovalue, adaptivity);
    Mesh mesh;
    mesh.points.reserve(points.size());
    for (const openvdb::Vec3s& p : points) mesh.points.emplace_back(p.x(), p.y(), p.z());
    mesh.indices.reserve(3 * triangles.size() + 6 * quads.size());
    for (const openvdb::Vec3I& t : triangles) mesh.indices.insert(mesh.indices.end(), {t[0], t[1], t[2]});
    // Split each quad along its shorter diagonal: the other one can leave a sliver with
    // three nearly collinear corners, whose plane is ill-defined.
    for (const openvdb::Vec4I& q : quads) {
        const auto& p = mesh.points;
        if (glm::distance(p[q[0]], p[q[2]]) <= glm::distance(p[q[1]], p[q[3]]))
            mesh.indices.insert(mesh.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        else
            mesh.indices.insert(mesh.indices.end(), {q[0], q[1], q[3], q[1], q[2], q[3]});
    }
    // Face the triangles outwards: the enclosed volume of a solid's surface is positive.
    double signedVolume = 0.0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::dvec3& a = mesh.points[mesh.indices[3 * t]];
        signedVolume += glm::dot(a, glm::cross(mesh.points[mesh.indices[3 * t + 1]], mesh.points[mesh.indices[3 * t + 2]]));
    }
    if (signedVolume < 0.0)
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
    return mesh;
}

LevelSet LevelSet::unite(const LevelSet& other) const {
    requireSameVoxels(*impl_->grid, *other.impl_->grid);
    LevelSet a(*this), b(other);
    openvdb::tools::csgUnion(*a.impl_->grid, *b.impl_->grid);
    return a;
}

LevelSet LevelSet::intersect(const LevelSet& other) const {
    requireSameVoxels(*impl_->grid, *other.impl_->grid);
    LevelSet a(*this), b(other);
    openvdb::tools::csgIntersection(*a.impl_->grid, *b.impl_->grid);
    return a;
}

LevelSet LevelSet::subtract(const LevelSet& other) const {
    requireSameVoxels(*impl_->grid, *other.impl_->grid);
    LevelSet a(*this), b(other);
    openvdb::tools::csgDifference(*a.impl_->grid, *b.impl_->grid);
    return a;
}

double LevelSet::voxelSize() const { return impl_->grid->voxelSize()[0]; }
double LevelSet::halfWidth() const { return impl_->grid->background() / voxelSize(); }
std::size_t LevelSet::activeVoxelCount() const { return std::size_t(impl_->grid->activeVoxelCount()); }
bool LevelSet::empty() const { return impl_->grid->activeVoxelCount() == 0; }

double LevelSet::valueAt(const glm::dvec3& p) const {
    const openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*impl_->grid);
    return sampler.wsSample(openvdb::Vec3d(p.x, p.y, p.z));
}

}  // namespace solid

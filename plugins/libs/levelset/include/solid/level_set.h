#pragma once

// Spatial enumeration of a solid: an OpenVDB level set, a sparse grid of signed distances
// (negative inside) stored only in a narrow band of voxels around the surface; the space
// farther in or out is summarised by tiles of -background / +background.
//
// Target `levelset`; the header keeps OpenVDB out of its users (the grid is held behind a
// pointer to an implementation).

#include <solid/mesh.h>

#include <glm/glm.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace solid {

class LevelSet {
public:
    // A signed-distance bound: negative inside, positive outside, and 1-Lipschitz (|f(p)| is
    // at most the distance from p to the surface), as csg::Solid::distanceBound is.
    using DistanceBound = std::function<double(const glm::dvec3&)>;

    // Samples f at the centres of voxels of size voxelSize (voxel i at i * voxelSize) within
    // halfWidth voxels of the surface, inside the box [lower, upper] grown by the band. Blocks
    // of voxels that the Lipschitz bound proves to be outside the band are skipped, so the
    // cost grows with the surface area, not the volume. Throws engine::Error if voxelSize or
    // halfWidth is not positive, the box is empty or not finite, or the grid would exceed
    // maxVoxelsPerAxis along an axis.
    static LevelSet fromDistance(const DistanceBound& f, const glm::dvec3& lower, const glm::dvec3& upper,
                                 double voxelSize, double halfWidth = 3.0, int maxVoxelsPerAxis = 4096);
    // The level set of a closed triangle mesh (openvdb::tools::meshToLevelSet).
    static LevelSet fromMesh(const Mesh& mesh, double voxelSize, double halfWidth = 3.0);

    // Reads a level set from a .vdb file: the grid named `gridName`, or, if it is empty, the
    // first grid of class level set. Throws engine::Error naming the file if it cannot be
    // read, if the grid is missing, or if the grid is not a float level set (a fog volume, a
    // grid of another class or type, or one that fails OpenVDB's level-set diagnostics).
    static LevelSet read(const std::filesystem::path& path, const std::string& gridName = "");

    enum class Grids { LevelSet, FogVolume, Both };
    // Writes the level set as the grid "surface" and/or its fog volume (density 0 outside,
    // rising through the narrow band to 1 inside, openvdb::tools::sdfToFogVolume) as the
    // grid "density". Throws engine::Error if the file cannot be written.
    void write(const std::filesystem::path& path, Grids grids = Grids::Both) const;

    // The isosurface (openvdb::tools::volumeToMesh): quads split into triangles, facing out.
    // adaptivity in [0, 1]: 0 keeps every voxel's polygon, higher values merge polygons where
    // the surface is flat.
    Mesh toMesh(double adaptivity = 0.0, double isovalue = 0.0) const;

    // Booleans of two level sets with the same voxel size (openvdb::tools::csgUnion, ...).
    // Throws engine::Error if the voxel sizes differ.
    LevelSet unite(const LevelSet& other) const;
    LevelSet intersect(const LevelSet& other) const;
    LevelSet subtract(const LevelSet& other) const;

    double voxelSize() const;
    double halfWidth() const;  // in voxels
    std::size_t activeVoxelCount() const;
    // The stored value at p, trilinearly interpolated (the background beyond the band).
    double valueAt(const glm::dvec3& p) const;
    bool empty() const;  // no voxel in the band: no surface

    LevelSet();
    ~LevelSet();
    LevelSet(const LevelSet&);
    LevelSet& operator=(const LevelSet&);
    LevelSet(LevelSet&&) noexcept;
    LevelSet& operator=(LevelSet&&) noexcept;

    struct Impl;

private:
    explicit LevelSet(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace solid

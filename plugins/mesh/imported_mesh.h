#pragma once

// What a mesh file gives: triangles (with the materials the file brings) or, for a file with
// vertices only, a point cloud.

#include <engine/geometry.h>
#include <engine/material.h>

#include <subdivision/subdivision.h>

#include <memory>
#include <string>
#include <vector>

namespace meshio {

struct PointCloud {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> colors;  // linear RGB, empty or one per point
};

struct ImportedMesh {
    engine::TriangleMesh mesh;  // no triangles when the file is a point cloud
    // One entry per material slot of mesh.faceMaterials; a null material is a slot for faces
    // that name none or a material the file does not define (the scene's default applies).
    std::vector<std::shared_ptr<const engine::Material>> materials;
    std::vector<std::string> materialNames;
    PointCloud points;  // set instead of mesh for a file with vertices only
    subdivision::Cage cage;  // set instead of mesh when an OBJ file's polygons are kept (loadObj)

    bool isPointCloud() const { return mesh.indices.empty() && !points.positions.empty(); }
};

}  // namespace meshio

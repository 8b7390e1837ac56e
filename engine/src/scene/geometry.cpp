#include <engine/geometry.h>
#include <engine/ground.h>
#include <engine/material.h>
#include <engine/raster.h>

#include <atomic>
#include <cmath>
#include <string>

namespace engine {

Bounds3 TriangleMesh::bounds() const {
    Bounds3 b;
    for (const glm::vec3& p : positions) b.extend(p);
    return b;
}

Shape::~Shape() = default;

RasterShape::~RasterShape() = default;

RasterMaterial::~RasterMaterial() = default;

RasterSkin::~RasterSkin() = default;
Ground::~Ground() = default;

Bounds3 Shape::primitiveBounds(std::uint32_t) const { return bounds(); }

bool Shape::intersect(const Ray&, std::uint32_t, ShapeHit&) const { return false; }

bool Shape::occluded(const Ray& ray, std::uint32_t primitive) const {
    ShapeHit hit;
    return intersect(ray, primitive, hit);
}

MeshShape::MeshShape(TriangleMesh mesh, std::uint64_t topologyId)
    : mesh_(std::move(mesh)), bounds_(mesh_.bounds()), topologyId_(topologyId) {}

std::uint64_t newTopologyId() {
    static std::atomic<std::uint64_t> last{0};
    return last.fetch_add(1, std::memory_order_relaxed) + 1;
}

void validateMesh(const TriangleMesh& mesh, const std::string& what) {
    auto fail = [&](const std::string& reason) { throw Error(what + ": " + reason); };
    if (mesh.positions.empty() || mesh.indices.empty()) fail("the mesh has no triangles");
    if (mesh.indices.size() % 3 != 0) fail("the index count is not a multiple of 3");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        fail("normals and positions differ in count");
    if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) fail("uvs and positions differ in count");
    if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) fail("colors and positions differ in count");
    if (!mesh.faceMaterials.empty() && mesh.faceMaterials.size() != mesh.triangleCount())
        fail("there is not one material slot per triangle");
    for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
        if (mesh.indices[i] >= mesh.positions.size())
            fail("triangle " + std::to_string(i / 3) + " refers to vertex " + std::to_string(mesh.indices[i]) +
                 " of " + std::to_string(mesh.positions.size()));
    }
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            fail("vertex " + std::to_string(i) + " is not finite");
    }
}

}  // namespace engine

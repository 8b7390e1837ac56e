#include <solid/render_mesh.h>

#include <engine/error.h>

#include <cmath>

namespace solid {

namespace {

// The angle of a triangle's corner at `a`, between the edges to b and c.
double cornerAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 u = b - a, v = c - a;
    return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

}  // namespace

engine::TriangleMesh renderMesh(const Brep& brep, MeshNormals normals, const std::string& what) {
    const auto points = brep.surfacePoints();
    const auto triangles = brep.triangles();
    if (triangles.empty()) throw engine::Error(what + ": the B-rep has no triangles to render");

    engine::TriangleMesh mesh;
    mesh.positions.reserve(points.size());
    for (const glm::dvec3& p : points) mesh.positions.emplace_back(p);
    mesh.indices.reserve(3 * triangles.size());
    mesh.faceMaterials.reserve(triangles.size());
    std::vector<glm::dvec3> normalSums(normals == MeshNormals::Smooth ? points.size() : 0, glm::dvec3(0.0));
    for (const Brep::Triangle& triangle : triangles) {
        for (const std::uint32_t point : triangle.point)
            if (point >= points.size())
                throw engine::Error(what + ": a B-rep triangle names point " + std::to_string(point) + " of " +
                                    std::to_string(points.size()));
        if (triangle.face >= brep.faces().size())
            throw engine::Error(what + ": a B-rep triangle belongs to no face");
        mesh.indices.insert(mesh.indices.end(), {triangle.point[0], triangle.point[1], triangle.point[2]});
        mesh.faceMaterials.push_back(brep.faces()[triangle.face].material);
        if (normals == MeshNormals::Smooth) {
            const glm::dvec3& a = points[triangle.point[0]];
            const glm::dvec3& b = points[triangle.point[1]];
            const glm::dvec3& c = points[triangle.point[2]];
            const glm::dvec3 n = glm::cross(b - a, c - a);
            const double length = glm::length(n);
            if (!(length > 0.0)) continue;  // a degenerate triangle has no direction to add
            const glm::dvec3 unit = n / length;
            // Angle weights make the normal independent of how the triangles around a point
            // happen to be split.
            normalSums[triangle.point[0]] += cornerAngle(a, b, c) * unit;
            normalSums[triangle.point[1]] += cornerAngle(b, c, a) * unit;
            normalSums[triangle.point[2]] += cornerAngle(c, a, b) * unit;
        }
    }
    if (normals == MeshNormals::Smooth) {
        mesh.normals.reserve(points.size());
        for (const glm::dvec3& sum : normalSums) {
            const double length = glm::length(sum);
            // A point no triangle gives a direction to still needs a unit normal.
            mesh.normals.emplace_back(length > 0.0 ? glm::vec3(sum / length) : glm::vec3(0.0f, 0.0f, 1.0f));
        }
    }
    engine::validateMesh(mesh, what);
    return mesh;
}

}  // namespace solid

#include "cloth_sheet.h"

#include "invalid_setting.h"

#include <algorithm>
#include <string>
#include <tuple>

namespace physics {

namespace {

glm::vec3 gridPosition(const ClothSettings& settings, int column, int row) {
    const glm::vec2 uv(float(column) / float(settings.resolution.x - 1), float(row) / float(settings.resolution.y - 1));
    const glm::vec2 offset = (uv - 0.5f) * settings.size;
    return settings.center + (settings.plane == ClothSettings::Plane::XZ ? glm::vec3(offset.x, 0.0f, -offset.y)
                                                                         : glm::vec3(offset.x, offset.y, 0.0f));
}

std::string vertexList(std::size_t count) {
    return std::to_string(count) + " vertices (0.." + std::to_string(count - 1) + ")";
}

}  // namespace

ClothSheet gridSheet(const ClothSettings& settings) {
    const glm::ivec2 r = settings.resolution;
    if (r.x < 2 || r.y < 2 || r.x > ClothSimulation::kMaxResolution || r.y > ClothSimulation::kMaxResolution)
        throw InvalidSetting("resolution", "a cloth has 2 to " + std::to_string(ClothSimulation::kMaxResolution) +
                                               " vertices per side; got " + std::to_string(r.x) + " x " + std::to_string(r.y));
    if (!(settings.size.x > 0.0f) || !(settings.size.y > 0.0f))
        throw InvalidSetting("size", "a cloth's sides must be longer than 0 m (its springs would have no length)");
    for (const glm::ivec2& pin : settings.pinned)
        if (pin.x < 0 || pin.y < 0 || pin.x >= r.x || pin.y >= r.y)
            throw InvalidSetting("pinned", "vertex [" + std::to_string(pin.x) + ", " + std::to_string(pin.y) +
                                               "] is off the grid of " + std::to_string(r.x) + " x " + std::to_string(r.y) +
                                               " vertices (columns 0.." + std::to_string(r.x - 1) + ", rows 0.." +
                                               std::to_string(r.y - 1) + ")");
    const int nu = r.x, nv = r.y;
    auto index = [nu](int column, int row) { return std::uint32_t(row * nu + column); };
    ClothSheet sheet;
    sheet.flat = true;
    sheet.area = settings.size.x * settings.size.y;
    for (int row = 0; row < nv; ++row)
        for (int column = 0; column < nu; ++column) {
            sheet.positions.push_back(gridPosition(settings, column, row));
            sheet.uvs.emplace_back(float(column) / float(nu - 1), float(row) / float(nv - 1));
        }
    for (int row = 0; row + 1 < nv; ++row)
        for (int column = 0; column + 1 < nu; ++column) {
            const std::uint32_t corner = index(column, row), above = corner + std::uint32_t(nu);
            sheet.indices.insert(sheet.indices.end(), {corner, corner + 1, above + 1, corner, above + 1, above});
        }
    sheet.masses.assign(sheet.positions.size(), settings.mass / float(sheet.positions.size()));
    sheet.pinned.assign(sheet.positions.size(), false);
    for (const glm::ivec2& pin : settings.pinned) sheet.pinned[index(pin.x, pin.y)] = true;

    auto join = [&](int c0, int r0, int c1, int r1, float stiffness) {
        const float length = glm::length(sheet.positions[index(c1, r1)] - sheet.positions[index(c0, r0)]);
        sheet.springs.push_back({index(c0, r0), index(c1, r1), length, stiffness});
    };
    for (int row = 0; row < nv; ++row)
        for (int column = 0; column < nu; ++column) {
            if (column + 1 < nu) join(column, row, column + 1, row, settings.stretchStiffness);
            if (row + 1 < nv) join(column, row, column, row + 1, settings.stretchStiffness);
        }
    sheet.structuralCount = sheet.springs.size();
    for (int row = 0; row + 1 < nv; ++row)
        for (int column = 0; column + 1 < nu; ++column) {
            join(column, row, column + 1, row + 1, settings.shearStiffness);
            join(column + 1, row, column, row + 1, settings.shearStiffness);
        }
    sheet.shearCount = sheet.springs.size() - sheet.structuralCount;
    for (int row = 0; row < nv; ++row)
        for (int column = 0; column < nu; ++column) {
            if (column + 2 < nu) join(column, row, column + 2, row, settings.bendStiffness);
            if (row + 2 < nv) join(column, row, column, row + 2, settings.bendStiffness);
        }
    return sheet;
}

ClothSheet meshSheet(const ClothSettings& settings) {
    const ClothMesh& mesh = *settings.mesh;
    const std::size_t vertices = mesh.positions.size(), triangles = mesh.triangles.size();
    if (vertices == 0 || vertices > ClothSimulation::kMaxMeshVertices)
        throw InvalidSetting("mesh", "a cloth mesh has 1 to " + std::to_string(ClothSimulation::kMaxMeshVertices) +
                                         " vertices; got " + std::to_string(vertices));
    if (triangles == 0 || triangles > 2 * ClothSimulation::kMaxMeshVertices)
        throw InvalidSetting("mesh", "a cloth mesh has 1 to " + std::to_string(2 * ClothSimulation::kMaxMeshVertices) +
                                         " triangles; got " + std::to_string(triangles));
    if (!mesh.uvs.empty() && mesh.uvs.size() != vertices)
        throw InvalidSetting("mesh", "the mesh has " + std::to_string(mesh.uvs.size()) + " uvs for its " +
                                         std::to_string(vertices) + " vertices; give one per vertex, or none");
    for (std::uint32_t pin : settings.pinnedVertices)
        if (pin >= vertices)
            throw InvalidSetting("pinned", "vertex " + std::to_string(pin) + " is not one of the mesh's " + vertexList(vertices));

    ClothSheet sheet;
    sheet.positions = mesh.positions;
    sheet.uvs = mesh.uvs.empty() ? std::vector<glm::vec2>(vertices, glm::vec2(0.0f)) : mesh.uvs;
    sheet.indices.reserve(3 * triangles);
    std::vector<float> vertexArea(vertices, 0.0f);
    for (std::size_t t = 0; t < triangles; ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const std::string name = "triangle " + std::to_string(t) + " [" + std::to_string(tri.x) + ", " +
                                 std::to_string(tri.y) + ", " + std::to_string(tri.z) + "]";
        if (tri.x >= vertices || tri.y >= vertices || tri.z >= vertices)
            throw InvalidSetting("mesh", name + " names a vertex that is not one of the mesh's " + vertexList(vertices));
        const glm::vec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
        const float area = 0.5f * glm::length(glm::cross(b - a, c - a));
        // Zero area also catches a vertex named twice; its springs would have no length or
        // the sheet there no stiffness.
        if (!(area > 0.0f)) throw InvalidSetting("mesh", name + " has no area");
        for (std::uint32_t v : {tri.x, tri.y, tri.z}) {
            sheet.indices.push_back(v);
            vertexArea[v] += area / 3.0f;
        }
        sheet.area += area;
    }
    // Each vertex carries a third of its triangles' area of the uniformly dense cloth.
    sheet.masses.resize(vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
        if (vertexArea[i] == 0.0f)
            throw InvalidSetting("mesh", "vertex " + std::to_string(i) + " is in no triangle; it would have no mass");
        sheet.masses[i] = settings.mass * vertexArea[i] / sheet.area;
    }
    sheet.pinned.assign(vertices, false);
    for (std::uint32_t pin : settings.pinnedVertices) sheet.pinned[pin] = true;

    // Every edge once, with the vertex opposite it in each triangle that has it, sorted so
    // that the springs' order (and so the bits of every step) follows from the mesh alone.
    struct EdgeSide {
        std::uint32_t low, high, opposite;
    };
    std::vector<EdgeSide> sides;
    sides.reserve(3 * triangles);
    for (const glm::uvec3& tri : mesh.triangles)
        for (int corner = 0; corner < 3; ++corner) {
            const std::uint32_t a = tri[corner], b = tri[(corner + 1) % 3], opposite = tri[(corner + 2) % 3];
            sides.push_back({std::min(a, b), std::max(a, b), opposite});
        }
    std::sort(sides.begin(), sides.end(), [](const EdgeSide& x, const EdgeSide& y) {
        return std::tie(x.low, x.high, x.opposite) < std::tie(y.low, y.high, y.opposite);
    });
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges, bends;
    for (std::size_t first = 0; first < sides.size();) {
        std::size_t last = first + 1;
        while (last < sides.size() && sides[last].low == sides[first].low && sides[last].high == sides[first].high) ++last;
        edges.emplace_back(sides[first].low, sides[first].high);
        // An edge two triangles share resists folding by a spring across it, between the
        // vertices opposite it; an edge of one triangle (the border) or of more (a
        // non-manifold fin) has none.
        if (last - first == 2) {
            const std::uint32_t p = sides[first].opposite, q = sides[first + 1].opposite;
            if (p != q) bends.emplace_back(std::min(p, q), std::max(p, q));
        }
        first = last;
    }
    // A pair of vertices opposite two edges, or joined by an edge already, gets one spring.
    std::sort(bends.begin(), bends.end());
    bends.erase(std::unique(bends.begin(), bends.end()), bends.end());
    for (const auto& [a, b] : edges)
        sheet.springs.push_back({a, b, glm::distance(mesh.positions[a], mesh.positions[b]), settings.stretchStiffness});
    sheet.structuralCount = sheet.springs.size();
    for (const auto& bend : bends) {
        const float length = glm::distance(mesh.positions[bend.first], mesh.positions[bend.second]);
        if (length > 0.0f && !std::binary_search(edges.begin(), edges.end(), bend))
            sheet.springs.push_back({bend.first, bend.second, length, settings.bendStiffness});
    }
    return sheet;
}

}  // namespace physics

// What the subdivision library does with or without OpenSubdiv: the scene keys, the cage checks,
// welding a triangle mesh into a cage, and the per-frame evaluation of the stencils. The
// refinement itself is in far_refinement.cpp (or subdivision_unavailable.cpp).

#include "cage_checks.h"

#include <subdivision/subdivision.h>

#include <engine/error.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace subdivision {

namespace {

std::string faceName(std::size_t face) { return "face " + std::to_string(face); }

bool validSharpness(float s) { return std::isfinite(s) && s >= 0.0f; }

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) | b;
}

}  // namespace

void validateCage(const Cage& cage, int level, Surface surface) {
    const std::size_t n = cage.positions.size();
    if (n == 0 || cage.faceSizes.empty()) throw engine::Error("subdivision cage: no faces");
    if (n >= std::size_t(INT32_MAX)) throw engine::Error("subdivision cage: too many vertices");
    if (level < 1 || level > kMaxLevel)
        throw engine::Error("subdivision: level " + std::to_string(level) + " is not in [1, " + std::to_string(kMaxLevel) + "]");
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3& p = cage.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw engine::Error("subdivision cage: vertex " + std::to_string(v) + " is not finite");
    }
    const bool uvs = !cage.faceUvs.empty();
    if (uvs && cage.faceUvs.size() != cage.faceVertices.size())
        throw engine::Error("subdivision cage: " + std::to_string(cage.faceUvs.size()) + " uv indices for " +
                            std::to_string(cage.faceVertices.size()) + " face corners");
    if (!cage.faceMaterials.empty() && cage.faceMaterials.size() != cage.faceCount())
        throw engine::Error("subdivision cage: " + std::to_string(cage.faceMaterials.size()) + " face materials for " +
                            std::to_string(cage.faceCount()) + " faces");
    if (!cage.sourceVertex.empty() && cage.sourceVertex.size() != n)
        throw engine::Error("subdivision cage: " + std::to_string(cage.sourceVertex.size()) + " source indices for " +
                            std::to_string(n) + " vertices");
    for (const glm::vec2& uv : cage.uvs)
        if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) throw engine::Error("subdivision cage: a uv is not finite");

    std::unordered_set<std::uint64_t> edges;
    std::size_t corner = 0;
    for (std::size_t f = 0; f < cage.faceCount(); ++f) {
        const std::uint32_t size = cage.faceSizes[f];
        if (size < 3) throw engine::Error("subdivision cage: " + faceName(f) + " has " + std::to_string(size) + " vertices");
        if (corner + size > cage.faceVertices.size())
            throw engine::Error("subdivision cage: the face sizes add up to more than the " +
                                std::to_string(cage.faceVertices.size()) + " face corners");
        const std::uint32_t* face = &cage.faceVertices[corner];
        for (std::uint32_t k = 0; k < size; ++k) {
            if (face[k] >= n)
                throw engine::Error("subdivision cage: " + faceName(f) + " refers to vertex " + std::to_string(face[k]) +
                                    " of " + std::to_string(n));
            for (std::uint32_t j = 0; j < k; ++j)
                if (face[j] == face[k])
                    throw engine::Error("subdivision cage: " + faceName(f) + " has vertex " + std::to_string(face[k]) + " twice");
            if (uvs && cage.faceUvs[corner + k] >= cage.uvs.size())
                throw engine::Error("subdivision cage: " + faceName(f) + " refers to uv " + std::to_string(cage.faceUvs[corner + k]) +
                                    " of " + std::to_string(cage.uvs.size()));
            edges.insert(edgeKey(face[k], face[(k + 1) % size]));
        }
        corner += size;
    }
    if (corner != cage.faceVertices.size())
        throw engine::Error("subdivision cage: the face sizes add up to " + std::to_string(corner) + ", not the " +
                            std::to_string(cage.faceVertices.size()) + " face corners");
    for (std::size_t c = 0; c < cage.creases.size(); ++c) {
        const Crease& crease = cage.creases[c];
        const std::string name = "crease " + std::to_string(c) + " (vertices " + std::to_string(crease.a) + " and " +
                                 std::to_string(crease.b) + ")";
        if (!edges.count(edgeKey(crease.a, crease.b)) || crease.a == crease.b)
            throw engine::Error("subdivision cage: " + name + " is not an edge of the cage");
        if (!validSharpness(crease.sharpness))
            throw engine::Error("subdivision cage: " + name + " has sharpness " + std::to_string(crease.sharpness) + ", not >= 0");
    }
    for (std::size_t c = 0; c < cage.corners.size(); ++c) {
        const Corner& sharp = cage.corners[c];
        if (sharp.vertex >= n)
            throw engine::Error("subdivision cage: corner " + std::to_string(c) + " refers to vertex " +
                                std::to_string(sharp.vertex) + " of " + std::to_string(n));
        if (!validSharpness(sharp.sharpness))
            throw engine::Error("subdivision cage: corner " + std::to_string(c) + " has sharpness " +
                                std::to_string(sharp.sharpness) + ", not >= 0");
    }
    if (const std::size_t triangles = refinedTriangleCount(cage, level); triangles > maxRefinedTriangles(surface))
        throw engine::Error("subdivision: level " + std::to_string(level) + " would make " + std::to_string(triangles) +
                            " triangles, more than the " + std::to_string(maxRefinedTriangles(surface)) + " allowed");
}

Cage cageFromTriangles(const engine::TriangleMesh& mesh) {
    struct PositionHash {
        std::size_t operator()(const std::array<std::uint32_t, 3>& bits) const {
            std::size_t h = 0;
            for (std::uint32_t b : bits) h = h * 0x9e3779b97f4a7c15ull + b;
            return h;
        }
    };
    // Exact positions, with -0 and +0 the same.
    const auto bitsOf = [](const glm::vec3& p) {
        return std::array<std::uint32_t, 3>{std::bit_cast<std::uint32_t>(p.x + 0.0f), std::bit_cast<std::uint32_t>(p.y + 0.0f),
                                            std::bit_cast<std::uint32_t>(p.z + 0.0f)};
    };
    Cage cage;
    std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, PositionHash> vertexAt;
    std::vector<std::uint32_t> cageVertexOf(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const auto [it, inserted] = vertexAt.try_emplace(bitsOf(mesh.positions[v]), std::uint32_t(cage.positions.size()));
        if (inserted) {
            cage.positions.push_back(mesh.positions[v]);
            cage.sourceVertex.push_back(std::uint32_t(v));
        }
        cageVertexOf[v] = it->second;
    }
    const bool uvs = !mesh.uvs.empty();
    if (uvs) cage.uvs = mesh.uvs;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t* corners = &mesh.indices[3 * t];
        const std::uint32_t a = cageVertexOf[corners[0]], b = cageVertexOf[corners[1]], c = cageVertexOf[corners[2]];
        if (a == b || b == c || c == a) continue;
        cage.faceSizes.push_back(3);
        cage.faceVertices.insert(cage.faceVertices.end(), {a, b, c});
        if (uvs) cage.faceUvs.insert(cage.faceUvs.end(), corners, corners + 3);
        if (!mesh.faceMaterials.empty()) cage.faceMaterials.push_back(mesh.faceMaterials[t]);
    }
    return cage;
}

std::optional<Settings> readSettings(const engine::Properties& geometry) {
    const std::optional<engine::Properties> object = geometry.getOptionalObject("subdivision");
    if (!object) return std::nullopt;
    object->getEnum("scheme", "catmull_clark", {"catmull_clark"});
    Settings settings;
    settings.level = object->get<int>("level", settings.level, engine::Range{1.0, double(kMaxLevel)});
    if (object->getEnum("surface", "refined", {"refined", "limit"}) == "limit") settings.surface = Surface::Limit;
    if (!kAvailable)
        throw geometry.error("subdivision", "this build has no OpenSubdiv (Debian: libosd-dev), so it cannot subdivide");
    return settings;
}

std::size_t refinedTriangleCount(const Cage& cage, int level) {
    std::size_t corners = 0;
    for (std::uint32_t size : cage.faceSizes) corners += size;
    return 2 * (corners << (2 * (std::max(level, 1) - 1)));
}

void checkRefinedSize(const engine::Properties& geometry, const Settings& settings, const Cage& cage) {
    const std::size_t triangles = refinedTriangleCount(cage, settings.level), allowed = maxRefinedTriangles(settings.surface);
    if (triangles <= allowed) return;
    throw geometry.getObject("subdivision")
        .error("level", "level " + std::to_string(settings.level) + " would make " + std::to_string(triangles) +
                            " triangles from this cage of " + std::to_string(cage.faceCount()) + " faces, more than the " +
                            std::to_string(allowed) + (settings.surface == Surface::Limit ? " allowed on the limit surface" : " allowed") +
                            "; ask for a lower level");
}

void Subdivider::evaluate(std::span<const glm::vec3> input, engine::TriangleMesh& mesh) const {
    const std::size_t refined = refinedVertexCount();
    if (input.size() < inputSize_ || mesh.positions.size() != rest_.positions.size() ||
        mesh.normals.size() != rest_.normals.size())
        throw engine::Error("Subdivider::evaluate: the input or the mesh does not have the subdivider's sizes");
    for (std::size_t v = 0; v < refined; ++v) mesh.positions[v] = positions_.apply(v, input);
    if (tangentsU_.rows() == refined) {
        for (std::size_t v = 0; v < refined; ++v)
            mesh.normals[v] = glm::cross(tangentsU_.apply(v, input), tangentsV_.apply(v, input));
    } else {
        std::fill(mesh.normals.begin(), mesh.normals.begin() + std::ptrdiff_t(refined), glm::vec3(0.0f));
        for (std::size_t q = 0; q < quads_.size(); q += 4) {
            const std::uint32_t* quad = &quads_[q];
            // Twice the area of a planar quad, along its normal.
            const glm::vec3 n = glm::cross(mesh.positions[quad[2]] - mesh.positions[quad[0]],
                                           mesh.positions[quad[3]] - mesh.positions[quad[1]]);
            for (int k = 0; k < 4; ++k) mesh.normals[quad[k]] += n;
        }
    }
    for (std::size_t v = 0; v < refined; ++v) {
        const float length = glm::length(mesh.normals[v]);
        mesh.normals[v] = length > 0.0f && std::isfinite(length) ? mesh.normals[v] / length : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    for (std::size_t c = 0; c < seamCopies_.size(); ++c) {
        mesh.positions[refined + c] = mesh.positions[seamCopies_[c]];
        mesh.normals[refined + c] = mesh.normals[seamCopies_[c]];
    }
}

}  // namespace subdivision

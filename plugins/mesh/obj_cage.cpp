#include "obj_cage.h"

#include <engine/error.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

namespace meshio {

namespace {

// A t statement: t name ints/floats/strings values...
struct Tag {
    std::string name;
    std::vector<long long> ints;
    std::vector<float> floats;
    int line = 0;
};

std::vector<Tag> readTags(const std::filesystem::path& file, std::string_view text) {
    std::vector<Tag> tags;
    std::size_t pos = 0;
    for (int line = 1; pos <= text.size(); ++line) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        std::istringstream words{std::string(text.substr(pos, end - pos))};
        pos = end + 1;
        std::string keyword;
        if (!(words >> keyword) || keyword != "t") continue;
        Tag tag;
        tag.line = line;
        std::string counts;
        const auto bad = [&](const std::string& what) {
            return engine::Error(locationPrefix(file, line) + "tag \"" + tag.name + "\": " + what);
        };
        if (!(words >> tag.name >> counts)) throw bad("expected a name and counts (t name ints/floats/strings ...)");
        // ints/floats or ints/floats/strings; the strings (after the numbers) are not needed.
        std::vector<int> sizes;
        for (std::size_t start = 0; start <= counts.size() && sizes.size() < 4;) {
            const std::size_t end = std::min(counts.find('/', start), counts.size());
            int size = -1;
            const auto [rest, problem] = std::from_chars(counts.data() + start, counts.data() + end, size);
            if (problem != std::errc() || rest != counts.data() + end || end == start) size = -1;
            sizes.push_back(size);
            start = end + 1;
        }
        const auto invalid = [](int size) { return size < 0 || size > 1 << 20; };
        if (sizes.size() < 2 || sizes.size() > 3 || std::any_of(sizes.begin(), sizes.end(), invalid))
            throw bad("\"" + counts + "\" is not a count pair or triple such as 2/1/0");
        const int intCount = sizes[0], floatCount = sizes[1];
        for (int i = 0; i < intCount; ++i) {
            long long value = 0;
            if (!(words >> value)) throw bad("expected " + std::to_string(intCount) + " integers");
            tag.ints.push_back(value);
        }
        for (int i = 0; i < floatCount; ++i) {
            float value = 0.0f;
            if (!(words >> value)) throw bad("expected " + std::to_string(floatCount) + " real numbers after the integers");
            tag.floats.push_back(value);
        }
        tags.push_back(std::move(tag));
    }
    return tags;
}

}  // namespace

subdivision::Cage objCage(const std::filesystem::path& file, std::string_view text, const tinyobj::attrib_t& attrib,
                          const std::vector<tinyobj::shape_t>& shapes, std::span<const std::uint32_t> materialSlot,
                          std::uint32_t defaultSlot, ImportReport& report) {
    const std::string name = file.string();
    const std::size_t positionCount = attrib.vertices.size() / 3;
    const std::size_t texcoordCount = attrib.texcoords.size() / 2;
    bool anyUvs = false;
    for (const tinyobj::shape_t& shape : shapes)
        for (const tinyobj::index_t& corner : shape.mesh.indices) anyUvs |= corner.texcoord_index >= 0;

    // Only the vertices that faces use are cage vertices.
    constexpr std::uint32_t kUnused = UINT32_MAX;
    std::vector<std::uint32_t> cageVertex(positionCount, kUnused);
    subdivision::Cage cage;
    if (anyUvs) cage.uvs.resize(texcoordCount);
    for (std::size_t t = 0; t < cage.uvs.size(); ++t) {
        cage.uvs[t] = {attrib.texcoords[2 * t], attrib.texcoords[2 * t + 1]};
        if (!std::isfinite(cage.uvs[t].x) || !std::isfinite(cage.uvs[t].y))
            throw engine::Error(name + ": texture coordinate " + std::to_string(t + 1) + " is not finite");
    }
    const auto noUv = std::uint32_t(texcoordCount);  // for corners without one
    bool cornersWithoutUv = false;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& faces = shape.mesh;
        std::size_t offset = 0;
        for (std::size_t f = 0; f < faces.num_face_vertices.size(); ++f) {
            const std::size_t size = faces.num_face_vertices[f];
            const auto where = [&] { return name + ": object \"" + shape.name + "\", face " + std::to_string(f); };
            if (size < 3 || offset + size > faces.indices.size()) throw engine::Error(where() + ": fewer than 3 vertices");
            cage.faceSizes.push_back(std::uint32_t(size));
            for (std::size_t k = 0; k < size; ++k) {
                const tinyobj::index_t& corner = faces.indices[offset + k];
                if (corner.vertex_index < 0 || std::size_t(corner.vertex_index) >= positionCount)
                    throw engine::Error(where() + ": refers to vertex " + std::to_string(corner.vertex_index + 1) + " of " +
                                        std::to_string(positionCount));
                std::uint32_t& vertex = cageVertex[std::size_t(corner.vertex_index)];
                if (vertex == kUnused) {
                    vertex = std::uint32_t(cage.positions.size());
                    const std::size_t i = std::size_t(corner.vertex_index) * 3;
                    cage.positions.emplace_back(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
                }
                cage.faceVertices.push_back(vertex);
                if (anyUvs) {
                    if (corner.texcoord_index >= 0 && std::size_t(corner.texcoord_index) >= texcoordCount)
                        throw engine::Error(where() + ": refers to texture coordinate " +
                                            std::to_string(corner.texcoord_index + 1) + " of " + std::to_string(texcoordCount));
                    cornersWithoutUv |= corner.texcoord_index < 0;
                    cage.faceUvs.push_back(corner.texcoord_index >= 0 ? std::uint32_t(corner.texcoord_index) : noUv);
                }
            }
            offset += size;
            if (!materialSlot.empty()) {
                const int id = f < faces.material_ids.size() ? faces.material_ids[f] : -1;
                cage.faceMaterials.push_back(id >= 0 && std::size_t(id) < materialSlot.size() ? materialSlot[std::size_t(id)]
                                                                                            : defaultSlot);
            }
        }
    }
    if (cage.faceSizes.empty()) throw engine::Error(name + ": the file has no faces to subdivide");
    if (cornersWithoutUv) cage.uvs.emplace_back(0.0f);

    for (const Tag& tag : readTags(file, text)) {
        const auto bad = [&](const std::string& what) {
            return engine::Error(locationPrefix(file, tag.line) + "tag \"" + tag.name + "\": " + what);
        };
        const auto vertex = [&](long long index) {
            if (index < 0 || std::size_t(index) >= positionCount || cageVertex[std::size_t(index)] == kUnused)
                throw bad("vertex " + std::to_string(index) + " (0-based) is not a vertex of a face");
            return cageVertex[std::size_t(index)];
        };
        const std::size_t n = tag.ints.size();
        if ((tag.name == "crease" || tag.name == "corner") &&
            std::any_of(tag.floats.begin(), tag.floats.end(), [](float s) { return !std::isfinite(s) || s < 0.0f; }))
            throw bad("a sharpness is not finite and >= 0");
        if (tag.name == "crease") {
            if (n < 2 || (tag.floats.size() != 1 && tag.floats.size() != n - 1))
                throw bad("expected 2 or more vertices and 1 sharpness, or one per edge (t crease 2/1/0 a b s)");
            for (std::size_t k = 0; k + 1 < n; ++k)
                cage.creases.push_back({vertex(tag.ints[k]), vertex(tag.ints[k + 1]), tag.floats[tag.floats.size() == 1 ? 0 : k]});
        } else if (tag.name == "corner") {
            if (n < 1 || (tag.floats.size() != 1 && tag.floats.size() != n))
                throw bad("expected vertices and 1 sharpness, or one per vertex (t corner 1/1/0 v s)");
            for (std::size_t k = 0; k < n; ++k)
                cage.corners.push_back({vertex(tag.ints[k]), tag.floats[tag.floats.size() == 1 ? 0 : k]});
        } else {
            report.warn(file, tag.line, "subdivision tag \"" + tag.name + "\" is not supported", "skipped");
        }
    }
    return cage;
}

}  // namespace meshio

// Mesh exports of a B-rep's surface beneath.

#include <solid/brep.h>

#include "brep_internal.h"

#include <engine/atomic_file.h>
#include <engine/error.h>

#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace solid {

namespace {

// Writes a file atomically; `write` fills the stream (set to print doubles exactly).
template <class Write>
void writeFile(const std::filesystem::path& path, const Write& write) {
    engine::writeAtomically(path, [&](const std::filesystem::path& temporary) {
        std::ofstream file(temporary, std::ios::binary);
        if (!file) throw engine::Error(path.string() + ": cannot open for writing");
        file.precision(17);
        write(file);
        file.close();
        if (!file) throw engine::Error(path.string() + ": write failed");
    });
}

// Appends `value` as 4 little-endian bytes, as binary STL stores every number.
void appendLittleEndian(std::string& out, std::uint32_t value) {
    for (int i = 0; i < 4; ++i) out += char((value >> (8 * i)) & 0xFF);
}

}  // namespace

void writeObj(const Brep& input, const std::filesystem::path& path) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    writeFile(path, [&](std::ofstream& file) {
        file << "# B-rep: " << brep.vertices().size() << " vertices, " << brep.edges().size() << " edges, "
             << brep.faces().size() << " faces; its faces' triangles follow, one group per face\n";
        for (const glm::dvec3& p : brep.surfacePoints()) file << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
        // Triangles grouped by face, so that each face is one OBJ group.
        std::vector<std::vector<std::uint32_t>> byFace(brep.faces().size());
        for (std::uint32_t t = 0; t < brep.triangles().size(); ++t)
            if (brep.triangles()[t].face < byFace.size()) byFace[brep.triangles()[t].face].push_back(t);
        for (std::uint32_t f = 0; f < byFace.size(); ++f) {
            file << "g face" << f << "\nusemtl material" << brep.faces()[f].material << '\n';
            for (std::uint32_t t : byFace[f]) {
                const auto& tri = brep.triangles()[t];
                file << "f " << tri.point[0] + 1 << ' ' << tri.point[1] + 1 << ' ' << tri.point[2] + 1 << '\n';
            }
        }
    });
}

void writePly(const Brep& input, const std::filesystem::path& path) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    writeFile(path, [&](std::ofstream& file) {
        file << "ply\nformat ascii 1.0\ncomment B-rep surface: each triangle names its B-rep face and material\n"
             << "element vertex " << brep.surfacePoints().size() << "\nproperty double x\nproperty double y\nproperty double z\n"
             << "element face " << brep.triangles().size()
             << "\nproperty list uchar uint vertex_indices\nproperty uint brep_face\nproperty uint material\nend_header\n";
        for (const glm::dvec3& p : brep.surfacePoints()) file << p.x << ' ' << p.y << ' ' << p.z << '\n';
        for (const Brep::Triangle& t : brep.triangles()) {
            const std::uint32_t material = t.face < brep.faces().size() ? brep.faces()[t.face].material : 0;
            file << "3 " << t.point[0] << ' ' << t.point[1] << ' ' << t.point[2] << ' ' << t.face << ' ' << material << '\n';
        }
    });
}

void writeStl(const Brep& input, const std::filesystem::path& path) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    std::string data(80, '\0');
    const std::string header = "binary STL of a B-rep surface, written by the fractal engine";
    std::memcpy(data.data(), header.data(), header.size());
    appendLittleEndian(data, static_cast<std::uint32_t>(brep.triangles().size()));
    const auto appendVector = [&](const glm::vec3& v) {
        for (int axis = 0; axis < 3; ++axis) appendLittleEndian(data, std::bit_cast<std::uint32_t>(v[axis]));
    };
    for (const Brep::Triangle& t : brep.triangles()) {
        // Each point is rounded to float once, the same way in every triangle that uses it,
        // so that shared corners stay equal and the surface stays closed.
        const std::array<glm::vec3, 3> corners{glm::vec3(brep.surfacePoints()[t.point[0]]),
                                               glm::vec3(brep.surfacePoints()[t.point[1]]),
                                               glm::vec3(brep.surfacePoints()[t.point[2]])};
        // The normal from the exact points: outward for the B-rep's counter-clockwise faces.
        const glm::dvec3& a = brep.surfacePoints()[t.point[0]];
        const glm::dvec3 n = glm::cross(brep.surfacePoints()[t.point[1]] - a, brep.surfacePoints()[t.point[2]] - a);
        const double length = glm::length(n);
        appendVector(length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f));
        for (const glm::vec3& corner : corners) appendVector(corner);
        data += std::string(2, '\0');  // the attribute byte count, unused
    }
    writeFile(path, [&](std::ofstream& file) { file.write(data.data(), std::streamsize(data.size())); });
}

}  // namespace solid

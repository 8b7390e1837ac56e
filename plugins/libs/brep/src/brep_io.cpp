// Mesh exports of a B-rep's surface beneath.

#include <solid/brep.h>

#include "brep_internal.h"

#include <engine/atomic_file.h>
#include <engine/error.h>

#include <cstdio>
#include <fstream>

namespace solid {

namespace {

// Writes a text file atomically; `write` fills the stream.
template <class Write>
void writeText(const std::filesystem::path& path, const Write& write) {
    engine::writeAtomically(path, [&](const std::filesystem::path& temporary) {
        std::ofstream file(temporary, std::ios::binary);
        if (!file) throw engine::Error(path.string() + ": cannot open for writing");
        file.precision(17);
        write(file);
        file.close();
        if (!file) throw engine::Error(path.string() + ": write failed");
    });
}

}  // namespace

void writeObj(const Brep& input, const std::filesystem::path& path) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    writeText(path, [&](std::ofstream& file) {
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
    writeText(path, [&](std::ofstream& file) {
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

}  // namespace solid

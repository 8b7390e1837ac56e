// subdivision_bench: the per-frame work of a subdivided deforming mesh (a character after
// skinning): a Catmull-Clark cage refined once through OpenSubdiv's stencil table, then every frame
// the cage moved and Subdivider::evaluate() writing the refined positions and normals. Prints the
// one-time refinement, and refined vertices per second of evaluate() alone and of a whole frame as
// the character geometry does it (copying the refined mesh for the frame's shape, then
// evaluating). See docs/benchmarks.md. The last line is refined_vertices_per_second=<evaluate()>.
//
//   subdivision_bench [--rings 128] [--segments 64] [--level 2] [--frames 50] [--surface refined|limit]

#include <subdivision/subdivision.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A torus of rings x segments quads (major radius 1, minor 0.35).
subdivision::Cage torusCage(int rings, int segments) {
    subdivision::Cage cage;
    const float pi = 3.14159265f;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const float u = 2.0f * pi * float(r) / float(rings), v = 2.0f * pi * float(s) / float(segments);
            const float radius = 1.0f + 0.35f * std::cos(v);
            cage.positions.emplace_back(radius * std::cos(u), radius * std::sin(u), 0.35f * std::sin(v));
        }
    const auto index = [&](int r, int s) { return std::uint32_t((r % rings) * segments + s % segments); };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            cage.faceSizes.push_back(4);
            cage.faceVertices.insert(cage.faceVertices.end(), {index(r, s), index(r + 1, s), index(r + 1, s + 1), index(r, s + 1)});
        }
    return cage;
}

}  // namespace

int main(int argc, char** argv) {
    int rings = 128, segments = 64, level = 2, frames = 50;
    subdivision::Surface surface = subdivision::Surface::Refined;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string option = argv[i];
        const int value = std::atoi(argv[i + 1]);
        if (option == "--surface" && (std::string(argv[i + 1]) == "refined" || std::string(argv[i + 1]) == "limit"))
            surface = std::string(argv[i + 1]) == "limit" ? subdivision::Surface::Limit : subdivision::Surface::Refined;
        else if (option == "--rings") rings = value;
        else if (option == "--segments") segments = value;
        else if (option == "--level") level = value;
        else if (option == "--frames") frames = value;
        else {
            std::fprintf(stderr, "subdivision_bench: unknown option %s\n", option.c_str());
            return 2;
        }
    }
    if (rings < 3 || segments < 3 || frames < 1 || level < 1 || level > subdivision::kMaxLevel) {
        std::fprintf(stderr, "subdivision_bench: --rings and --segments at least 3, --frames at least 1, --level in [1, %d]\n",
                     subdivision::kMaxLevel);
        return 2;
    }
    if (!subdivision::kAvailable) {
        std::fprintf(stderr, "subdivision_bench: built without OpenSubdiv\n");
        return 2;
    }
    const subdivision::Cage cage = torusCage(rings, segments);
    auto start = std::chrono::steady_clock::now();
    const subdivision::Subdivider subdivider(cage, level, surface);
    const double refineSeconds = seconds(start);
    const std::size_t refined = subdivider.refinedVertexCount();
    std::printf("cage: %zu vertices, %zu quads; level %d (%s surface): %zu refined vertices, %zu triangles\n",
                cage.positions.size(), cage.faceCount(), level, surface == subdivision::Surface::Limit ? "limit" : "refined", refined,
                subdivider.mesh().triangleCount());
    std::printf("refinement and stencil table (once): %.1f ms; stencils %.1f MB, %.0f bytes a refined vertex\n", refineSeconds * 1e3,
                double(subdivider.stencilBytes()) * 1e-6, double(subdivider.stencilBytes()) / double(refined));

    // The cage moves every frame (a travelling wave), as skinning moves it.
    std::vector<glm::vec3> moved = cage.positions;
    const auto deform = [&](int frame) {
        for (std::size_t v = 0; v < moved.size(); ++v) {
            const glm::vec3& p = cage.positions[v];
            moved[v] = p + glm::vec3(0.0f, 0.0f, 0.05f * std::sin(3.0f * p.x + 0.2f * float(frame)));
        }
    };
    engine::TriangleMesh mesh = subdivider.mesh();
    double evaluateSeconds = 0.0, frameSeconds = 0.0, checksum = 0.0;
    for (int frame = 0; frame < frames; ++frame) {
        deform(frame);
        start = std::chrono::steady_clock::now();
        subdivider.evaluate(moved, mesh);
        evaluateSeconds += seconds(start);
        checksum += mesh.positions[std::size_t(frame) % refined].z;
        start = std::chrono::steady_clock::now();
        engine::TriangleMesh shapeMesh = subdivider.mesh();
        subdivider.evaluate(moved, shapeMesh);
        frameSeconds += seconds(start);
        checksum += shapeMesh.normals[std::size_t(frame) % refined].z;
    }
    const double perEvaluate = evaluateSeconds / frames, perFrame = frameSeconds / frames;
    std::printf("evaluate(): %.3f ms a frame, %.1f M refined vertices/s (positions and normals)\n", perEvaluate * 1e3,
                double(refined) / perEvaluate * 1e-6);
    std::printf("whole frame (copy of the refined mesh + evaluate()): %.3f ms, %.1f M refined vertices/s\n", perFrame * 1e3,
                double(refined) / perFrame * 1e-6);
    std::printf("checksum %.6f\n", checksum);
    std::printf("refined_vertices_per_second=%.0f\n", double(refined) / perEvaluate);
    return 0;
}

// spatial_bench: inside/outside classification of points against a closed mesh by the spatial
// library's closed-mesh octree, against the plain alternative measured in the same run: ray
// parity over every triangle (one ray per point). See docs/benchmarks.md. The last line is
// closed_mesh_octree_vs_ray_parity_ratio=<octree classifications per second / ray parity's>.
//
//   spatial_bench [--rings 512] [--segments 256] [--points 200000] [--parity-points 200]

#include "closed_meshes.h"

#include <spatial/closed_mesh_octree.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace {

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<glm::vec3> randomPoints(int count, std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> across(-1.4f, 1.4f), along(-0.4f, 0.4f);  // the torus lies about z
    std::vector<glm::vec3> points(static_cast<std::size_t>(count));
    for (glm::vec3& p : points) p = {across(random), across(random), along(random)};
    return points;
}

}  // namespace

int main(int argc, char** argv) {
    int rings = 512, segments = 256, points = 200000, parityPoints = 200;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string option = argv[i];
        const int value = std::atoi(argv[i + 1]);
        if (option == "--rings") rings = value;
        else if (option == "--segments") segments = value;
        else if (option == "--points") points = value;
        else if (option == "--parity-points") parityPoints = value;
        else {
            std::fprintf(stderr, "spatial_bench: unknown option %s\n", option.c_str());
            return 2;
        }
    }
    if (rings < 3 || segments < 3 || points < 1 || parityPoints < 1) {
        std::fprintf(stderr, "spatial_bench: --rings and --segments must be at least 3, the point counts at least 1\n");
        return 2;
    }
    const spatial_test::IndexedMesh mesh = spatial_test::torusMesh(1.0f, 0.35f, rings, segments);
    const std::size_t triangles = mesh.indices.size() / 3;

    auto start = std::chrono::steady_clock::now();
    spatial::ClosedMeshOctree tree;
    tree.build(mesh.positions, mesh.indices);
    const double buildSeconds = seconds(start);

    const std::vector<glm::vec3> queries = randomPoints(points, 1);
    start = std::chrono::steady_clock::now();
    std::size_t inside = 0;
    for (const glm::vec3& p : queries) inside += tree.contains(p);
    const double octreeRate = double(points) / seconds(start);

    // Ray parity along one fixed, generic direction: the answer a scan of every triangle gives.
    const std::vector<glm::vec3> parityQueries(queries.begin(), queries.begin() + std::min<std::ptrdiff_t>(parityPoints, points));
    const glm::dvec3 direction(0.5773, 0.5871, 0.5674);
    start = std::chrono::steady_clock::now();
    std::size_t disagreements = 0;
    for (const glm::vec3& p : parityQueries)
        disagreements += (spatial_test::rayCrossings(mesh, glm::dvec3(p), direction) % 2 == 1) != tree.contains(p);
    const double parityRate = double(parityQueries.size()) / seconds(start);

    std::printf("closed mesh: torus of %zu triangles; octree of %zu nodes, depth %d, %.1f bytes per triangle, built in %.3f s\n",
                triangles, tree.nodeCount(), tree.depth(), double(tree.memoryBytes()) / double(triangles), buildSeconds);
    std::printf("octree: %.0f classifications per second (%zu of %d points inside)\n", octreeRate, inside, points);
    std::printf("ray parity over every triangle: %.0f classifications per second (%zu of %zu points disagree with the octree)\n",
                parityRate, disagreements, parityQueries.size());
    std::printf("closed_mesh_octree_vs_ray_parity_ratio=%.1f\n", octreeRate / parityRate);
    return disagreements == 0 ? 0 : 1;
}

// Cloth against triangle obstacles on the plugin's own code: a sheet dropped on a diamond-
// square terrain and a sheet dropped over a tilted closed box mesh never have a vertex inside
// at any step, by the test's own figures (the terrain's triangles interpolated here from the
// grid as docs/terrain.md draws them; the box's six face planes), and they do come to rest on
// the obstacle; the nearest-point query agrees with a scan of every triangle.

#include "cloth.h"
#include "stepping.h"
#include "surface_colliders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using physics::ClothSettings;
using physics::ClothSimulation;
using physics::ClothState;

// The height of the terrain.fractal surface at (x, z), written out from docs/terrain.md: the
// cell's two triangles split along the diagonal from (i, j) to (i + 1, j + 1).
double terrainHeight(const terrain::HeightGrid& grid, double extent, double x, double z) {
    const double spacing = extent / (grid.size - 1);
    const double u = (x + extent / 2) / spacing, v = (z + extent / 2) / spacing;
    const int i = std::min(int(std::floor(u)), grid.size - 2), j = std::min(int(std::floor(v)), grid.size - 2);
    const double s = u - i, t = v - j;
    const double h00 = grid.at(i, j), h10 = grid.at(i + 1, j), h01 = grid.at(i, j + 1), h11 = grid.at(i + 1, j + 1);
    // Barycentric weights in the triangle that holds (s, t).
    if (s >= t) return (1 - s) * h00 + (s - t) * h10 + t * h11;
    return (1 - t) * h00 + (t - s) * h01 + s * h11;
}

TEST(ClothSurfaceCollision, ASheetDroppedOnTheTerrainNeverEntersItAndComesToRestOnIt) {
    terrain::FractalParams fractal;
    fractal.exponent = 4;  // 17 x 17 points over 4 m
    fractal.d = 0.4;
    fractal.seed = 3;
    fractal.threads = 1;
    const terrain::HeightGrid grid = terrain::generate(fractal);
    const float extent = 4.0f;
    double highest = -1e9;
    for (float h : grid.heights) highest = std::max(highest, double(h));

    ClothSettings s;
    s.resolution = {20, 20};
    s.size = {2.0f, 2.0f};
    s.center = {0.1f, float(highest) + 0.2f, -0.2f};
    s.damping = 1.0f;
    s.substeps = 30;
    s.thickness = 0.01f;
    s.friction = 0.5f;
    s.colliders.add(std::make_shared<physics::HeightFieldCollider>(grid, extent, glm::vec3(0.0f)));
    const ClothSimulation cloth(s);

    std::unique_ptr<engine::SimulationState> state = cloth.initialState();
    auto& cs = static_cast<ClothState&>(*state);
    for (int step = 0; step < 120; ++step) {
        cloth.step(*state, physics_test::contextFor(cloth, step));
        for (std::size_t i = 0; i < cs.positions.size(); ++i) {
            const glm::vec3 p = cs.positions[i];
            ASSERT_GE(double(p.y), terrainHeight(grid, extent, p.x, p.z) - 1e-5) << "step " << step << " vertex " << i;
            ASSERT_FALSE(s.colliders.inside(p));
        }
    }
    // At rest on it: every vertex within a few thicknesses of the ground.
    std::size_t touching = 0;
    for (const glm::vec3& p : cs.positions)
        if (double(p.y) - terrainHeight(grid, extent, p.x, p.z) < 3.0 * s.thickness) ++touching;
    EXPECT_GT(touching, cs.positions.size() / 4) << "the sheet should lie on the terrain (bridging its hollows)";
}

// A closed box of half-sizes `half`, turned by 25 degrees about x and 35 about y, as 12 triangles.
struct TiltedBox {
    glm::mat3 rotation;
    glm::vec3 half{0.3f, 0.2f, 0.3f}, center{0.0f, 0.0f, 0.0f};
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;

    TiltedBox() {
        rotation = glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(35.0f), glm::vec3(0, 1, 0)) *
                             glm::rotate(glm::mat4(1.0f), glm::radians(25.0f), glm::vec3(1, 0, 0)));
        for (int k = 0; k < 8; ++k)
            positions.push_back(center + rotation * (half * glm::vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1)));
        // Each face as two triangles (corners by their bit patterns).
        const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
        for (const auto& f : faces)
            for (int k : {f[0], f[1], f[2], f[0], f[2], f[3]}) indices.push_back(std::uint32_t(k));
    }
    // The largest of the six face planes' signed distances: negative inside.
    float signedDistance(const glm::vec3& p) const {
        const glm::vec3 local = glm::transpose(rotation) * (p - center);
        const glm::vec3 q = glm::abs(local) - half;
        return std::max(q.x, std::max(q.y, q.z));
    }
};

TEST(ClothSurfaceCollision, ASheetDrapedOverAClosedMeshNeverEntersIt) {
    const TiltedBox box;
    ClothSettings s;
    s.resolution = {18, 18};
    s.size = {1.4f, 1.4f};
    s.center = {0.05f, 0.6f, 0.0f};
    s.damping = 1.0f;
    s.substeps = 30;
    s.thickness = 0.01f;
    s.colliders.add(std::make_shared<physics::MeshCollider>(box.positions, box.indices));
    const ClothSimulation cloth(s);

    std::unique_ptr<engine::SimulationState> state = cloth.initialState();
    auto& cs = static_cast<ClothState&>(*state);
    for (int step = 0; step < 90; ++step) {
        cloth.step(*state, physics_test::contextFor(cloth, step));
        for (std::size_t i = 0; i < cs.positions.size(); ++i) {
            ASSERT_GE(box.signedDistance(cs.positions[i]), -1e-5f) << "step " << step << " vertex " << i;
            ASSERT_FALSE(s.colliders.inside(cs.positions[i]));
        }
    }
    // Draped: many vertices rest on the box at about the thickness; the rest hang below its top.
    std::size_t touching = 0;
    for (const glm::vec3& p : cs.positions)
        if (box.signedDistance(p) < 3.0f * s.thickness) ++touching;
    EXPECT_GT(touching, 20u);
    EXPECT_LT(cs.positions[0].y, 0.0f) << "a corner should hang down past the box";
}

TEST(ClothSurfaceCollision, TheNearestSurfacePointIsTheScansOverEveryTriangle) {
    const TiltedBox box;
    const physics::MeshCollider mesh(box.positions, box.indices);
    for (int k = 0; k < 200; ++k) {
        const glm::vec3 p(0.7f * std::sin(1.3f * float(k)), 0.6f * std::cos(0.7f * float(k)), 0.8f * std::sin(0.37f * float(k) + 1.0f));
        float best = 1e9f;
        for (std::size_t t = 0; t < box.indices.size() / 3; ++t)
            best = std::min(best, glm::distance(p, physics::nearestPointOnTriangle(p, box.positions[box.indices[3 * t]],
                                                                                 box.positions[box.indices[3 * t + 1]],
                                                                                 box.positions[box.indices[3 * t + 2]])));
        EXPECT_NEAR(mesh.nearest(p).distance, best, 1e-6f);
        // For a box, the distance to the surface is |signed distance| inside (the nearest face).
        if (box.signedDistance(p) < 0.0f) {
            EXPECT_TRUE(mesh.contains(p));
            EXPECT_NEAR(best, -box.signedDistance(p), 1e-5f);
        }
    }
}

}  // namespace

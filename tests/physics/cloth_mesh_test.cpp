// Cloth from a triangle mesh on the plugin's own code: its springs are the mesh's edges (rest
// lengths from the mesh) and one bend spring across every edge two triangles share (once per
// pair of vertices, none where an edge joins them already), counted
// here by the test's own pass over the triangles; the masses follow the triangles' areas; the
// uvs are kept; and a curved mesh pinned at two vertices hangs within its strain limit.

#include "cloth.h"
#include "stepping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace {

using physics::ClothMesh;
using physics::ClothSettings;
using physics::ClothSimulation;
using physics::ClothState;

// Half a cylinder of radius 0.3 m round the z axis, `around` x `along` vertices, its quads
// split along alternating diagonals (so the mesh is no grid of the grid cloth's kind), with
// uvs from the parameters.
std::shared_ptr<ClothMesh> halfCylinder(int around, int along) {
    auto mesh = std::make_shared<ClothMesh>();
    for (int j = 0; j < along; ++j)
        for (int i = 0; i < around; ++i) {
            const float angle = engine::kPi * float(i) / float(around - 1);
            mesh->positions.emplace_back(0.3f * std::cos(angle), 0.3f * std::sin(angle), 0.8f * float(j) / float(along - 1));
            mesh->uvs.emplace_back(float(i) / float(around - 1), float(j) / float(along - 1));
        }
    for (int j = 0; j + 1 < along; ++j)
        for (int i = 0; i + 1 < around; ++i) {
            const auto a = std::uint32_t(j * around + i), b = a + 1, c = a + std::uint32_t(around), d = c + 1;
            if ((i + j) % 2 == 0) {
                mesh->triangles.push_back({a, b, d});
                mesh->triangles.push_back({a, d, c});
            } else {
                mesh->triangles.push_back({a, b, c});
                mesh->triangles.push_back({b, d, c});
            }
        }
    return mesh;
}

ClothSettings meshCloth(std::shared_ptr<ClothMesh> mesh) {
    ClothSettings s;
    s.mesh = std::move(mesh);
    s.mass = 0.3f;
    s.damping = 2.0f;
    s.substeps = 40;
    return s;
}

TEST(ClothMesh, SpringsAreTheEdgesAndABendSpringAcrossEachSharedEdge) {
    const auto mesh = halfCylinder(7, 5);
    const ClothSimulation cloth(meshCloth(mesh));
    // The test's own count: each edge with the vertices opposite it.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (const glm::uvec3& t : mesh->triangles)
        for (int k = 0; k < 3; ++k)
            edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}].push_back(t[(k + 2) % 3]);
    std::set<std::pair<std::uint32_t, std::uint32_t>> bends;
    for (const auto& [edge, opposite] : edges)
        if (opposite.size() == 2 && !edges.count({std::min(opposite[0], opposite[1]), std::max(opposite[0], opposite[1])}))
            bends.insert({std::min(opposite[0], opposite[1]), std::max(opposite[0], opposite[1])});
    const auto& springs = cloth.system().springs();
    ASSERT_EQ(springs.size(), edges.size() + bends.size());
    std::size_t structural = 0, bend = 0;
    for (const physics::Spring& spring : springs) {
        const std::pair<std::uint32_t, std::uint32_t> key{std::min(spring.a, spring.b), std::max(spring.a, spring.b)};
        EXPECT_NEAR(spring.restLength, glm::distance(mesh->positions[spring.a], mesh->positions[spring.b]), 1e-6f);
        if (spring.stiffness == cloth.settings().stretchStiffness) {
            EXPECT_TRUE(edges.count(key)) << spring.a << "-" << spring.b << " is no edge";
            ++structural;
        } else {
            EXPECT_EQ(spring.stiffness, cloth.settings().bendStiffness);
            EXPECT_TRUE(bends.count(key)) << spring.a << "-" << spring.b << " crosses no shared edge";
            ++bend;
        }
    }
    EXPECT_EQ(structural, edges.size());
    EXPECT_EQ(bend, bends.size());

    // Masses: a third of each triangle's area per corner, of the whole cloth's mass.
    std::vector<double> area(mesh->positions.size(), 0.0);
    double total = 0.0;
    for (const glm::uvec3& t : mesh->triangles) {
        const double a = 0.5 * glm::length(glm::cross(glm::dvec3(mesh->positions[t.y] - mesh->positions[t.x]),
                                                      glm::dvec3(mesh->positions[t.z] - mesh->positions[t.x])));
        for (int k = 0; k < 3; ++k) area[t[k]] += a / 3.0;
        total += a;
    }
    double massSum = 0.0;
    for (std::size_t i = 0; i < area.size(); ++i) {
        EXPECT_NEAR(cloth.system().mass(i), 0.3 * area[i] / total, 1e-6);
        massSum += cloth.system().mass(i);
    }
    EXPECT_NEAR(massSum, 0.3, 1e-5);

    // The shape is the mesh, with its uvs.
    const auto shape = cloth.shape(*cloth.initialState());
    ASSERT_TRUE(shape->triangles());
    EXPECT_EQ(shape->triangles()->positions, mesh->positions);
    EXPECT_EQ(shape->triangles()->uvs, mesh->uvs);
    EXPECT_EQ(shape->triangles()->indices.size(), 3 * mesh->triangles.size());
}

TEST(ClothMesh, ACurvedMeshPinnedAtTwoVerticesHangsWithinItsStrainLimit) {
    const auto mesh = halfCylinder(9, 6);
    ClothSettings s = meshCloth(mesh);
    s.strainLimit = 0.03f;
    s.stretchStiffness = 60.0f;  // soft: without the limit it would stretch far more
    const std::uint32_t top = 4, far = 5 * 9 + 4;  // the crest at both ends
    s.pinnedVertices = {top, far};
    const ClothSimulation cloth(s);
    const auto state = physics_test::simulate<ClothState>(cloth, 90);
    EXPECT_EQ(state->positions[top], mesh->positions[top]);
    EXPECT_EQ(state->positions[far], mesh->positions[far]);
    EXPECT_LE(cloth.maxStructuralStrain(*state), 0.03f + 1e-5f);
    // It fell: a rim vertex, at rest level with the cylinder's axis, hangs below it.
    EXPECT_LT(state->positions[0].y, -0.05f);

    s.strainIterations = 0;
    const ClothSimulation unlimited(s);
    const auto loose = physics_test::simulate<ClothState>(unlimited, 90);
    EXPECT_GT(unlimited.maxStructuralStrain(*loose), 2.0f * 0.03f) << "the soft springs alone should stretch far past the limit";
}

}  // namespace

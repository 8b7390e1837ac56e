// The closed-mesh octree (plugins/libs/spatial) against the exact shape a mesh approximates and
// against ray parity over every triangle, on random points, boundaries and tricky alignments.

#include "closed_meshes.h"

#include <spatial/closed_mesh_octree.h>

#include <engine/error.h>

#include <gtest/gtest.h>

#include <random>

namespace {

using spatial_test::IndexedMesh;

spatial::ClosedMeshOctree buildTree(const IndexedMesh& mesh, const spatial::ClosedMeshOctreeParameters& parameters = {}) {
    spatial::ClosedMeshOctree tree;
    tree.build(mesh.positions, mesh.indices, parameters);
    return tree;
}

// Inside by ray parity, the majority of three random directions (a ray through an edge
// counts twice; two of three rays do not).
bool insideByRayParity(const IndexedMesh& mesh, const glm::vec3& point, std::mt19937& random) {
    std::normal_distribution<double> normal;
    int odd = 0;
    for (int ray = 0; ray < 3; ++ray) {
        const glm::dvec3 direction(normal(random), normal(random), normal(random));
        odd += spatial_test::rayCrossings(mesh, glm::dvec3(point), direction) % 2;
    }
    return odd >= 2;
}

glm::vec3 randomPoint(std::mt19937& random, const glm::vec3& lower, const glm::vec3& upper) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    return lower + (upper - lower) * glm::vec3(unit(random), unit(random), unit(random));
}

TEST(ClosedMeshOctree, TorusAgreesWithTheExactTorusAwayFromTheSurface) {
    const float major = 1.0f, tube = 0.35f;
    const IndexedMesh mesh = spatial_test::torusMesh(major, tube, 96, 48);
    const spatial::ClosedMeshOctree tree = buildTree(mesh);
    EXPECT_GT(tree.depth(), 2);
    // The flat facets lie inside the exact torus by at most the sagitta of the finer ring
    // spacing, r (1 - cos(pi / 48)), well under this margin.
    const float margin = 0.01f;
    std::mt19937 random(7);
    int compared = 0, insideCount = 0;
    for (int i = 0; i < 40000; ++i) {
        const glm::vec3 p = randomPoint(random, glm::vec3(-1.5f, -1.5f, -0.5f), glm::vec3(1.5f, 1.5f, 0.5f));
        const float distance = spatial_test::torusDistance(p, major, tube);
        if (std::abs(distance) < margin) continue;
        ++compared;
        insideCount += distance < 0.0f;
        ASSERT_EQ(tree.contains(p), distance < 0.0f) << "at (" << p.x << ", " << p.y << ", " << p.z << "), distance " << distance;
    }
    EXPECT_GT(compared, 35000);
    EXPECT_GT(insideCount, 3000);  // the torus fills about a sixth of the box
}

TEST(ClosedMeshOctree, OverlappingShellsAgreeWithRayParity) {
    // Two tori through each other and a box around part of both: parity, not union, is what a
    // ray counts, and the octree must count the same.
    IndexedMesh mesh = spatial_test::torusMesh(1.0f, 0.3f, 40, 20);
    mesh.append(spatial_test::torusMesh(0.8f, 0.25f, 36, 18, glm::vec3(0.5f, 0.2f, 0.1f)));
    mesh.append(spatial_test::boxMesh(glm::vec3(-0.3f, -0.2f, -0.4f), glm::vec3(0.9f, 1.1f, 0.35f)));
    std::mt19937 random(11);
    std::vector<glm::vec3> points;
    std::vector<bool> expected;
    for (int i = 0; i < 2000; ++i) {
        points.push_back(randomPoint(random, glm::vec3(-1.6f, -1.6f, -0.6f), glm::vec3(2.0f, 2.0f, 0.6f)));
        expected.push_back(insideByRayParity(mesh, points.back(), random));
    }
    EXPECT_GT(std::count(expected.begin(), expected.end(), true), 200);
    // Deep and fine, the default, and coarse: the structure changes, the answers must not.
    for (const spatial::ClosedMeshOctreeParameters parameters : {spatial::ClosedMeshOctreeParameters{1, 6}, {}, {64, 10}}) {
        const spatial::ClosedMeshOctree tree = buildTree(mesh, parameters);
        for (std::size_t i = 0; i < points.size(); ++i)
            ASSERT_EQ(tree.contains(points[i]), expected[i])
                << "leafTriangles " << parameters.leafTriangles << " at (" << points[i].x << ", " << points[i].y << ", " << points[i].z << ")";
    }
}

// A box whose faces lie on the octree's own cell planes (the root cube is centred on the
// mesh, so with a 1.02 margin some cells' centre planes are the faces): the predicates must
// decide points on those planes and the references must avoid them.
TEST(ClosedMeshOctree, AxisAlignedFacesOnCellPlanes) {
    IndexedMesh mesh = spatial_test::boxMesh(glm::vec3(-1.0f), glm::vec3(1.0f));
    mesh.append(spatial_test::boxMesh(glm::vec3(-0.5f, -0.5f, -0.5f), glm::vec3(0.0f, 0.0f, 0.0f)));  // a cavity
    const spatial::ClosedMeshOctree tree = buildTree(mesh, {1, 8});
    for (float x = -1.25f; x <= 1.25f; x += 0.125f)
        for (float y = -1.25f; y <= 1.25f; y += 0.125f)
            for (float z = -1.25f; z <= 1.25f; z += 0.125f) {
                const glm::vec3 p(x, y, z);
                const auto within = [&](float lower, float upper) {
                    return glm::all(glm::greaterThanEqual(p, glm::vec3(lower))) && glm::all(glm::lessThanEqual(p, glm::vec3(upper)));
                };
                const auto strictly = [&](float lower, float upper) {
                    return glm::all(glm::greaterThan(p, glm::vec3(lower))) && glm::all(glm::lessThan(p, glm::vec3(upper)));
                };
                const bool onSurface = (within(-1.0f, 1.0f) && !strictly(-1.0f, 1.0f)) || (within(-0.5f, 0.0f) && !strictly(-0.5f, 0.0f));
                const bool expected = onSurface || (strictly(-1.0f, 1.0f) && !within(-0.5f, 0.0f));
                ASSERT_EQ(tree.contains(p), expected) << "at (" << x << ", " << y << ", " << z << ")" << (onSurface ? ", on the surface" : "");
            }
}

TEST(ClosedMeshOctree, PointsOutsideTheMeshBoundsAndNaNAreOutside) {
    const spatial::ClosedMeshOctree tree = buildTree(spatial_test::boxMesh(glm::vec3(0.0f), glm::vec3(1.0f)));
    EXPECT_TRUE(tree.contains(glm::vec3(0.5f)));
    EXPECT_FALSE(tree.contains(glm::vec3(5.0f)));
    EXPECT_FALSE(tree.contains(glm::vec3(-1e30f, 0.5f, 0.5f)));
    EXPECT_FALSE(tree.contains(glm::vec3(std::nanf(""), 0.5f, 0.5f)));
    EXPECT_FALSE(spatial::ClosedMeshOctree().contains(glm::vec3(0.0f)));  // nothing built
}

TEST(ClosedMeshOctree, OpenMeshesAndBadInputAreErrors) {
    const auto message = [](const IndexedMesh& mesh, const spatial::ClosedMeshOctreeParameters& parameters = {}) {
        try {
            buildTree(mesh, parameters);
        } catch (const engine::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    IndexedMesh open = spatial_test::boxMesh(glm::vec3(0.0f), glm::vec3(1.0f));
    open.indices.resize(open.indices.size() - 3);  // one triangle missing
    EXPECT_NE(message(open).find("not closed: the edge from vertex"), std::string::npos) << message(open);

    IndexedMesh pastTheEnd = spatial_test::boxMesh(glm::vec3(0.0f), glm::vec3(1.0f));
    pastTheEnd.indices[4] = 8;
    EXPECT_NE(message(pastTheEnd).find("triangle 1 names vertex 8 of 8"), std::string::npos) << message(pastTheEnd);

    IndexedMesh notFinite = spatial_test::boxMesh(glm::vec3(0.0f), glm::vec3(1.0f));
    notFinite.positions[3].y = std::numeric_limits<float>::infinity();
    EXPECT_NE(message(notFinite).find("vertex 3 is not finite"), std::string::npos) << message(notFinite);

    const IndexedMesh box = spatial_test::boxMesh(glm::vec3(0.0f), glm::vec3(1.0f));
    EXPECT_NE(message(box, {0, 10}).find("leafTriangles must be at least 1"), std::string::npos);
    EXPECT_NE(message(box, {8, 17}).find("maxDepth must be in [0, 16]"), std::string::npos);
    EXPECT_EQ(message(box, {8, 0}), "no error");
}

}  // namespace

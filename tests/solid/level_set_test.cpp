// Level sets: sampling a distance bound into a narrow band, meshing it into a B-rep, booleans,
// and .vdb files (level set and fog volume; a grid that is not a level set is refused).

#include <solid/brep.h>
#include <solid/level_set.h>

#include "test_shapes.h"

#include <engine/error.h>

#include "violations_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace {

using solid::Brep;
using solid::LevelSet;

const double kPi = std::numbers::pi;

double sphereDistance(const glm::dvec3& p, const glm::dvec3& c, double r) { return glm::length(p - c) - r; }

Brep brepOf(const solid::Mesh& mesh) { return Brep::fromTriangles(mesh.points, mesh.indices); }

using solid_test::describe;

std::filesystem::path outputDir() {
    const std::filesystem::path dir = std::filesystem::path(SOLID_TEST_OUTPUT) / "level_set";
    std::filesystem::create_directories(dir);
    return dir;
}

TEST(LevelSet, SphereMeshesToAValidBrepCloseToTheSphere) {
    const double h = 0.05;
    const LevelSet ls = LevelSet::fromDistance([](const glm::dvec3& p) { return sphereDistance(p, {0, 0, 0}, 1.0); },
                                               glm::dvec3(-1), glm::dvec3(1), h);
    // Narrow band only: about (band width) x (area / h^2) voxels, far fewer than the cube's.
    EXPECT_LT(ls.activeVoxelCount(), std::size_t(7 * 4 * kPi / (h * h) * 1.3));
    EXPECT_GT(ls.activeVoxelCount(), std::size_t(5 * 4 * kPi / (h * h) * 0.8));
    EXPECT_LT(ls.valueAt({0, 0, 0}), 0.0);
    EXPECT_GT(ls.valueAt({2, 0, 0}), 0.0);
    const solid::Mesh mesh = ls.toMesh();
    double worst = 0.0;
    for (const glm::dvec3& p : mesh.points) worst = std::max(worst, std::abs(glm::length(p) - 1.0));
    EXPECT_LT(worst, 0.1 * h);
    const Brep b = brepOf(mesh);
    const solid::BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 1u);
    EXPECT_EQ(r.counts.P, 0u);
    EXPECT_NEAR(solid::volume(b), 4.0 / 3.0 * kPi, 0.01 * 4.0 / 3.0 * kPi);
}

TEST(LevelSet, TorusHasOnePassage) {
    auto torus = [](const glm::dvec3& p) {
        const double q = std::hypot(p.x, p.y) - 1.0;
        return std::hypot(q, p.z) - 0.35;
    };
    const LevelSet ls = LevelSet::fromDistance(torus, {-1.4, -1.4, -0.4}, {1.4, 1.4, 0.4}, 0.05);
    const solid::BrepReport r = solid::validate(brepOf(ls.toMesh()));
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 1u);
    EXPECT_EQ(r.counts.P, 1u);
}

TEST(LevelSet, TwoSpheresAndASphereWithACavity) {
    auto two = [](const glm::dvec3& p) {
        return std::min(sphereDistance(p, {0, 0, 0}, 1.0), sphereDistance(p, {3, 0, 0}, 1.0));
    };
    const solid::BrepReport pair = solid::validate(brepOf(LevelSet::fromDistance(two, {-1, -1, -1}, {4, 1, 1}, 0.1).toMesh()));
    EXPECT_TRUE(pair.valid()) << describe(pair);
    EXPECT_EQ(pair.counts.B, 2u);
    EXPECT_EQ(pair.counts.bodies, 2u);

    auto hollow = [](const glm::dvec3& p) {
        return std::max(sphereDistance(p, {0, 0, 0}, 1.0), -sphereDistance(p, {0.1, 0, 0}, 0.5));
    };
    const Brep b = brepOf(LevelSet::fromDistance(hollow, glm::dvec3(-1), glm::dvec3(1), 0.05).toMesh());
    const solid::BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 2u);
    EXPECT_EQ(r.counts.bodies, 1u);
    EXPECT_EQ(r.counts.cavities, 1u);
    const double exact = 4.0 / 3.0 * kPi * (1.0 - 0.125);
    EXPECT_NEAR(solid::volume(b), exact, 0.01 * exact);
}

TEST(LevelSet, AdaptivityMergesFlatRegions) {
    auto box = [](const glm::dvec3& p) {
        const glm::dvec3 q = glm::abs(p) - glm::dvec3(0.8, 0.5, 0.3);
        return glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
    };
    const LevelSet ls = LevelSet::fromDistance(box, {-0.8, -0.5, -0.3}, {0.8, 0.5, 0.3}, 0.04);
    const solid::Mesh fine = ls.toMesh(0.0);
    const solid::Mesh coarse = ls.toMesh(0.5);
    EXPECT_LT(coarse.triangleCount(), fine.triangleCount() / 2);
    double volumes[2];
    for (int i = 0; i < 2; ++i) {
        const Brep b = brepOf(i == 0 ? fine : coarse);
        const solid::BrepReport r = solid::validate(b);
        EXPECT_TRUE(r.valid()) << describe(r);
        volumes[i] = solid::volume(b);
    }
    // Meshing rounds the box's edges off (by a fraction of a voxel); adaptive meshing, which
    // also simplifies along them, rounds them more.
    EXPECT_NEAR(volumes[0], 1.6 * 1.0 * 0.6, 0.015 * 0.96);
    EXPECT_NEAR(volumes[1], 1.6 * 1.0 * 0.6, 0.035 * 0.96);
}

TEST(LevelSet, BooleansOfLevelSets) {
    const double h = 0.05;
    const LevelSet a = LevelSet::fromDistance([](const glm::dvec3& p) { return sphereDistance(p, {0, 0, 0}, 1.0); },
                                              glm::dvec3(-1), glm::dvec3(1), h);
    const LevelSet b = LevelSet::fromDistance([](const glm::dvec3& p) { return sphereDistance(p, {1, 0, 0}, 1.0); },
                                              {0, -1, -1}, {2, 1, 1}, h);
    // Two unit spheres one radius apart: the lens where they overlap has volume 5 pi / 12.
    const double sphere = 4.0 / 3.0 * kPi, lens = 5.0 * kPi / 12.0;
    EXPECT_NEAR(solid::volume(brepOf(a.unite(b).toMesh())), 2 * sphere - lens, 0.01 * sphere);
    EXPECT_NEAR(solid::volume(brepOf(a.intersect(b).toMesh())), lens, 0.01 * sphere);
    EXPECT_NEAR(solid::volume(brepOf(a.subtract(b).toMesh())), sphere - lens, 0.01 * sphere);
    const LevelSet coarse = LevelSet::fromDistance([](const glm::dvec3& p) { return glm::length(p) - 1.0; },
                                                   glm::dvec3(-1), glm::dvec3(1), 0.1);
    EXPECT_THROW(a.unite(coarse), engine::Error);
}

TEST(LevelSet, FromAMesh) {
    const solid_test::Mesh cube = solid_test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
    solid::Mesh mesh;
    mesh.points = cube.points;
    mesh.indices = cube.indices;
    const LevelSet ls = LevelSet::fromMesh(mesh, 0.05);
    // Signed distances within the band (3 voxels), the background value beyond it.
    EXPECT_NEAR(ls.valueAt({0.4, 0, 0}), -0.1, 0.01);
    EXPECT_FLOAT_EQ(float(ls.valueAt({0.1, 0, 0})), -0.15f);
    EXPECT_NEAR(ls.valueAt({0.6, 0, 0}), 0.1, 0.01);
    EXPECT_NEAR(solid::volume(brepOf(ls.toMesh())), 1.0, 0.02);
}

TEST(LevelSet, VdbFilesRoundTripAndRefuseOtherGrids) {
    const LevelSet ls = LevelSet::fromDistance([](const glm::dvec3& p) { return sphereDistance(p, {0.5, 0, 0}, 0.7); },
                                               {-0.2, -0.7, -0.7}, {1.2, 0.7, 0.7}, 0.05);
    const std::filesystem::path dir = outputDir();
    ls.write(dir / "both.vdb");
    const LevelSet back = LevelSet::read(dir / "both.vdb");
    EXPECT_EQ(back.activeVoxelCount(), ls.activeVoxelCount());
    EXPECT_DOUBLE_EQ(back.voxelSize(), 0.05);
    for (const glm::dvec3 p : {glm::dvec3(0.5, 0, 0), glm::dvec3(1.15, 0.1, 0), glm::dvec3(0, 0.3, -0.2)})
        EXPECT_FLOAT_EQ(float(back.valueAt(p)), float(ls.valueAt(p)));

    // The fog volume alone: no level set in the file.
    ls.write(dir / "fog.vdb", LevelSet::Grids::FogVolume);
    try {
        LevelSet::read(dir / "fog.vdb");
        ADD_FAILURE() << "a fog volume was read as a level set";
    } catch (const engine::Error& e) {
        EXPECT_NE(std::string(e.what()).find("no level-set grid"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("'density' (fog volume"), std::string::npos) << e.what();
    }
    try {
        LevelSet::read(dir / "both.vdb", "density");
        ADD_FAILURE() << "the density grid was read as a level set";
    } catch (const engine::Error& e) {
        EXPECT_NE(std::string(e.what()).find("is not a level set"), std::string::npos) << e.what();
    }
    EXPECT_THROW(LevelSet::read(dir / "both.vdb", "no-such-grid"), engine::Error);
    EXPECT_THROW(LevelSet::read(dir / "missing.vdb"), engine::Error);
    std::ofstream(dir / "garbage.vdb") << "not a vdb file";
    EXPECT_THROW(LevelSet::read(dir / "garbage.vdb"), engine::Error);
    EXPECT_THROW(ls.write(dir / "no-such-dir" / "x.vdb"), engine::Error);
}

TEST(LevelSet, BadParameters) {
    auto f = [](const glm::dvec3& p) { return glm::length(p) - 1.0; };
    EXPECT_THROW(LevelSet::fromDistance(f, glm::dvec3(-1), glm::dvec3(1), 0.0), engine::Error);
    EXPECT_THROW(LevelSet::fromDistance(f, glm::dvec3(-1), glm::dvec3(1), 0.1, 0.5), engine::Error);
    EXPECT_THROW(LevelSet::fromDistance(f, glm::dvec3(1), glm::dvec3(-1), 0.1), engine::Error);
    EXPECT_THROW(LevelSet::fromDistance(f, glm::dvec3(-1), glm::dvec3(1), 1e-4), engine::Error);
    // Nothing inside the box: an empty level set meshes to nothing.
    const LevelSet none = LevelSet::fromDistance([](const glm::dvec3&) { return 5.0; }, glm::dvec3(-1), glm::dvec3(1), 0.1);
    EXPECT_TRUE(none.empty());
    EXPECT_EQ(none.toMesh().triangleCount(), 0u);
}

}  // namespace

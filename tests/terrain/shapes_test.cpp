// The ray-marched height field against the triangle mesh of the same grid (same hits, normals
// and uvs), its tessellation, and the planet's mesh.

#include "heightfield_shape.h"
#include "planet.h"
#include "plugin_test_support.h"
#include <terrain/random.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <memory>

namespace {

// Closest hit of a ray with a triangle mesh, by brute force (Möller-Trumbore in double).
bool meshHit(const engine::TriangleMesh& mesh, const engine::Ray& ray, double& tBest, glm::dvec3& normal) {
    tBest = std::numeric_limits<double>::infinity();
    const glm::dvec3 o(ray.origin), d(ray.direction);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]), b(mesh.positions[mesh.indices[3 * t + 1]]),
            c(mesh.positions[mesh.indices[3 * t + 2]]);
        const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
        const double det = glm::dot(e1, p);
        if (det == 0.0) continue;
        const glm::dvec3 s = o - a;
        const double u = glm::dot(s, p) / det;
        const glm::dvec3 q = glm::cross(s, e1);
        const double v = glm::dot(d, q) / det;
        const double hitT = glm::dot(e2, q) / det;
        if (u < 0 || v < 0 || u + v > 1 || hitT <= ray.tMin || hitT >= ray.tMax || hitT >= tBest) continue;
        tBest = hitT;
        normal = glm::normalize(glm::cross(e1, e2));
    }
    return tBest < std::numeric_limits<double>::infinity();
}

TEST(TerrainHeightField, RayMarchingHitsWhatTheMeshHits) {
    terrain::FractalParams p;
    p.exponent = 6;
    p.d = 8.0;
    p.seed = 21;
    p.threads = 1;
    const terrain::Surface surface(std::make_shared<terrain::HeightGrid>(terrain::generate(p)), 64.0f, false);
    const engine::TriangleMesh mesh = surface.fullMesh();
    const terrain::HeightFieldShape shape(surface);
    ASSERT_EQ(shape.primitiveCount(), 16u);  // 64 cells = 4 x 4 tiles of 16

    terrain::SplitMix64 stream(99);
    auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * terrain::uniformOpen(stream.next()); };
    int hits = 0, misses = 0;
    for (int i = 0; i < 400; ++i) {
        engine::Ray ray;
        ray.origin = glm::vec3(uniform(-40, 40), uniform(20, 60), uniform(-40, 40));
        const glm::vec3 target(uniform(-32, 32), uniform(-10, 10), uniform(-32, 32));
        ray.direction = glm::normalize(target - ray.origin) * float(uniform(0.5, 2.0));  // not unit length
        double expectedT = 0.0;
        glm::dvec3 expectedNormal(0.0);
        const bool expected = meshHit(mesh, ray, expectedT, expectedNormal);

        // The nearest hit over all tiles, as Embree would combine them.
        engine::ShapeHit best;
        bool any = false;
        for (std::uint32_t tile = 0; tile < shape.primitiveCount(); ++tile) {
            engine::Ray clipped = ray;
            clipped.tMax = best.t;
            engine::ShapeHit hit;
            if (shape.intersect(clipped, tile, hit)) best = hit, any = true;
            const engine::Bounds3 box = shape.primitiveBounds(tile);
            ASSERT_LE(box.lower.y, box.upper.y);
        }
        ASSERT_EQ(any, expected) << "ray " << i;
        bool blocked = false;
        for (std::uint32_t tile = 0; tile < shape.primitiveCount(); ++tile) blocked = blocked || shape.occluded(ray, tile);
        EXPECT_EQ(blocked, expected) << "ray " << i;
        if (!any) {
            ++misses;
            continue;
        }
        ++hits;
        EXPECT_NEAR(best.t, expectedT, 1e-4 * expectedT) << "ray " << i;
        EXPECT_GT(glm::dot(glm::normalize(glm::dvec3(best.geometricNormal)), expectedNormal), 0.9999) << "ray " << i;
        EXPECT_NEAR(glm::length(best.shadingNormal), 1.0f, 1e-5f);
        EXPECT_GT(best.shadingNormal.y, 0.0f);
    }
    EXPECT_GT(hits, 100);
    EXPECT_GT(misses, 10);
}

TEST(TerrainHeightField, TessellationFollowsTheTolerance) {
    terrain::FractalParams p;
    p.exponent = 8;
    p.H = 1.5;
    p.d = 10.0;
    p.threads = 1;
    const terrain::HeightFieldShape shape(
        terrain::Surface(std::make_shared<terrain::HeightGrid>(terrain::generate(p)), 256.0f, false));
    const engine::TriangleMesh coarse = shape.tessellate(shape.lod().nodeError(0, 0, 0));
    const engine::TriangleMesh fine = shape.tessellate(0.0f);
    EXPECT_EQ(coarse.triangleCount(), 2u * 32u * 32u);   // the root patch
    EXPECT_EQ(fine.triangleCount(), 2u * 256u * 256u);   // full resolution
    EXPECT_NO_THROW(engine::validateMesh(fine, "tessellation"));
    const engine::TriangleMesh invalid = shape.tessellate(std::numeric_limits<float>::quiet_NaN());
    EXPECT_EQ(invalid.triangleCount(), fine.triangleCount());
}

TEST(TerrainPlanet, SubdividedIcosahedronFacesOutwards) {
    terrain::PlanetParams params;
    params.subdivisions = 4;
    params.d = 0.03;
    const engine::TriangleMesh mesh = terrain::buildPlanet(params);
    EXPECT_EQ(mesh.positions.size(), 10u * 256u + 2u);  // 10 * 4^k + 2 vertices
    EXPECT_EQ(mesh.triangleCount(), 20u * 256u);
    EXPECT_NO_THROW(engine::validateMesh(mesh, "planet"));
    double lowest = 10.0, highest = 0.0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]), b(mesh.positions[mesh.indices[3 * t + 1]]),
            c(mesh.positions[mesh.indices[3 * t + 2]]);
        ASSERT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0) << "triangle " << t << " faces inwards";
    }
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const double r = glm::length(glm::dvec3(mesh.positions[i]));
        lowest = std::min(lowest, r), highest = std::max(highest, r);
        ASSERT_GT(glm::dot(mesh.normals[i], mesh.positions[i]), 0.0f);
    }
    EXPECT_LT(lowest, 1.0);
    EXPECT_GT(highest, 1.0);
    EXPECT_LT(highest - lowest, 0.5);

    // An ocean raises everything below sea level to it; the same seed gives the same planet.
    params.ocean = true;
    const engine::TriangleMesh withOcean = terrain::buildPlanet(params);
    for (const glm::vec3& p : withOcean.positions) ASSERT_GE(glm::length(p), 1.0f - 1e-6f);
    params.ocean = false;
    EXPECT_EQ(terrain::buildPlanet(params).positions, mesh.positions);
}

class TerrainPlanetPlugin : public plugintest::PluginTest {
protected:
    TerrainPlanetPlugin() : PluginTest("terrain") {}
};

TEST_F(TerrainPlanetPlugin, ErrorsNameTheKey) {
    EXPECT_EQ(creationError(R"({"type": "terrain.planet", "subdivisions": 10})").keyPath, "geometry.subdivisions");
    EXPECT_EQ(creationError(R"({"type": "terrain.planet", "H": 0})").keyPath, "geometry.H");
    EXPECT_EQ(creationError(R"({"type": "terrain.planet", "d": -0.1})").keyPath, "geometry.d");
    EXPECT_EQ(creationError(R"({"type": "terrain.planet", "radius": 0})").keyPath, "geometry.radius");
    EXPECT_EQ(creationError(R"({"type": "terrain.fractal", "representation": "voxels"})").keyPath, "geometry.representation");
    const auto s = shape(R"({"type": "terrain.fractal", "size": 65, "representation": "heightfield"})");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->triangles(), nullptr);
    EXPECT_EQ(s->primitiveCount(), 16u);
}

}  // namespace

// The "shapes" plugin, loaded from build/plugins: bounds, triangle counts and orientation of
// the meshes, the exact sphere against analytic intersections, its tessellation's chord error,
// and located errors for bad parameters.

#include "plugin_test_support.h"

#include <engine/raster.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using engine::Category;
using engine::Ray;
using engine::ShapeHit;
using engine::TriangleMesh;

// The sphere's rasterizer extension (tessellate), which it has.
const engine::RasterShape& raster(const engine::Shape& shape) {
    const engine::RasterShape* extension = engine::rasterShape(shape);
    if (!extension) throw std::logic_error("the shape has no rasterizer extension");
    return *extension;
}

class ShapesPlugin : public plugintest::PluginTest {
protected:
    ShapesPlugin() : PluginTest("shapes") {}

    // The triangles of a mesh shape (a copy: the shape dies with the temporary geometry).
    TriangleMesh meshOf(std::string_view json) {
        const std::shared_ptr<const engine::Shape> s = shape(json);
        if (!s || !s->triangles()) {
            ADD_FAILURE() << "no triangle shape for " << json;
            return {};
        }
        EXPECT_EQ(s->primitiveCount(), 0u);
        return *s->triangles();
    }
};

void expectBounds(const engine::Bounds3& b, glm::vec3 lower, glm::vec3 upper, float eps = 1e-5f) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b.lower[i], lower[i], eps) << "axis " << i;
        EXPECT_NEAR(b.upper[i], upper[i], eps) << "axis " << i;
    }
}

glm::dvec3 corner(const TriangleMesh& mesh, std::size_t triangle, int c) {
    return glm::dvec3(mesh.positions[mesh.indices[3 * triangle + std::size_t(c)]]);
}

glm::dvec3 faceNormal(const TriangleMesh& mesh, std::size_t t) {
    return glm::cross(corner(mesh, t, 1) - corner(mesh, t, 0), corner(mesh, t, 2) - corner(mesh, t, 0));
}

double totalArea(const TriangleMesh& mesh) {
    double area = 0.0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) area += 0.5 * glm::length(faceNormal(mesh, t));
    return area;
}

// Every triangle is counter-clockwise seen from outside: its normal points away from
// `inside(centroid)`, the nearest point of the solid's core (centre, axis or plane).
template <class Inside>
void expectOutwardTriangles(const TriangleMesh& mesh, Inside inside) {
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::dvec3 centroid = (corner(mesh, t, 0) + corner(mesh, t, 1) + corner(mesh, t, 2)) / 3.0;
        const glm::dvec3 n = faceNormal(mesh, t);
        ASSERT_GT(glm::length(n), 0.0) << "degenerate triangle " << t;
        ASSERT_GT(glm::dot(n, centroid - inside(centroid)), 0.0) << "triangle " << t << " faces inwards";
        // Vertex normals agree with the face they belong to.
        for (int c = 0; c < 3; ++c) {
            ASSERT_GT(glm::dot(glm::dvec3(mesh.normals[mesh.indices[3 * t + std::size_t(c)]]), n), 0.0)
                << "triangle " << t << " corner " << c;
        }
    }
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 closestPointOnTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// The largest distance between the tessellation and the sphere: a triangle with its corners on
// the sphere is inside it, furthest at its point closest to the centre.
double chordError(const TriangleMesh& mesh, glm::dvec3 center, double radius) {
    double error = 0.0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::dvec3 q = closestPointOnTriangle(center, corner(mesh, t, 0), corner(mesh, t, 1), corner(mesh, t, 2));
        error = std::max(error, radius - glm::length(q - center));
    }
    return error;
}

// The analytic nearest root of |o + t d - c| = r with t > 0 in long double, or -1.
long double analyticT(glm::dvec3 o, glm::dvec3 d, glm::dvec3 c, double r) {
    const long double fx = o.x - c.x, fy = o.y - c.y, fz = o.z - c.z;
    const long double a = (long double)d.x * d.x + (long double)d.y * d.y + (long double)d.z * d.z;
    const long double b = fx * d.x + fy * d.y + fz * d.z;
    const long double cc = fx * fx + fy * fy + fz * fz - (long double)r * r;
    const long double disc = b * b - a * cc;
    if (disc < 0) return -1;
    const long double s = std::sqrt(disc);
    const long double t0 = (-b - s) / a, t1 = (-b + s) / a;
    return t0 > 0 ? t0 : (t1 > 0 ? t1 : -1);
}

glm::vec2 expectedUv(glm::dvec3 n) {
    double phi = std::atan2(-n.z, n.x);
    if (phi < 0) phi += 2 * std::numbers::pi;
    return {float(phi / (2 * std::numbers::pi)), float(1.0 - std::acos(std::clamp(n.y, -1.0, 1.0)) / std::numbers::pi)};
}

}  // namespace

TEST_F(ShapesPlugin, RegistersEveryGeometryType) {
    std::vector<std::string> names;
    for (const engine::TypeInfo* info : registry_.types(Category::Geometry)) names.push_back(info->type);
    EXPECT_EQ(names, (std::vector<std::string>{"box", "cylinder", "disk", "quad", "sphere", "trianglemesh"}));
    ASSERT_EQ(host_.libraries().size(), 1u);
    EXPECT_EQ(host_.libraries()[0].name, "shapes");
}

TEST_F(ShapesPlugin, SphereIsProceduralWithDefaultUnitRadius) {
    const auto sphere = shape(R"({"type": "sphere"})");
    ASSERT_NE(sphere, nullptr);
    EXPECT_EQ(sphere->triangles(), nullptr);
    EXPECT_EQ(sphere->primitiveCount(), 1u);
    expectBounds(sphere->bounds(), glm::vec3(-1.0f), glm::vec3(1.0f));
    expectBounds(sphere->primitiveBounds(0), glm::vec3(-1.0f), glm::vec3(1.0f));
}

TEST_F(ShapesPlugin, SphereBoundsFollowCenterAndRadius) {
    const auto sphere = shape(R"({"type": "sphere", "radius": 2.5, "center": [1, -2, 3]})");
    expectBounds(sphere->bounds(), {-1.5f, -4.5f, 0.5f}, {3.5f, 0.5f, 5.5f});
}

TEST_F(ShapesPlugin, SphereIsStaticAndSharesOneShape) {
    const auto geometry = createGeometry(plugintest::parseProperties(R"({"type": "sphere"})"));
    EXPECT_FALSE(geometry->isAnimated());
    EXPECT_EQ(geometry->evaluate(0.0), geometry->evaluate(5.0));
}

TEST_F(ShapesPlugin, SphereHitsMatchAnalyticRoots) {
    const glm::dvec3 center(0.5, -1.0, 2.0);
    const double radius = 1.5;
    const auto sphere = shape(R"({"type": "sphere", "radius": 1.5, "center": [0.5, -1, 2]})");
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> coordinate(-4.0f, 4.0f);
    int hits = 0, misses = 0;
    for (int i = 0; i < 2000; ++i) {
        Ray ray;
        ray.origin = glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng));
        // Aimed near the sphere, direction of arbitrary length.
        const glm::vec3 target = glm::vec3(center) + 0.8f * glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng));
        ray.direction = (target - ray.origin) * (0.25f + float(i % 7));
        const long double expected = analyticT(ray.origin, ray.direction, center, radius);
        ShapeHit hit;
        const bool found = sphere->intersect(ray, 0, hit);
        ASSERT_EQ(found, expected > 0) << "ray " << i;
        ASSERT_EQ(sphere->occluded(ray, 0), found) << "ray " << i;
        if (!found) {
            ++misses;
            continue;
        }
        ++hits;
        ASSERT_NEAR(double(hit.t), double(expected), 1e-6 * double(expected)) << "ray " << i;
        const glm::dvec3 n = (glm::dvec3(ray.origin) + double(expected) * glm::dvec3(ray.direction) - center) / radius;
        ASSERT_NEAR(glm::length(glm::dvec3(hit.geometricNormal)), 1.0, 1e-5);
        ASSERT_NEAR(glm::distance(glm::dvec3(hit.geometricNormal), n), 0.0, 1e-4) << "ray " << i;
        ASSERT_EQ(hit.shadingNormal, hit.geometricNormal);
        const glm::vec2 uv = expectedUv(n);
        if (std::abs(n.y) < 0.999 && std::abs(uv.x - 0.5f) < 0.499f) {  // away from the poles and the seam
            ASSERT_NEAR(hit.uv.x, uv.x, 1e-4) << "ray " << i;
        }
        ASSERT_NEAR(hit.uv.y, uv.y, 1e-4) << "ray " << i;
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(misses, 100);
}

TEST_F(ShapesPlugin, SphereUvAtKnownPoints) {
    const auto sphere = shape(R"({"type": "sphere"})");
    struct Case {
        glm::vec3 origin, direction;
        glm::vec2 uv;
    };
    for (const Case& c : {Case{{0, 0, 10}, {0, 0, -1}, {0.75f, 0.5f}},   // front (+z)
                          Case{{10, 0, 0}, {-1, 0, 0}, {0.0f, 0.5f}},    // +x
                          Case{{0, 0, -10}, {0, 0, 1}, {0.25f, 0.5f}},   // back (-z)
                          Case{{-10, 0, 0}, {1, 0, 0}, {0.5f, 0.5f}},    // -x
                          Case{{0, -10, 0}, {0, 1, 0}, {0.0f, 0.0f}}}) {  // south pole: v = 0
        Ray ray;
        ray.origin = c.origin;
        ray.direction = c.direction;
        ShapeHit hit;
        ASSERT_TRUE(sphere->intersect(ray, 0, hit));
        EXPECT_FLOAT_EQ(hit.t, 9.0f);
        EXPECT_NEAR(hit.uv.x, c.uv.x, 1e-6);
        EXPECT_NEAR(hit.uv.y, c.uv.y, 1e-6);
        EXPECT_NEAR(glm::dot(hit.geometricNormal, -c.direction), 1.0f, 1e-6);
    }
}

TEST_F(ShapesPlugin, SphereRespectsRayInterval) {
    const auto sphere = shape(R"({"type": "sphere"})");
    Ray ray;
    ray.origin = {0, 0, 5};
    ray.direction = {0, 0, -1};
    ShapeHit hit;
    ray.tMax = 3.9f;  // before the near side (t = 4)
    EXPECT_FALSE(sphere->intersect(ray, 0, hit));
    EXPECT_FALSE(sphere->occluded(ray, 0));
    ray.tMax = engine::kInfinity;
    ray.tMin = 4.5f;  // past the near side: the far side (t = 6)
    ASSERT_TRUE(sphere->intersect(ray, 0, hit));
    EXPECT_FLOAT_EQ(hit.t, 6.0f);
    EXPECT_NEAR(hit.geometricNormal.z, -1.0f, 1e-6) << "the normal faces the outside, also from within";
    ray.tMin = 6.0f;  // t must be strictly greater than tMin
    EXPECT_FALSE(sphere->intersect(ray, 0, hit));
    ray.tMin = 0.0f;
    ray.direction = {0, 0, 1};  // pointing away
    EXPECT_FALSE(sphere->intersect(ray, 0, hit));
    ray.direction = {0, 0, 0};  // no direction at all
    EXPECT_FALSE(sphere->intersect(ray, 0, hit));
}

TEST_F(ShapesPlugin, SphereFromInsideHitsTheFarSide) {
    const auto sphere = shape(R"({"type": "sphere", "radius": 2})");
    Ray ray;
    ray.origin = {0, 0, 0};
    ray.direction = {0, 0.5f, 0};
    ShapeHit hit;
    ASSERT_TRUE(sphere->intersect(ray, 0, hit));
    EXPECT_FLOAT_EQ(hit.t, 4.0f);
    EXPECT_NEAR(hit.uv.y, 1.0f, 1e-6) << "the north pole";
}

TEST_F(ShapesPlugin, SphereStaysExactForDistantAndGrazingRays) {
    // From 1e5 and 1e7 radii away, b^2 - ac in float would cancel to nothing.
    const auto sphere = shape(R"({"type": "sphere", "radius": 1})");
    for (const double distance : {1e5, 1e7}) {
        for (const double offset : {0.0, 0.5, 0.99, 0.99999}) {
            Ray ray;
            ray.origin = glm::vec3(float(offset), 0.0f, float(distance));
            ray.direction = {0, 0, -1};
            ShapeHit hit;
            ASSERT_TRUE(sphere->intersect(ray, 0, hit)) << distance << " " << offset;
            const double expected = double(ray.origin.z) - std::sqrt(1.0 - double(ray.origin.x) * double(ray.origin.x));
            // Within the rounding of the float result itself.
            const double ulp = double(std::nextafter(float(expected), engine::kInfinity) - float(expected));
            EXPECT_LE(std::abs(double(hit.t) - expected), ulp) << distance << " " << offset;
            // The normal comes from the exact root, not from the rounded t.
            EXPECT_NEAR(hit.geometricNormal.x, ray.origin.x, 1e-6) << distance << " " << offset;
        }
        Ray past;
        past.origin = glm::vec3(1.00001f, 0.0f, float(distance));
        past.direction = {0, 0, -1};
        ShapeHit hit;
        EXPECT_FALSE(sphere->intersect(past, 0, hit)) << distance;
    }
}

TEST_F(ShapesPlugin, SphereTessellationMeetsTheChordTolerance) {
    const glm::dvec3 center(1.0, 2.0, -3.0);
    const double radius = 2.0;
    const auto sphere = shape(R"({"type": "sphere", "radius": 2, "center": [1, 2, -3]})");
    std::size_t previousTriangles = 0;
    for (const float tolerance : {1.0f, 0.1f, 0.01f, 0.001f}) {
        const TriangleMesh mesh = raster(*sphere).tessellate(tolerance);
        ASSERT_NO_THROW(engine::validateMesh(mesh, "tessellation"));
        ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
        ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
        const double error = chordError(mesh, center, radius);
        EXPECT_LE(error, tolerance) << "tolerance " << tolerance;
        // Not wastefully fine either: within a factor of 3 of the tolerance.
        if (tolerance < 0.5f * radius) {
            EXPECT_GE(error, tolerance / 3.0) << "tolerance " << tolerance;
        }
        EXPECT_GT(mesh.triangleCount(), previousTriangles);
        previousTriangles = mesh.triangleCount();
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::dvec3 p(mesh.positions[i]);
            ASSERT_NEAR(glm::length(p - center), radius, 1e-5) << "vertex " << i;
            ASSERT_NEAR(glm::distance(glm::dvec3(mesh.normals[i]), (p - center) / radius), 0.0, 1e-5) << "vertex " << i;
            ASSERT_GE(mesh.uvs[i].x, 0.0f);
            ASSERT_LE(mesh.uvs[i].x, 1.0f);
            ASSERT_NEAR(mesh.uvs[i].y, expectedUv((p - center) / radius).y, 1e-5) << "vertex " << i;
        }
        expectOutwardTriangles(mesh, [&](glm::dvec3) { return center; });
    }
}

TEST_F(ShapesPlugin, SphereTessellationUvsMatchRayTracedUvs) {
    // A textured sphere must look the same in the viewer as in the ray tracer.
    const auto sphere = shape(R"({"type": "sphere"})");
    const TriangleMesh mesh = raster(*sphere).tessellate(0.01f);
    int compared = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 p = mesh.positions[i];
        if (std::abs(p.y) > 0.99f || mesh.uvs[i].x < 0.01f || mesh.uvs[i].x > 0.99f) continue;  // poles, seam
        Ray ray;
        ray.origin = 3.0f * p;
        ray.direction = -p;
        ShapeHit hit;
        ASSERT_TRUE(sphere->intersect(ray, 0, hit));
        ASSERT_NEAR(hit.uv.x, mesh.uvs[i].x, 1e-4) << "vertex " << i;
        ASSERT_NEAR(hit.uv.y, mesh.uvs[i].y, 1e-4) << "vertex " << i;
        ++compared;
    }
    EXPECT_GT(compared, 100);
}

TEST_F(ShapesPlugin, SphereTessellationIsCapped) {
    const auto sphere = shape(R"({"type": "sphere", "radius": 1000})");
    const std::size_t cap = raster(*sphere).tessellate(1e-9f).triangleCount();
    EXPECT_EQ(cap, 1024u * (2u * 512u - 2u));
    EXPECT_EQ(raster(*sphere).tessellate(0.0f).triangleCount(), cap);
    EXPECT_EQ(raster(*sphere).tessellate(-1.0f).triangleCount(), cap);
    EXPECT_EQ(raster(*sphere).tessellate(std::nanf("")).triangleCount(), cap);
    // A huge tolerance still gives a closed solid.
    EXPECT_EQ(raster(*sphere).tessellate(1e9f).triangleCount(), 6u * (2u * 3u - 2u));
}

TEST_F(ShapesPlugin, SphereRejectsBadParameters) {
    engine::Diagnostic d = creationError(R"({"type": "sphere", "radius": 0})");
    EXPECT_EQ(d.keyPath, "geometry.radius");
    EXPECT_EQ(d.loc.toString(), "test.json:1:30");
    d = creationError(R"({"type": "sphere", "radius": -2})");
    EXPECT_EQ(d.keyPath, "geometry.radius");
    d = creationError(R"({"type": "sphere", "center": [1, 2]})");
    EXPECT_EQ(d.keyPath, "geometry.center");
    d = creationError(R"({"type": "sphere", "radus": 2})");
    EXPECT_EQ(d.keyPath, "geometry.radus");
    EXPECT_NE(d.message.find("radius"), std::string::npos) << d.message;
}

TEST_F(ShapesPlugin, QuadLiesInXyPlaneFacingPlusZ) {
    const TriangleMesh mesh = meshOf(R"({"type": "quad", "size": [2, 4]})");
    EXPECT_EQ(mesh.triangleCount(), 2u);
    EXPECT_EQ(mesh.positions.size(), 4u);
    expectBounds(mesh.bounds(), {-1, -2, 0}, {1, 2, 0});
    EXPECT_NEAR(totalArea(mesh), 8.0, 1e-6);
    for (std::size_t t = 0; t < 2; ++t) EXPECT_GT(faceNormal(mesh, t).z, 0.0);
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(mesh.normals[i], glm::vec3(0, 0, 1));
        // uv (0, 0) at the lower left corner, (1, 1) at the upper right.
        EXPECT_FLOAT_EQ(mesh.uvs[i].x, (mesh.positions[i].x + 1.0f) / 2.0f);
        EXPECT_FLOAT_EQ(mesh.uvs[i].y, (mesh.positions[i].y + 2.0f) / 4.0f);
    }
    expectBounds(meshOf(R"({"type": "quad"})").bounds(), {-0.5f, -0.5f, 0}, {0.5f, 0.5f, 0});
}

TEST_F(ShapesPlugin, BoxHasFlatOutwardFaces) {
    const TriangleMesh mesh = meshOf(R"({"type": "box", "size": [1, 2, 3]})");
    EXPECT_EQ(mesh.triangleCount(), 12u);
    EXPECT_EQ(mesh.positions.size(), 24u);
    expectBounds(mesh.bounds(), {-0.5f, -1, -1.5f}, {0.5f, 1, 1.5f});
    EXPECT_NEAR(totalArea(mesh), 2.0 * (1 * 2 + 2 * 3 + 3 * 1), 1e-5);
    expectOutwardTriangles(mesh, [](glm::dvec3) { return glm::dvec3(0.0); });
    for (std::size_t t = 0; t < 12; ++t) {
        const glm::dvec3 n = glm::normalize(faceNormal(mesh, t));
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[3 * t + std::size_t(c)];
            EXPECT_NEAR(glm::distance(glm::dvec3(mesh.normals[v]), n), 0.0, 1e-6) << "flat normals";
        }
    }
    // Each face maps the whole uv square.
    for (std::size_t face = 0; face < 6; ++face) {
        engine::Bounds3 uv;
        for (std::size_t v = 4 * face; v < 4 * face + 4; ++v) uv.extend(glm::vec3(mesh.uvs[v], 0.0f));
        expectBounds(uv, {0, 0, 0}, {1, 1, 0});
    }
    expectBounds(meshOf(R"({"type": "box"})").bounds(), glm::vec3(-0.5f), glm::vec3(0.5f));
    EXPECT_EQ(creationError(R"({"type": "box", "size": [1, 0, 1]})").keyPath, "geometry.size[1]");
}

TEST_F(ShapesPlugin, DiskIsAFanFacingPlusZ) {
    const TriangleMesh mesh = meshOf(R"({"type": "disk", "radius": 2, "segments": 16})");
    EXPECT_EQ(mesh.triangleCount(), 16u);
    EXPECT_EQ(mesh.positions.size(), 17u);
    expectBounds(mesh.bounds(), {-2, -2, 0}, {2, 2, 0});
    EXPECT_NEAR(totalArea(mesh), 0.5 * 16 * 4 * std::sin(2 * std::numbers::pi / 16), 1e-5);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) EXPECT_GT(faceNormal(mesh, t).z, 0.0);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        EXPECT_FLOAT_EQ(mesh.uvs[i].x, 0.5f + mesh.positions[i].x / 4.0f);
        EXPECT_FLOAT_EQ(mesh.uvs[i].y, 0.5f + mesh.positions[i].y / 4.0f);
    }
    EXPECT_EQ(meshOf(R"({"type": "disk"})").triangleCount(), 64u);
}

TEST_F(ShapesPlugin, CylinderAroundYWithCaps) {
    const TriangleMesh mesh = meshOf(R"({"type": "cylinder", "radius": 1, "height": 2, "segments": 32})");
    EXPECT_EQ(mesh.triangleCount(), 32u * 2 + 32u * 2);
    expectBounds(mesh.bounds(), {-1, -1, -1}, {1, 1, 1});
    // The side faces away from the axis, the caps away from the middle.
    expectOutwardTriangles(mesh, [](glm::dvec3 p) {
        const bool cap = std::abs(std::abs(p.y) - 1.0) < 1e-6;
        return cap ? glm::dvec3(p.x, 0.0, p.z) : glm::dvec3(0.0, p.y, 0.0);
    });
    const double sideArea = 32 * 2 * 2 * std::sin(std::numbers::pi / 32);
    const double capArea = 0.5 * 32 * std::sin(2 * std::numbers::pi / 32);
    EXPECT_NEAR(totalArea(mesh), sideArea + 2 * capArea, 1e-4);

    const TriangleMesh open = meshOf(R"({"type": "cylinder", "segments": 8, "caps": false})");
    EXPECT_EQ(open.triangleCount(), 16u);
    EXPECT_NEAR(totalArea(open), 8 * 2 * std::sin(std::numbers::pi / 8), 1e-5);
}

TEST_F(ShapesPlugin, SegmentsMustBeInRange) {
    EXPECT_EQ(creationError(R"({"type": "cylinder", "segments": 2})").keyPath, "geometry.segments");
    EXPECT_EQ(creationError(R"({"type": "disk", "segments": 5000})").keyPath, "geometry.segments");
    EXPECT_EQ(creationError(R"({"type": "disk", "segments": 8.5})").keyPath, "geometry.segments");
    EXPECT_EQ(meshOf(R"({"type": "disk", "segments": 3})").triangleCount(), 3u);
    EXPECT_EQ(meshOf(R"({"type": "disk", "segments": 4096})").triangleCount(), 4096u);
}

TEST_F(ShapesPlugin, TriangleMeshFromNestedOrFlatArrays) {
    const TriangleMesh nested = meshOf(R"({"type": "trianglemesh",
        "positions": [[0, 0, 0], [2, 0, 0], [2, 3, 0], [0, 3, 1]],
        "indices": [0, 1, 2, 0, 2, 3],
        "normals": [[0, 0, 2], [0, 0, 1], [0, 0, 1], [0, 0, 1]],
        "uvs": [[0, 0], [1, 0], [1, 1], [0, 1]]})");
    EXPECT_EQ(nested.triangleCount(), 2u);
    expectBounds(nested.bounds(), {0, 0, 0}, {2, 3, 1});
    EXPECT_EQ(nested.normals[0], glm::vec3(0, 0, 1)) << "normals are normalised";
    EXPECT_EQ(nested.uvs[2], glm::vec2(1, 1));

    const TriangleMesh flat = meshOf(R"({"type": "trianglemesh",
        "positions": [0, 0, 0, 2, 0, 0, 2, 3, 0, 0, 3, 1], "indices": [0, 1, 2, 0, 2, 3],
        "uvs": [0, 0, 1, 0, 1, 1, 0, 1]})");
    EXPECT_EQ(flat.positions, nested.positions);
    EXPECT_EQ(flat.indices, nested.indices);
    EXPECT_EQ(flat.uvs, nested.uvs);
    EXPECT_TRUE(flat.normals.empty());
}

TEST_F(ShapesPlugin, TriangleMeshErrorsAreLocated) {
    struct Case {
        const char* json;
        const char* keyPath;
        const char* location;
        const char* message;
    };
    const Case cases[] = {
        {R"({"type": "trianglemesh", "indices": [0, 1, 2]})", "geometry.positions", "test.json:1:1", "required"},
        {R"({"type": "trianglemesh", "positions": [[0, 0, 0], [1, 0], [0, 1, 0]], "indices": [0, 1, 2]})",
         "geometry.positions[1]", "test.json:1:51", "3 numbers"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1], "indices": [0, 1, 2]})",
         "geometry.positions", "test.json:1:39", "multiple of 3"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, "y", 0], "indices": [0, 1, 2]})",
         "geometry.positions[7]", "test.json:1:61", "expected a number"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1e39, 0], "indices": [0, 1, 2]})",
         "geometry.positions[7]", "test.json:1:61", "float"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0], "indices": [0, 1, 5]})",
         "geometry.indices", "test.json:1:79", "refers to vertex 5 of 3"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0], "indices": [0, -1, 2]})",
         "geometry.indices[1]", "test.json:1:83", "whole number"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0], "indices": [0, 1]})",
         "geometry.indices", "test.json:1:79", "multiple of 3"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0], "indices": [0, 1, 2],
             "normals": [0, 0, 1, 0, 0, 1]})",
         "geometry.normals", "test.json:2:25", "normals and positions differ in count"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0], "indices": [0, 1, 2],
             "normals": [0, 0, 1, 0, 0, 0, 0, 0, 1]})",
         "geometry.normals", "test.json:2:25", "normal 1 has no direction"},
        {R"({"type": "trianglemesh", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0], "indices": [0, 1, 2],
             "uvs": [[0, 0], [1, 0]]})",
         "geometry.uvs", "test.json:2:21", "uvs and positions differ in count"},
    };
    for (const Case& c : cases) {
        const engine::Diagnostic d = creationError(c.json);
        EXPECT_EQ(d.keyPath, c.keyPath) << c.json;
        EXPECT_EQ(d.loc.toString(), c.location) << c.json;
        EXPECT_NE(d.message.find(c.message), std::string::npos) << d.message;
    }
}

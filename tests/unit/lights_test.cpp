// Built-in lights and environments: sample/pdf consistency, solid angles by sampling against
// direct integration, light shapes, and the image environment's orientation and density.

#include "render/sampling.h"
#include "shading_test_support.h"

#include <engine/image.h>
#include <engine/light.h>
#include <engine/raster.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace engine;
using engine::test::integrateSphere;
using engine::test::make;
using engine::test::sceneErrorOf;
using engine::test::TempDir;

namespace {

// Where the ray from `origin` along `dir` meets the light's shape, if it does.
std::optional<glm::vec3> hitShape(const Shape& shape, const glm::vec3& origin, const glm::vec3& dir) {
    Ray ray{origin, dir, 0.0f, kInfinity};
    float nearest = kInfinity;
    if (const TriangleMesh* mesh = shape.triangles()) {
        for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
            // Moeller-Trumbore.
            const glm::vec3 p0 = mesh->positions[mesh->indices[3 * t]], p1 = mesh->positions[mesh->indices[3 * t + 1]],
                            p2 = mesh->positions[mesh->indices[3 * t + 2]];
            const glm::vec3 e1 = p1 - p0, e2 = p2 - p0, p = glm::cross(dir, e2);
            const float det = glm::dot(e1, p);
            if (std::abs(det) < 1e-12f) continue;
            const glm::vec3 s = origin - p0;
            const float u = glm::dot(s, p) / det;
            const glm::vec3 q = glm::cross(s, e1);
            const float v = glm::dot(dir, q) / det;
            const float tt = glm::dot(e2, q) / det;
            if (u >= 0 && v >= 0 && u + v <= 1 && tt > 0 && tt < nearest) nearest = tt;
        }
    } else {
        for (std::uint32_t prim = 0; prim < shape.primitiveCount(); ++prim) {
            ShapeHit hit;
            if (shape.intersect(ray, prim, hit) && hit.t < nearest) nearest = hit.t;
        }
    }
    if (!std::isfinite(nearest)) return std::nullopt;
    return ray.at(nearest);
}

// The solid angle a light's shape subtends from `point`, and the integral of its pdf there,
// by quadrature over all directions.
struct SphereIntegrals {
    double solidAngle = 0.0;
    double pdfIntegral = 0.0;
};

SphereIntegrals integrateOverShape(const Light& light, const glm::vec3& point, int steps = 1024) {
    const Shape& shape = *light.shape();
    SphereIntegrals result;
    result.solidAngle = integrateSphere(
        [&](const glm::vec3& dir) { return hitShape(shape, point, dir) ? 1.0 : 0.0; }, steps, steps);
    result.pdfIntegral = integrateSphere(
        [&](const glm::vec3& dir) {
            const auto p = hitShape(shape, point, dir);
            return p ? double(light.pdf(point, dir, *p)) : 0.0;
        },
        steps, steps);
    return result;
}

void expectSamplesMatchPdf(const Light& light, const glm::vec3& point) {
    Rng rng(21);
    int returned = 0;
    for (int i = 0; i < 10000; ++i) {
        const auto s = light.sample(point, rng.next2D());
        if (!s) continue;
        ++returned;
        ASSERT_NEAR(glm::length(s->wi), 1.0f, 1e-5f);
        ASSERT_GT(s->pdf, 0.0f);
        ASSERT_FALSE(s->delta);
        const glm::vec3 lightPoint = point + s->distance * s->wi;
        ASSERT_NEAR(light.pdf(point, s->wi, lightPoint), s->pdf, 1e-4f * s->pdf);
    }
    EXPECT_GT(returned, 5000);
}

void writePgmHeader(const std::filesystem::path& path, int width, int height) {
    std::ofstream out(path, std::ios::binary);
    out << "P5\n" << width << " " << height << "\n255\n" << std::string(16, '\x80');
}

}  // namespace

TEST(PointLight, InverseSquareFalloff) {
    const auto light = make<Light>(R"({"type": "point", "position": [0, 2, 0], "intensity": [4, 8, 12]})");
    EXPECT_TRUE(light->isDelta());
    const auto s = light->sample({0, 0, 0}, {0.3f, 0.7f});
    ASSERT_TRUE(s);
    EXPECT_EQ(s->wi, glm::vec3(0, 1, 0));
    EXPECT_FLOAT_EQ(s->distance, 2.0f);
    EXPECT_EQ(s->radiance, glm::vec3(1, 2, 3));
    EXPECT_TRUE(s->delta);
    EXPECT_EQ(light->pdf({0, 0, 0}, {0, 1, 0}, {0, 2, 0}), 0.0f);
    EXPECT_FALSE(light->sample({0, 2, 0}, {0.5f, 0.5f}));  // at the light itself
    EXPECT_CONTAINS(sceneErrorOf([] { make<Light>(R"({"type": "point"})"); }), "position");
}

TEST(DirectionalLight, ArrivesAgainstItsDirection) {
    const auto light = make<Light>(R"({"type": "directional", "direction": [0, 0, -2], "irradiance": 3})");
    const auto s = light->sample({5, 5, 5}, {0.1f, 0.2f});
    ASSERT_TRUE(s);
    EXPECT_EQ(s->wi, glm::vec3(0, 0, 1));
    EXPECT_TRUE(std::isinf(s->distance));
    EXPECT_EQ(s->radiance, glm::vec3(3.0f));
    EXPECT_TRUE(s->delta);
    EXPECT_CONTAINS(sceneErrorOf([] { make<Light>(R"({"type": "directional", "direction": [0, 0, 0]})"); }),
                    "test.direction");
}

TEST(QuadLight, SolidAngleBySamplingMatchesTheAnalyticValue) {
    const auto light = make<Light>(R"({"type": "quad", "center": [0, 0, 0], "u": [2, 0, 0], "v": [0, 1, 0]})");
    const glm::vec3 point(0, 0, 1.5f);
    // A rectangle of half sides a, b seen from distance d on its axis.
    const double a = 1.0, b = 0.5, d = 1.5;
    const double analytic = 4.0 * std::asin(a * b / std::sqrt((a * a + d * d) * (b * b + d * d)));
    Rng rng(1);
    double estimate = 0.0;
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
        const auto s = light->sample(point, rng.next2D());
        ASSERT_TRUE(s);
        estimate += 1.0 / s->pdf / kN;  // E[1 / pdf] is the measure of the sampled set
    }
    EXPECT_NEAR(estimate, analytic, 0.005 * analytic);
}

TEST(QuadLight, PdfIntegratesToOneAndMatchesSamples) {
    // A non-rectangular parallelogram seen obliquely from off its axis.
    const auto light = make<Light>(R"({"type": "quad", "center": [0.5, 1, 0], "u": [1, 0, 0.5], "v": [0.3, 1, 0],
                                       "radiance": [1, 2, 3]})");
    const glm::vec3 point(-1.0f, 0.2f, 2.0f);
    expectSamplesMatchPdf(*light, point);
    const SphereIntegrals integrals = integrateOverShape(*light, point);
    EXPECT_NEAR(integrals.pdfIntegral, 1.0, 0.01);
    Rng rng(2);
    double estimate = 0.0;
    constexpr int kN = 100000;
    for (int i = 0; i < kN; ++i) {
        const auto s = light->sample(point, rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_EQ(s->radiance, glm::vec3(1, 2, 3));
        estimate += 1.0 / s->pdf / kN;
    }
    EXPECT_NEAR(estimate, integrals.solidAngle, 0.01 * integrals.solidAngle);
}

TEST(QuadLight, EmitsOnTheSideOfCrossUV) {
    const auto light = make<Light>(R"({"type": "quad", "center": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0]})");
    EXPECT_EQ(light->emitted({0, 0, 1}, {0, 0, 1}), glm::vec3(1.0f));
    EXPECT_EQ(light->emitted({0, 0, 1}, {0, 0, -1}), glm::vec3(0.0f));
    EXPECT_TRUE(light->sample({0, 0, 1}, {0.5f, 0.5f}));
    EXPECT_FALSE(light->sample({0, 0, -1}, {0.5f, 0.5f}));  // behind
    EXPECT_EQ(light->pdf({0, 0, -1}, {0, 0, 1}, {0, 0, 0}), 0.0f);

    const auto twoSided =
        make<Light>(R"({"type": "quad", "center": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "two_sided": true})");
    EXPECT_EQ(twoSided->emitted({0, 0, 1}, {0, 0, -1}), glm::vec3(1.0f));
    const auto s = twoSided->sample({0, 0, -1}, {0.5f, 0.5f});
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->pdf, 1.0f, 1e-6f);  // distance 1, cos 1, area 1
}

TEST(QuadLight, ShapeIsTwoTrianglesFacingTheNormal) {
    const auto light = make<Light>(R"({"type": "quad", "center": [1, 2, 3], "u": [0, 0, 2], "v": [0, 3, 0]})");
    const auto shape = light->shape();
    ASSERT_TRUE(shape);
    const TriangleMesh* mesh = shape->triangles();
    ASSERT_TRUE(mesh);
    ASSERT_EQ(mesh->triangleCount(), 2u);
    const glm::vec3 normal(-1, 0, 0);  // cross([0,0,2], [0,3,0]) = [-6, 0, 0]
    float area = 0.0f;
    for (std::size_t t = 0; t < 2; ++t) {
        const glm::vec3 p0 = mesh->positions[mesh->indices[3 * t]], p1 = mesh->positions[mesh->indices[3 * t + 1]],
                        p2 = mesh->positions[mesh->indices[3 * t + 2]];
        const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
        EXPECT_GT(glm::dot(n, normal), 0.0f);
        area += 0.5f * glm::length(n);
    }
    EXPECT_FLOAT_EQ(area, 6.0f);
    EXPECT_EQ(shape->bounds().lower, glm::vec3(1, 0.5f, 2));
    EXPECT_EQ(shape->bounds().upper, glm::vec3(1, 3.5f, 4));
}

TEST(QuadLight, ParallelEdgesAreAnError) {
    EXPECT_CONTAINS(
        sceneErrorOf([] { make<Light>(R"({"type": "quad", "center": [0, 0, 0], "u": [1, 0, 0], "v": [2, 0, 0]})"); }),
        "test.v");
}

TEST(SphereLight, SamplesTheVisibleCapConsistently) {
    const auto light = make<Light>(R"({"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "radiance": 2})");
    const glm::vec3 center(1, 2, 3);
    const glm::vec3 point(0.2f, 0.5f, 0.0f);
    expectSamplesMatchPdf(*light, point);
    Rng rng(3);
    for (int i = 0; i < 1000; ++i) {
        const auto s = light->sample(point, rng.next2D());
        ASSERT_TRUE(s);
        const glm::vec3 p = point + s->distance * s->wi;
        EXPECT_NEAR(glm::distance(p, center), 0.5f, 1e-4f);
        EXPECT_GE(glm::dot(p - center, -s->wi), -1e-3f);  // on the side facing the point
        EXPECT_EQ(s->radiance, glm::vec3(2.0f));
    }
    const SphereIntegrals integrals = integrateOverShape(*light, point);
    EXPECT_NEAR(integrals.pdfIntegral, 1.0, 0.01);
    const double d = glm::distance(point, center);
    const double cone = 2.0 * M_PI * (1.0 - std::sqrt(1.0 - 0.25 / (d * d)));
    EXPECT_NEAR(integrals.solidAngle, cone, 0.01 * cone);
    const auto s = light->sample(point, {0.5f, 0.5f});
    EXPECT_NEAR(1.0 / s->pdf, cone, 1e-4 * cone);
}

TEST(SphereLight, TinyDistantSpheresStayAccurate) {
    // The angular radius of the sun, 4.65e-3 rad, and a 1e-6 rad star.
    for (float radius : {4.65f, 1e-3f}) {
        const auto light =
            make<Light>(std::string(R"({"type": "sphere", "center": [0, 1000, 0], "radius": )") + std::to_string(radius) + "}");
        const glm::vec3 point(0.0f);
        const double expectedPdf = 1.0 / (2.0 * M_PI * (1.0 - std::cos(std::asin(double(radius) / 1000.0))));
        Rng rng(5);
        for (int i = 0; i < 1000; ++i) {
            const auto s = light->sample(point, rng.next2D());
            ASSERT_TRUE(s);
            ASSERT_NEAR(s->pdf, expectedPdf, 1e-3 * expectedPdf) << radius;
            ASSERT_EQ(light->pdf(point, s->wi, point + s->distance * s->wi), s->pdf) << radius;
            // From the near pole of the sphere (d - r) to its rim (sqrt(d^2 - r^2)).
            ASSERT_GE(s->distance, 1000.0f - radius - 0.01f) << radius;
            ASSERT_LE(s->distance, std::sqrt(1000.0f * 1000.0f - radius * radius) + 0.01f) << radius;
        }
    }
}

TEST(SphereLight, InsideIsDarkAndEmissionIsOutward) {
    const auto light = make<Light>(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1})");
    EXPECT_FALSE(light->sample({0.2f, 0, 0}, {0.5f, 0.5f}));
    EXPECT_EQ(light->pdf({0.2f, 0, 0}, {1, 0, 0}, {1, 0, 0}), 0.0f);
    EXPECT_EQ(light->emitted({1, 0, 0}, {1, 0, 0}), glm::vec3(1.0f));
    EXPECT_EQ(light->emitted({1, 0, 0}, {-1, 0, 0}), glm::vec3(0.0f));
    EXPECT_EQ(light->pdf({0, 0, 5}, {1, 0, 0}, {}), 0.0f);  // direction outside the cone
    EXPECT_CONTAINS(sceneErrorOf([] { make<Light>(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0})"); }),
                    "radius");
}

TEST(SphereLight, ProceduralShapeIntersectsAndTessellates) {
    const auto light = make<Light>(R"({"type": "sphere", "center": [0, 0, -4], "radius": 2})");
    const auto shape = light->shape();
    ASSERT_TRUE(shape);
    EXPECT_EQ(shape->triangles(), nullptr);
    ASSERT_EQ(shape->primitiveCount(), 1u);
    EXPECT_EQ(shape->bounds().lower, glm::vec3(-2, -2, -6));

    ShapeHit hit;
    ASSERT_TRUE(shape->intersect(Ray{{0, 0, 0}, {0, 0, -2}, 0.0f, kInfinity}, 0, hit));
    EXPECT_FLOAT_EQ(hit.t, 1.0f);  // direction length 2: the near side at z = -2
    EXPECT_NEAR(glm::distance(glm::normalize(hit.geometricNormal), glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    // From inside, the far side.
    ASSERT_TRUE(shape->intersect(Ray{{0, 0, -4}, {1, 0, 0}, 0.0f, kInfinity}, 0, hit));
    EXPECT_FLOAT_EQ(hit.t, 2.0f);
    EXPECT_FALSE(shape->intersect(Ray{{0, 0, 0}, {0, 0, -1}, 0.0f, 1.5f}, 0, hit));  // tMax before the sphere
    EXPECT_FALSE(shape->occluded(Ray{{0, 3, 0}, {0, 0, -1}, 0.0f, kInfinity}, 0));
    EXPECT_TRUE(shape->occluded(Ray{{0, 1.9f, 0}, {0, 0, -1}, 0.0f, kInfinity}, 0));

    const float tolerance = 0.01f;
    const RasterShape* raster = rasterShape(*shape);
    ASSERT_NE(raster, nullptr) << "the viewer draws the sphere light's surface through its rasterizer extension";
    const TriangleMesh mesh = raster->tessellate(tolerance);
    validateMesh(mesh, "tessellated sphere");
    ASSERT_GT(mesh.triangleCount(), 100u);
    for (const glm::vec3& p : mesh.positions) EXPECT_NEAR(glm::distance(p, glm::vec3(0, 0, -4)), 2.0f, 1e-5f);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 p0 = mesh.positions[mesh.indices[3 * t]], p1 = mesh.positions[mesh.indices[3 * t + 1]],
                        p2 = mesh.positions[mesh.indices[3 * t + 2]];
        const glm::vec3 centroid = (p0 + p1 + p2) / 3.0f;
        ASSERT_GT(glm::dot(glm::cross(p1 - p0, p2 - p0), centroid - glm::vec3(0, 0, -4)), 0.0f) << "triangle " << t;
        ASSERT_GT(glm::distance(centroid, glm::vec3(0, 0, -4)), 2.0f - 2.0f * tolerance);
    }
}

TEST(ConstantEnvironment, UniformOverTheSphere) {
    const auto env = make<Environment>(R"({"type": "constant", "radiance": [0.5, 1, 2]})");
    EXPECT_TRUE(env->isInfinite());
    EXPECT_EQ(env->environment({0, 1, 0}), glm::vec3(0.5f, 1, 2));
    Rng rng(9);
    for (int i = 0; i < 100; ++i) {
        const auto s = env->sample({0, 0, 0}, rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_TRUE(std::isinf(s->distance));
        EXPECT_FLOAT_EQ(s->pdf, 1.0f / (4.0f * kPi));
        EXPECT_EQ(env->pdf({0, 0, 0}, s->wi, {}), s->pdf);
        EXPECT_EQ(s->radiance, glm::vec3(0.5f, 1, 2));
    }
}

namespace {

// A 32 x 16 lat-long image: dim blue sky, a dark ground and a small bright sun in the
// middle of the upper half, and a red column at the image centre.
Image environmentImage() {
    Image image = engine::test::blankImage(32, 16, 3);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 32; ++x) {
            float* p = image.at(x, y);
            const glm::vec3 c = x == 16 && y == 8   ? glm::vec3(1, 0, 0)
                                : x == 8 && y == 4  ? glm::vec3(200, 180, 150)
                                : y < 8             ? glm::vec3(0.2f, 0.3f, 0.6f)
                                                    : glm::vec3(0.05f, 0.04f, 0.03f);
            p[0] = c.r, p[1] = c.g, p[2] = c.b;
        }
    }
    return image;
}

}  // namespace

TEST(ImageEnvironment, OrientationAndRotation) {
    TempDir dir;
    writeImage(dir.path() / "env.exr", environmentImage(), {PixelFormat::Float});
    const auto env = make<Environment>(R"({"type": "image", "file": "env.exr", "scale": 2})", dir.path());
    // The image centre is -z; texel centres are at half-pixel offsets, so look between
    // texels 16 and 15 horizontally: half of the red column.
    const glm::vec3 centre = env->environment(glm::vec3(0, std::sin(-0.5f / 16.0f * kPi), -std::cos(0.5f / 16.0f * kPi)));
    EXPECT_NEAR(centre.r, 2.0f * 0.5f * (1.0f + 0.05f), 0.01f);
    EXPECT_NEAR(env->environment({0, 1, 0}).b, 2.0f * 0.6f, 1e-4f);   // top row: sky
    EXPECT_NEAR(env->environment({0, -1, 0}).b, 2.0f * 0.03f, 1e-4f);  // bottom row: ground
    // The sun's texel centre: phi = 2 pi 8.5 / 32, a little more than a quarter turn from phi = 0.
    const float theta = 4.5f / 16.0f * kPi, phi = 8.5f / 32.0f * 2.0f * kPi;
    const glm::vec3 sun(-std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
    EXPECT_NEAR(env->environment(sun).r, 400.0f, 1e-2f);
    EXPECT_LT(sun.x, 0.0f);  // a quarter turn left of the centre

    const auto rotated = make<Environment>(R"({"type": "image", "file": "env.exr", "scale": 2, "rotate": 90})", dir.path());
    const glm::mat3 r = glm::mat3_cast(glm::angleAxis(radians(90.0f), glm::vec3(0, 1, 0)));
    Rng rng(10);
    for (int i = 0; i < 100; ++i) {
        const glm::vec3 d = sampling::uniformSphere(rng.next2D());
        const glm::vec3 a = env->environment(d), b = rotated->environment(r * d);
        EXPECT_NEAR(glm::distance(a, b), 0.0f, 1e-3f * std::max(1.0f, glm::length(a)));
    }
}

TEST(ImageEnvironment, ImportanceSamplingIsConsistent) {
    TempDir dir;
    writeImage(dir.path() / "env.exr", environmentImage(), {PixelFormat::Float});
    const auto env = make<Environment>(R"({"type": "image", "file": "env.exr", "rotate": 30})", dir.path());
    const glm::vec3 point(1, 2, 3);
    // Samples in the last rows of cells, next to the poles, keep a positive density.
    for (float v : {1e-7f, 0.99999988f, 1.0f - 0x1p-24f}) {
        const auto s = env->sample(point, {0.4379696f, v});
        ASSERT_TRUE(s) << v;
        EXPECT_EQ(env->pdf(point, s->wi, {}), s->pdf);
    }
    const double pdfIntegral =
        integrateSphere([&](const glm::vec3& d) { return double(env->pdf(point, d, {})); }, 2048, 2048);
    EXPECT_NEAR(pdfIntegral, 1.0, 2e-3);

    // Irradiance-like integral of the radiance: importance sampling against quadrature.
    const double reference = integrateSphere([&](const glm::vec3& d) { return double(env->environment(d).g); }, 2048, 2048);
    Rng rng(12);
    double estimate = 0.0;
    int sunHits = 0;
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
        const auto s = env->sample(point, rng.next2D());
        ASSERT_TRUE(s);
        ASSERT_EQ(env->pdf(point, s->wi, {}), s->pdf);
        ASSERT_EQ(s->radiance, env->environment(s->wi));
        estimate += s->radiance.g / s->pdf / kN;
        if (s->radiance.g > 10.0f) ++sunHits;
    }
    EXPECT_NEAR(estimate, reference, 0.01 * reference);
    // The sun holds most of the image's weight, so most samples go there.
    EXPECT_GT(sunHits, kN / 2);
}

TEST(ImageEnvironment, BlackImageGivesNoSamples) {
    TempDir dir;
    writeImage(dir.path() / "black.exr", engine::test::blankImage(8, 4, 3), {PixelFormat::Float});
    const auto env = make<Environment>(R"({"type": "image", "file": "black.exr"})", dir.path());
    EXPECT_FALSE(env->sample({0, 0, 0}, {0.5f, 0.5f}));
    EXPECT_EQ(env->pdf({0, 0, 0}, {1, 0, 0}, {}), 0.0f);
    EXPECT_EQ(env->environment({1, 0, 0}), glm::vec3(0.0f));
}

TEST(ImageEnvironment, BadFilesAreErrorsAtTheKey) {
    TempDir dir;
    EXPECT_CONTAINS(sceneErrorOf([&] { make<Environment>(R"({"type": "image", "file": "missing.exr"})", dir.path()); }),
                    "test.file");
    // A header claiming 100000 x 100000 pixels is refused before anything is allocated.
    writePgmHeader(dir.path() / "huge.pgm", 100000, 100000);
    const std::string huge =
        sceneErrorOf([&] { make<Environment>(R"({"type": "image", "file": "huge.pgm"})", dir.path()); });
    EXPECT_CONTAINS(huge, "test.file");
    EXPECT_CONTAINS(huge, "exceeds the limit");
    Image nan = engine::test::blankImage(4, 2, 3);
    nan.at(1, 1)[2] = std::nanf("");
    writeImage(dir.path() / "nan.exr", nan, {PixelFormat::Float});
    EXPECT_CONTAINS(sceneErrorOf([&] { make<Environment>(R"({"type": "image", "file": "nan.exr"})", dir.path()); }),
                    "not a finite number");
}

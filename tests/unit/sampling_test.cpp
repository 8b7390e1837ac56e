// Warping functions, GGX, Fresnel and the piecewise-constant distributions of render/sampling.h.

#include "render/sampling.h"
#include "shading_test_support.h"

#include <gtest/gtest.h>

using namespace engine;
using engine::test::chiSquareDirections;
using engine::test::integrateSphere;

TEST(Sampling, ConcentricDiskIsUniformOverTheDisk) {
    Rng rng(1);
    constexpr int kRings = 10, kN = 200000;
    std::vector<int> counts(kRings, 0);
    for (int i = 0; i < kN; ++i) {
        const glm::vec2 d = sampling::concentricDisk(rng.next2D());
        const float r2 = glm::dot(d, d);
        ASSERT_LE(r2, 1.0f + 1e-6f);
        // Rings of equal area have equal ranges of r^2.
        ++counts[std::min(kRings - 1, int(r2 * kRings))];
    }
    for (int c : counts) EXPECT_NEAR(double(c) / kN, 1.0 / kRings, 0.004);
    EXPECT_EQ(sampling::concentricDisk({0.5f, 0.5f}), glm::vec2(0.0f));
}

TEST(Sampling, CosineHemisphereMatchesItsDensity) {
    const auto result = chiSquareDirections(
        [](glm::vec2 u, float) -> std::optional<glm::vec3> { return sampling::cosineHemisphere(u); },
        [](const glm::vec3& w) { return sampling::cosineHemispherePdf(w.z); });
    EXPECT_TRUE(result.passed) << "chi2 " << result.statistic << " dof " << result.degreesOfFreedom;
    EXPECT_NEAR(result.densityIntegral, 1.0, 1e-3);
}

TEST(Sampling, UniformSphereMatchesItsDensity) {
    const auto result = chiSquareDirections(
        [](glm::vec2 u, float) -> std::optional<glm::vec3> { return sampling::uniformSphere(u); },
        [](const glm::vec3&) { return double(sampling::kUniformSpherePdf); });
    EXPECT_TRUE(result.passed) << "chi2 " << result.statistic << " dof " << result.degreesOfFreedom;
}

TEST(Sampling, UniformConeMatchesItsDensity) {
    // The rim on a bin border (bins are pi / 40 wide in theta), so that the expected counts
    // integrate no discontinuity.
    const float cosMax = std::cos(float(M_PI) / 4.0f);
    const auto result = chiSquareDirections(
        [&](glm::vec2 u, float) -> std::optional<glm::vec3> { return sampling::uniformCone(u, cosMax); },
        [&](const glm::vec3& w) { return w.z >= cosMax ? double(sampling::uniformConePdf(1.0f - cosMax)) : 0.0; });
    EXPECT_TRUE(result.passed) << "chi2 " << result.statistic << " dof " << result.degreesOfFreedom;
    EXPECT_NEAR(result.densityIntegral, 1.0, 2e-3);
}

TEST(Sampling, NarrowConesStayInsideTheirAngle) {
    // A sun-like cone of 1e-4 rad: 1 - cos = 5e-9 is below float resolution next to 1.
    const float thetaMax = 1e-4f;
    const float oneMinusCos = 2.0f * std::sin(0.5f * thetaMax) * std::sin(0.5f * thetaMax);
    Rng rng(3);
    double meanSin2 = 0.0;
    constexpr int kN = 20000;
    for (int i = 0; i < kN; ++i) {
        const glm::vec3 w = sampling::uniformCone(rng.next2D(), std::cos(thetaMax), oneMinusCos);
        EXPECT_NEAR(glm::length(w), 1.0f, 1e-6f);
        const float sin2 = w.x * w.x + w.y * w.y;
        ASSERT_LE(sin2, thetaMax * thetaMax * 1.001f);
        meanSin2 += sin2 / kN;
    }
    // Uniform in solid angle: sin^2 theta is (nearly) uniform in [0, sin^2 thetaMax].
    EXPECT_NEAR(meanSin2 / (thetaMax * thetaMax), 0.5, 0.02);
}

TEST(Ggx, NormalDistributionIsNormalised) {
    for (float alpha : {0.05f, 0.2f, 0.6f, 1.0f}) {
        // The projected area of the microfacets is the macro-surface: integral of D cos = 1.
        const double integral =
            integrateSphere([&](const glm::vec3& wh) { return sampling::ggx::D(wh, alpha) * std::max(0.0f, wh.z); }, 2048, 64);
        EXPECT_NEAR(integral, 1.0, 2e-3) << "alpha " << alpha;
    }
}

TEST(Ggx, VisibleNormalsMatchTheirDensity) {
    for (float alpha : {0.1f, 0.4f, 0.9f}) {
        for (float cosO : {1.0f, 0.7f, 0.2f}) {
            const glm::vec3 wo = engine::test::sphericalDirection(cosO, 0.3f);
            const auto result = chiSquareDirections(
                [&](glm::vec2 u, float) -> std::optional<glm::vec3> {
                    return sampling::ggx::sampleVisibleNormal(wo, alpha, u);
                },
                [&](const glm::vec3& wh) { return sampling::ggx::visibleNormalPdf(wo, wh, alpha); });
            EXPECT_TRUE(result.passed) << "alpha " << alpha << " cos " << cosO << ": chi2 " << result.statistic
                                       << " dof " << result.degreesOfFreedom;
            EXPECT_NEAR(result.densityIntegral, 1.0, 0.01) << "alpha " << alpha << " cos " << cosO;
        }
    }
}

TEST(Ggx, MaskingShadowingIsBounded) {
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        const float alpha = 0.01f + rng.next1D();
        const glm::vec3 wo = sampling::cosineHemisphere(rng.next2D()), wi = sampling::cosineHemisphere(rng.next2D());
        const float g1o = sampling::ggx::G1(wo, alpha), g1i = sampling::ggx::G1(wi, alpha);
        const float g2 = sampling::ggx::G2(wo, wi, alpha);
        EXPECT_LE(g1o, 1.0f);
        EXPECT_GE(g1o, 0.0f);
        // Height-correlated G2 lies between the uncorrelated product and the smaller G1.
        EXPECT_LE(g2, std::min(g1o, g1i) + 1e-6f);
        EXPECT_GE(g2, g1o * g1i - 1e-6f);
    }
    EXPECT_FLOAT_EQ(sampling::ggx::G1({0.0f, 0.0f, 1.0f}, 0.5f), 1.0f);
    EXPECT_EQ(sampling::ggx::G1({1.0f, 0.0f, 0.0f}, 0.5f), 0.0f);
}

TEST(Fresnel, DielectricLimits) {
    const float eta = 1.5f;
    const float normal = (eta - 1.0f) / (eta + 1.0f);
    EXPECT_NEAR(sampling::fresnelDielectric(1.0f, eta), normal * normal, 1e-6f);
    EXPECT_NEAR(sampling::fresnelDielectric(-1.0f, eta), normal * normal, 1e-6f);
    EXPECT_NEAR(sampling::fresnelDielectric(1e-6f, eta), 1.0f, 1e-4f);  // grazing
    // Inside beyond the critical angle (sin > 1 / 1.5): total internal reflection.
    EXPECT_EQ(sampling::fresnelDielectric(-0.5f, eta), 1.0f);
    EXPECT_EQ(sampling::fresnelDielectric(0.7f, 1.0f), 0.0f);  // no interface
}

TEST(Fresnel, DielectricIsSymmetricAcrossTheInterface) {
    // Light refracted from outside at theta_i leaves at theta_t; going back from inside at
    // theta_t reflects the same fraction.
    const float eta = 1.33f;
    for (float cosI : {0.95f, 0.6f, 0.2f}) {
        const float sinI = std::sqrt(1.0f - cosI * cosI);
        const float cosT = std::sqrt(1.0f - sinI * sinI / (eta * eta));
        EXPECT_NEAR(sampling::fresnelDielectric(cosI, eta), sampling::fresnelDielectric(-cosT, eta), 1e-5f);
    }
}

TEST(Fresnel, SchlickEndpoints) {
    const glm::vec3 f0(0.04f, 0.5f, 1.0f);
    EXPECT_EQ(sampling::fresnelSchlick(f0, 1.0f), f0);
    EXPECT_EQ(sampling::fresnelSchlick(f0, 0.0f), glm::vec3(1.0f));
}

TEST(Refraction, FollowsSnellsLaw) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    const glm::vec3 w = glm::normalize(glm::vec3(0.6f, 0.0f, 0.8f));
    glm::vec3 t;
    ASSERT_TRUE(sampling::refract(w, n, 1.5f, t));
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-6f);
    EXPECT_LT(t.z, 0.0f);
    EXPECT_NEAR(std::sqrt(t.x * t.x + t.y * t.y) * 1.5f, 0.6f, 1e-6f);  // sin_t eta_t = sin_i eta_i
    EXPECT_LT(t.x, 0.0f);  // continues across the normal
}

TEST(Refraction, TotalInternalReflection) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    glm::vec3 t;
    // From glass into air at sin 0.8 > 1 / 1.5.
    EXPECT_FALSE(sampling::refract(glm::normalize(glm::vec3(0.8f, 0.0f, 0.6f)), n, 1.0f / 1.5f, t));
    EXPECT_TRUE(sampling::refract(glm::normalize(glm::vec3(0.5f, 0.0f, std::sqrt(0.75f))), n, 1.0f / 1.5f, t));
}

TEST(Distribution1D, SamplesProportionallyToTheWeights) {
    const std::vector<float> weights{1.0f, 0.0f, 3.0f, 0.0f, 4.0f, 0.0f};
    const sampling::Distribution1D d(weights);
    EXPECT_FLOAT_EQ(d.integral(), 8.0f / 6.0f);
    Rng rng(11);
    std::vector<int> counts(weights.size(), 0);
    constexpr int kN = 100000;
    for (int i = 0; i < kN; ++i) {
        float pdf;
        std::size_t cell;
        const float x = d.sample(rng.next1D(), pdf, cell);
        ASSERT_GE(x, 0.0f);
        ASSERT_LT(x, 1.0f);
        ASSERT_EQ(std::size_t(x * 6.0f), cell);
        ASSERT_GT(weights[cell], 0.0f) << "sampled a cell of zero weight";
        ASSERT_FLOAT_EQ(pdf, d.pdf(x));
        ++counts[cell];
    }
    for (std::size_t i = 0; i < weights.size(); ++i) EXPECT_NEAR(double(counts[i]) / kN, weights[i] / 8.0, 0.005);
}

TEST(Distribution1D, ZeroWeightCellsAreNeverSampledEvenAtTheEnds) {
    const sampling::Distribution1D d({0.0f, 0.1f, 0.7f, 0.2f, 0.0f, 0.0f});
    for (float u : {0.0f, 1e-7f, 0.5f, 0.9999999f, 1.0f - 0x1p-24f}) {
        float pdf;
        std::size_t cell;
        const float x = d.sample(u, pdf, cell);
        EXPECT_TRUE(cell >= 1 && cell <= 3) << "u " << u << " cell " << cell;
        EXPECT_GT(pdf, 0.0f);
        EXPECT_EQ(d.pdf(x), pdf);
    }
}

TEST(Distribution1D, PointsStayInTheirCellForLargeTables) {
    // 16384 cells: the point (cell + offset) / n rounds across cell borders unless guarded.
    std::vector<float> weights(16384);
    for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = float(i % 7);
    const sampling::Distribution1D d(weights);
    Rng rng(13);
    for (int i = 0; i < 200000; ++i) {
        float pdf;
        std::size_t cell;
        const float x = d.sample(rng.next1D(), pdf, cell);
        ASSERT_EQ(d.pdf(x), pdf) << "x " << x << " cell " << cell;
        ASSERT_GT(pdf, 0.0f);
    }
}

TEST(Distribution1D, AllZeroWeightsGiveZeroDensity) {
    const sampling::Distribution1D d({0.0f, 0.0f});
    float pdf = 1.0f;
    std::size_t cell;
    d.sample(0.3f, pdf, cell);
    EXPECT_EQ(pdf, 0.0f);
    EXPECT_EQ(d.pdf(0.3f), 0.0f);
    EXPECT_THROW(sampling::Distribution1D({}), Error);
    EXPECT_THROW(sampling::Distribution1D({1.0f, -1.0f}), Error);
    EXPECT_THROW(sampling::Distribution1D({std::nanf("")}), Error);
}

TEST(Distribution2D, DensityIntegratesToOneAndMatchesSamples) {
    const int w = 5, h = 4;
    std::vector<float> weights(std::size_t(w * h));
    for (int i = 0; i < w * h; ++i) weights[std::size_t(i)] = float((i * 7) % 5);  // includes zeros
    const sampling::Distribution2D d(weights, w, h);
    double integral = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) integral += d.pdf({(x + 0.5f) / w, (y + 0.5f) / h}) / (w * h);
    EXPECT_NEAR(integral, 1.0, 1e-5);

    Rng rng(17);
    std::vector<int> counts(weights.size(), 0);
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
        float pdf;
        const glm::vec2 p = d.sample(rng.next2D(), pdf);
        ASSERT_FLOAT_EQ(pdf, d.pdf(p));
        ++counts[std::size_t(int(p.y * h) * w + int(p.x * w))];
    }
    double total = 0.0;
    for (float x : weights) total += x;
    for (std::size_t i = 0; i < weights.size(); ++i) EXPECT_NEAR(double(counts[i]) / kN, weights[i] / total, 0.004);
    EXPECT_THROW(sampling::Distribution2D(weights, 3, 3), Error);
}

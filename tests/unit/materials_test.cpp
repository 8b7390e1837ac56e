// Built-in materials: energy conservation, sample/pdf/eval consistency, reciprocity, Fresnel
// splitting of glass, one-sided emission and robustness below the shading normal.

#include "render/sampling.h"
#include "shading_test_support.h"

#include <engine/material.h>

#include <gtest/gtest.h>

using namespace engine;
using engine::test::chiSquareDirections;
using engine::test::integrateSphere;
using engine::test::make;
using engine::test::sceneErrorOf;
using engine::test::sphericalDirection;

namespace {

// A flat surface at the origin facing +z.
SurfaceInteraction flatSurface() {
    SurfaceInteraction si;
    si.geometricNormal = si.shadingNormal = {0.0f, 0.0f, 1.0f};
    si.uv = {0.3f, 0.6f};
    return si;
}

bool isFinite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Mean of sample weights (the reflected fraction of light from wo) and its standard error.
struct Albedo {
    glm::dvec3 mean{0.0};
    double standardError = 0.0;
};

Albedo albedoBySampling(const Material& m, const SurfaceInteraction& si, const glm::vec3& wo, int n = 200000) {
    Rng rng(99);
    glm::dvec3 sum(0.0);
    double sumSquares = 0.0;
    for (int i = 0; i < n; ++i) {
        const glm::vec2 u = rng.next2D();
        if (const auto s = m.sample(si, wo, u, rng.next1D())) {
            sum += glm::dvec3(s->weight);
            sumSquares += double(s->weight.g) * s->weight.g;
        }
    }
    Albedo a;
    a.mean = sum / double(n);
    a.standardError = std::sqrt(std::max(0.0, sumSquares / n - a.mean.g * a.mean.g) / n);
    return a;
}

// Every sample's pdf equals pdf(), its weight equals eval() / pdf, and nothing is NaN.
void expectConsistentSampling(const Material& m, const SurfaceInteraction& si, const glm::vec3& wo) {
    Rng rng(123);
    int returned = 0;
    for (int i = 0; i < 20000; ++i) {
        const glm::vec2 u = rng.next2D();
        const auto s = m.sample(si, wo, u, rng.next1D());
        if (!s) continue;
        ++returned;
        ASSERT_FALSE(s->delta);
        ASSERT_GT(s->pdf, 0.0f);
        ASSERT_NEAR(glm::length(s->wi), 1.0f, 1e-5f);
        const float pdf = m.pdf(si, wo, s->wi);
        ASSERT_NEAR(pdf, s->pdf, 1e-3f * s->pdf) << "sample " << i;
        const glm::vec3 expected = m.eval(si, wo, s->wi) / s->pdf;
        ASSERT_TRUE(isFinite(s->weight));
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(s->weight[c], expected[c], 1e-3f * std::max(1.0f, expected[c]));
    }
    EXPECT_GT(returned, 1000);
}

// Do the directions sample() draws follow the density pdf() reports?
engine::test::ChiSquareResult chiSquareMaterial(const Material& m, const SurfaceInteraction& si, const glm::vec3& wo) {
    return chiSquareDirections(
        [&](glm::vec2 u, float l) -> std::optional<glm::vec3> {
            const auto s = m.sample(si, wo, u, l);
            return s ? std::optional<glm::vec3>(s->wi) : std::nullopt;
        },
        [&](const glm::vec3& wi) { return double(m.pdf(si, wo, wi)); });
}

}  // namespace

TEST(DiffuseMaterial, WhiteFurnace) {
    const auto m = make<Material>(R"({"type": "diffuse", "albedo": 1})");
    const SurfaceInteraction si = flatSurface();
    for (float cosO : {1.0f, 0.5f, 0.05f}) {
        const glm::vec3 wo = sphericalDirection(cosO, 1.0f);
        const Albedo a = albedoBySampling(*m, si, wo);
        EXPECT_NEAR(a.mean.g, 1.0, 0.01) << "cos " << cosO;
        // Independently of its own sampler: the integral of eval over the sphere.
        const double integral = integrateSphere([&](const glm::vec3& wi) { return m->eval(si, wo, wi).g; }, 512, 512);
        EXPECT_NEAR(integral, 1.0, 0.01) << "cos " << cosO;
    }
}

TEST(DiffuseMaterial, DefaultAlbedoAndAlbedoOutput) {
    const auto m = make<Material>(R"({"type": "diffuse"})");
    const SurfaceInteraction si = flatSurface();
    EXPECT_EQ(m->albedo(si), glm::vec3(0.5f));
    const auto coloured = make<Material>(R"({"type": "diffuse", "albedo": [0.1, 0.2, 0.3]})");
    EXPECT_EQ(coloured->albedo(si), glm::vec3(0.1f, 0.2f, 0.3f));
    const glm::vec3 wo(0, 0, 1), wi = glm::normalize(glm::vec3(1, 0, 1));
    EXPECT_NEAR(coloured->eval(si, wo, wi).b, 0.3f / kPi * wi.z, 1e-6f);
}

TEST(DiffuseMaterial, SamplesMatchPdfAndCosineDensity) {
    const auto m = make<Material>(R"({"type": "diffuse", "albedo": 0.7})");
    const SurfaceInteraction si = flatSurface();
    const glm::vec3 wo = sphericalDirection(0.6f, 2.0f);
    expectConsistentSampling(*m, si, wo);
    const auto result = chiSquareMaterial(*m, si, wo);
    EXPECT_TRUE(result.passed) << "chi2 " << result.statistic << " dof " << result.degreesOfFreedom;
    EXPECT_NEAR(result.densityIntegral, 1.0, 2e-3);
}

TEST(DiffuseMaterial, TexturedAlbedo) {
    const auto m = make<Material>(
        R"({"type": "diffuse", "albedo": {"type": "checker", "color0": 1, "color1": 0, "scale": 2}})");
    SurfaceInteraction si = flatSurface();
    si.uv = {0.25f, 0.25f};
    EXPECT_EQ(m->albedo(si), glm::vec3(1.0f));
    si.uv = {0.75f, 0.25f};
    EXPECT_EQ(m->albedo(si), glm::vec3(0.0f));
}

TEST(GlossyMaterial, ConservesEnergy) {
    const SurfaceInteraction si = flatSurface();
    for (const char* specular : {"1", "0.04", "0.5"}) {
        for (const char* roughness : {"0.05", "0.3", "0.7", "1"}) {
            const auto m = make<Material>(std::string(R"({"type": "glossy", "albedo": 1, "specular": )") + specular +
                                          R"(, "roughness": )" + roughness + "}");
            for (float cosO : {1.0f, 0.5f, 0.1f}) {
                const Albedo a = albedoBySampling(*m, si, sphericalDirection(cosO, 0.4f));
                EXPECT_LE(a.mean.g, 1.0 + 3.0 * a.standardError)
                    << "f0 " << specular << " roughness " << roughness << " cos " << cosO;
                // Single-scattering GGX loses energy (up to ~70% at roughness 1), but the
                // material is never close to black.
                EXPECT_GT(a.mean.g, 0.25) << "f0 " << specular << " roughness " << roughness << " cos " << cosO;
            }
        }
    }
}

TEST(GlossyMaterial, SampledAlbedoEqualsIntegralOfEval) {
    // The sampler's mean weight and a quadrature of eval() over the sphere estimate the same
    // directional albedo; they agree only if weights, pdf and eval are consistent.
    const SurfaceInteraction si = flatSurface();
    for (const char* json : {R"({"type": "glossy", "albedo": 1, "specular": 1, "roughness": 1})",
                             R"({"type": "glossy", "albedo": [0.9, 0.5, 0.1], "specular": 0.04, "roughness": 0.5})",
                             R"({"type": "glossy", "albedo": 0.3, "specular": 0.8, "roughness": 0.6})"}) {
        const auto m = make<Material>(json);
        for (float cosO : {0.9f, 0.3f}) {
            const glm::vec3 wo = sphericalDirection(cosO, 1.3f);
            const Albedo a = albedoBySampling(*m, si, wo);
            const double integral = integrateSphere([&](const glm::vec3& wi) { return m->eval(si, wo, wi).g; });
            EXPECT_NEAR(a.mean.g, integral, 4.0 * a.standardError + 1e-3) << json << " cos " << cosO;
        }
    }
}

TEST(GlossyMaterial, SamplesMatchPdfAndDensity) {
    const SurfaceInteraction si = flatSurface();
    for (const char* json : {R"({"type": "glossy", "roughness": 0.5})",
                             R"({"type": "glossy", "roughness": 0.3, "specular": 0.5, "albedo": 0.2})",
                             R"({"type": "glossy", "roughness": 0.8, "specular": 1})"}) {
        const auto m = make<Material>(json);
        for (float cosO : {0.9f, 0.4f}) {
            const glm::vec3 wo = sphericalDirection(cosO, 0.7f);
            expectConsistentSampling(*m, si, wo);
            const auto result = chiSquareMaterial(*m, si, wo);
            EXPECT_TRUE(result.passed) << json << " cos " << cosO << ": chi2 " << result.statistic << " dof "
                                       << result.degreesOfFreedom;
            // Directions the microfacet lobe sends below the horizon are absorbed: the
            // density over the upper hemisphere integrates to at most 1.
            EXPECT_LE(result.densityIntegral, 1.0 + 1e-3) << json;
            EXPECT_GT(result.densityIntegral, 0.5) << json;
        }
    }
}

TEST(GlossyMaterial, IsReciprocal) {
    const auto m = make<Material>(R"({"type": "glossy", "albedo": [0.8, 0.5, 0.2], "specular": 0.3, "roughness": 0.4})");
    const auto d = make<Material>(R"({"type": "diffuse", "albedo": 0.6})");
    const SurfaceInteraction si = flatSurface();
    Rng rng(8);
    for (int i = 0; i < 1000; ++i) {
        const glm::vec3 wo = sampling::cosineHemisphere(rng.next2D()), wi = sampling::cosineHemisphere(rng.next2D());
        if (wi.z <= 1e-3f || wo.z <= 1e-3f) continue;
        for (const Material* material : {m.get(), d.get()}) {
            // eval includes |cos theta_i|: divide it out to compare f(wo, wi) with f(wi, wo).
            const glm::vec3 forward = material->eval(si, wo, wi) / wi.z;
            const glm::vec3 backward = material->eval(si, wi, wo) / wo.z;
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(forward[c], backward[c], 1e-4f * std::max(1.0f, forward[c]));
        }
    }
}

TEST(GlossyMaterial, SmoothLimitIsAMirrorLobe) {
    // roughness 0 is clamped to alpha 1e-3: sampled directions cluster at the reflection (all
    // but GGX's long tail: P(tan theta_h > t) = alpha^2 / (alpha^2 + t^2)).
    const auto m = make<Material>(R"({"type": "glossy", "albedo": 0, "specular": 1, "roughness": 0})");
    const SurfaceInteraction si = flatSurface();
    const glm::vec3 wo = sphericalDirection(0.6f, 0.0f);
    const glm::vec3 mirror(-wo.x, -wo.y, wo.z);
    Rng rng(4);
    constexpr int kN = 20000;
    int far = 0;
    double meanWeight = 0.0;
    for (int i = 0; i < kN; ++i) {
        const auto s = m->sample(si, wo, rng.next2D(), rng.next1D());
        if (!s) continue;
        if (glm::dot(s->wi, mirror) < 0.999f) ++far;
        ASSERT_TRUE(isFinite(s->weight));
        meanWeight += s->weight.g / kN;
    }
    EXPECT_LT(far, kN / 200);
    EXPECT_NEAR(meanWeight, 1.0, 0.01);
}

TEST(GlossyMaterial, RejectsBadParameters) {
    EXPECT_CONTAINS(sceneErrorOf([] { make<Material>(R"({"type": "glossy", "roughness": 1.5})"); }), "roughness");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Material>(R"({"type": "glossy", "roughnes": 0.5})"); }), "roughnes");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Material>(R"({"type": "glossy", "specular": -1})"); }), "specular");
}

TEST(Materials, WoBelowTheShadingNormalGivesNoNaN) {
    // Interpolated normals can tilt so that wo is above the geometric but below the shading normal.
    SurfaceInteraction si = flatSurface();
    si.shadingNormal = glm::normalize(glm::vec3(0.8f, 0.0f, 0.6f));
    const glm::vec3 wo = glm::normalize(glm::vec3(-0.9f, 0.0f, 0.1f));
    ASSERT_GT(glm::dot(wo, si.geometricNormal), 0.0f);
    ASSERT_LT(glm::dot(wo, si.shadingNormal), 0.0f);
    for (const char* json : {R"({"type": "diffuse"})", R"({"type": "glossy"})", R"({"type": "mirror"})"}) {
        const auto m = make<Material>(json);
        Rng rng(2);
        for (int i = 0; i < 100; ++i) {
            const glm::vec3 wi = sampling::uniformSphere(rng.next2D());
            EXPECT_TRUE(isFinite(m->eval(si, wo, wi))) << json;
            EXPECT_TRUE(std::isfinite(m->pdf(si, wo, wi))) << json;
            const auto s = m->sample(si, wo, rng.next2D(), rng.next1D());
            if (s) {
                EXPECT_TRUE(isFinite(s->weight)) << json;
                EXPECT_GT(glm::dot(s->wi, si.geometricNormal), 0.0f) << json;
            }
        }
    }
}

TEST(Materials, OpaqueMaterialsAreTwoSided) {
    // Seen from below, the surface reflects downwards, never through itself.
    const SurfaceInteraction si = flatSurface();
    const glm::vec3 wo = glm::normalize(glm::vec3(0.3f, 0.2f, -0.8f));
    for (const char* json : {R"({"type": "diffuse"})", R"({"type": "glossy", "roughness": 0.5})"}) {
        const auto m = make<Material>(json);
        Rng rng(6);
        for (int i = 0; i < 200; ++i) {
            const auto s = m->sample(si, wo, rng.next2D(), rng.next1D());
            if (!s) continue;
            EXPECT_LT(s->wi.z, 0.0f) << json;
            EXPECT_NEAR(m->pdf(si, wo, s->wi), s->pdf, 1e-3f * s->pdf) << json;
        }
        EXPECT_EQ(m->eval(si, wo, {0.0f, 0.0f, 1.0f}), glm::vec3(0.0f)) << json;  // light from the other side
        EXPECT_EQ(m->pdf(si, wo, {0.0f, 0.0f, 1.0f}), 0.0f) << json;
    }
}

TEST(MirrorMaterial, ReflectsAboutTheShadingNormal) {
    const auto m = make<Material>(R"({"type": "mirror", "reflectance": [0.9, 0.8, 0.7]})");
    EXPECT_TRUE(m->isDelta());
    SurfaceInteraction si = flatSurface();
    si.shadingNormal = glm::normalize(glm::vec3(0.1f, 0.0f, 1.0f));
    const glm::vec3 wo = glm::normalize(glm::vec3(0.2f, 0.3f, 1.0f));
    const auto s = m->sample(si, wo, {0.5f, 0.5f}, 0.5f);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->delta);
    const glm::vec3 expected = sampling::reflect(wo, si.shadingNormal);
    EXPECT_NEAR(glm::distance(s->wi, expected), 0.0f, 1e-5f);
    EXPECT_EQ(s->weight, glm::vec3(0.9f, 0.8f, 0.7f));
    EXPECT_EQ(m->eval(si, wo, s->wi), glm::vec3(0.0f));
    EXPECT_EQ(m->pdf(si, wo, s->wi), 0.0f);
}

TEST(DielectricMaterial, SplitsByFresnelAndConservesEnergy) {
    const auto m = make<Material>(R"({"type": "dielectric", "ior": 1.5})");
    EXPECT_TRUE(m->isDelta());
    const SurfaceInteraction si = flatSurface();
    for (float cosO : {1.0f, 0.7f, 0.2f, -0.3f, -0.8f, -0.95f}) {
        const glm::vec3 wo = sphericalDirection(cosO, 0.5f);  // negative: from inside the glass
        const float expectedR = sampling::fresnelDielectric(cosO, 1.5f);
        double reflected = 0.0, transmitted = 0.0;
        float reflectedPdf = 0.0f, transmittedPdf = 0.0f;
        constexpr int kN = 20000;
        for (int i = 0; i < kN; ++i) {
            const auto s = m->sample(si, wo, {0.5f, 0.5f}, (float(i) + 0.5f) / kN);
            ASSERT_TRUE(s) << cosO;
            ASSERT_TRUE(s->delta);
            ASSERT_NEAR(glm::length(s->wi), 1.0f, 1e-5f);
            ASSERT_EQ(s->weight, glm::vec3(1.0f));  // white tints: every path keeps its energy
            if ((s->wi.z > 0.0f) == (wo.z > 0.0f)) {
                reflected += 1.0 / kN;
                reflectedPdf = s->pdf;
                EXPECT_NEAR(glm::distance(s->wi, glm::vec3(-wo.x, -wo.y, wo.z)), 0.0f, 1e-5f);
            } else {
                transmitted += 1.0 / kN;
                transmittedPdf = s->pdf;
                // Snell: sin_i n_i = sin_t n_t.
                const float sinO = std::sqrt(1.0f - cosO * cosO), sinI = std::sqrt(1.0f - s->wi.z * s->wi.z);
                EXPECT_NEAR(wo.z > 0.0f ? sinO : sinO * 1.5f, wo.z > 0.0f ? sinI * 1.5f : sinI, 1e-5f);
            }
        }
        EXPECT_NEAR(reflected, expectedR, 1e-3) << cosO;
        EXPECT_NEAR(reflected + transmitted, 1.0, 1e-9) << cosO;
        if (reflected > 0.0) {
            EXPECT_NEAR(reflectedPdf, expectedR, 1e-6f);
        }
        if (transmitted > 0.0) {
            EXPECT_NEAR(transmittedPdf, 1.0f - expectedR, 1e-6f);
        }
    }
}

TEST(DielectricMaterial, TotalInternalReflectionAndTints) {
    const auto m = make<Material>(
        R"({"type": "dielectric", "ior": 1.5, "reflectance": [1, 0, 0], "transmittance": [0, 1, 0]})");
    const SurfaceInteraction si = flatSurface();
    // From inside at 60 degrees from the normal, beyond the critical angle of 41.8 degrees.
    const glm::vec3 inside = sphericalDirection(-0.5f, 0.0f);
    for (float l : {0.0f, 0.5f, 0.999f}) {
        const auto s = m->sample(si, inside, {0.5f, 0.5f}, l);
        ASSERT_TRUE(s);
        EXPECT_LT(s->wi.z, 0.0f);
        EXPECT_EQ(s->weight, glm::vec3(1, 0, 0));
        EXPECT_FLOAT_EQ(s->pdf, 1.0f);
    }
    const auto t = m->sample(si, {0.0f, 0.0f, 1.0f}, {0.5f, 0.5f}, 0.9f);
    ASSERT_TRUE(t);
    EXPECT_NEAR(t->wi.z, -1.0f, 1e-6f);
    EXPECT_EQ(t->weight, glm::vec3(0, 1, 0));
    EXPECT_EQ(m->albedo(si), glm::vec3(0, 1, 0));
    EXPECT_CONTAINS(sceneErrorOf([] { make<Material>(R"({"type": "dielectric", "ior": 0})"); }), "ior");
}

TEST(EmissiveMaterial, EmitsOnTheFrontOnly) {
    const auto m = make<Material>(R"({"type": "emissive", "radiance": [1, 2, 3], "scale": 2})");
    const SurfaceInteraction si = flatSurface();
    EXPECT_EQ(m->emitted(si, glm::normalize(glm::vec3(0.3f, 0.0f, 1.0f))), glm::vec3(2, 4, 6));
    EXPECT_EQ(m->emitted(si, glm::normalize(glm::vec3(0.3f, 0.0f, -1.0f))), glm::vec3(0.0f));
    EXPECT_FALSE(m->sample(si, {0, 0, 1}, {0.5f, 0.5f}, 0.5f));
    EXPECT_EQ(m->eval(si, {0, 0, 1}, {0, 0, 1}), glm::vec3(0.0f));
    EXPECT_EQ(m->pdf(si, {0, 0, 1}, {0, 0, 1}), 0.0f);
    const auto defaults = make<Material>(R"({"type": "emissive"})");
    EXPECT_EQ(defaults->emitted(si, {0, 0, 1}), glm::vec3(1.0f));
}

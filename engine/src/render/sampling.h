#pragma once

// Warping functions from uniform samples in [0, 1)^2 to the distributions the materials and
// lights importance-sample, each next to the exact density it produces. Directions are in a
// local frame whose z axis is the normal.

#include <engine/api.h>
#include <engine/math.h>

#include <vector>

namespace engine::sampling {

// Shirley-Chiu concentric map onto the unit disk: uniform density 1/pi, low distortion.
ENGINE_API glm::vec2 concentricDisk(glm::vec2 u);

// Cosine-weighted hemisphere around +z (Malley's method); density cos(theta) / pi.
ENGINE_API glm::vec3 cosineHemisphere(glm::vec2 u);
inline float cosineHemispherePdf(float cosTheta) { return cosTheta > 0.0f ? cosTheta * kInvPi : 0.0f; }

// Uniform over the unit sphere; density 1 / (4 pi).
ENGINE_API glm::vec3 uniformSphere(glm::vec2 u);
inline constexpr float kUniformSpherePdf = 1.0f / (4.0f * kPi);

// Uniform over the cone of directions around +z with cos(theta) >= cosThetaMax.
ENGINE_API glm::vec3 uniformCone(glm::vec2 u, float cosThetaMax);
// The same with 1 - cosThetaMax given exactly (e.g. as sin^2 / (1 + cos)), which keeps small
// cones (distant sphere lights) accurate where 1 - cosThetaMax would round to a few ulps.
ENGINE_API glm::vec3 uniformCone(glm::vec2 u, float cosThetaMax, float oneMinusCosThetaMax);
// 1 / (solid angle of the cone). oneMinusCosThetaMax is passed separately because computing
// it as 1 - cos loses all precision for small, distant lights.
inline float uniformConePdf(float oneMinusCosThetaMax) { return 1.0f / (2.0f * kPi * oneMinusCosThetaMax); }

// The Trowbridge-Reitz (GGX) microfacet distribution with isotropic roughness alpha.
// Directions are local (z = macro-surface normal).
namespace ggx {
ENGINE_API float D(const glm::vec3& wh, float alpha);
// Smith's auxiliary function: G1(w) = 1 / (1 + Lambda(w)).
ENGINE_API float lambda(const glm::vec3& w, float alpha);
inline float G1(const glm::vec3& w, float alpha) { return 1.0f / (1.0f + lambda(w, alpha)); }
// Height-correlated masking-shadowing (Heitz 2014, eq. 99).
inline float G2(const glm::vec3& wo, const glm::vec3& wi, float alpha) {
    return 1.0f / (1.0f + lambda(wo, alpha) + lambda(wi, alpha));
}
// A microfacet normal from the distribution of normals visible from wo (Heitz 2018, "Sampling
// the GGX Distribution of Visible Normals"). wo must have z > 0.
ENGINE_API glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alpha, glm::vec2 u);
// Density of sampleVisibleNormal: G1(wo) max(0, wo.wh) D(wh) / wo.z.
ENGINE_API float visibleNormalPdf(const glm::vec3& wo, const glm::vec3& wh, float alpha);
}  // namespace ggx

// Unpolarized Fresnel reflectance of a smooth dielectric interface. cosThetaI is the cosine
// on the incident side (negative: arriving from inside); eta = n_inside / n_outside.
// Returns 1 under total internal reflection.
ENGINE_API float fresnelDielectric(float cosThetaI, float eta);
// Schlick's approximation with normal-incidence reflectance f0.
inline glm::vec3 fresnelSchlick(const glm::vec3& f0, float cosTheta) {
    const float m = std::clamp(1.0f - cosTheta, 0.0f, 1.0f);
    const float m2 = m * m;
    return f0 + (glm::vec3(1.0f) - f0) * (m2 * m2 * m);
}

// Refracts w (pointing away from the surface, on the side of n) through the interface with
// relative index eta = n_transmitted / n_incident. Returns false under total internal reflection.
ENGINE_API bool refract(const glm::vec3& w, const glm::vec3& n, float eta, glm::vec3& transmitted);
inline glm::vec3 reflect(const glm::vec3& w, const glm::vec3& n) { return 2.0f * glm::dot(w, n) * n - w; }

// A piecewise-constant density over [0, 1) with one cell per weight.
class ENGINE_API Distribution1D {
public:
    explicit Distribution1D(std::vector<float> weights);  // weights >= 0

    float integral() const { return integral_; }  // mean weight; 0 if every weight is 0
    std::size_t size() const { return weights_.size(); }
    // A point in [0, 1) with density weight(cell) / integral(); also returns its cell.
    float sample(float u, float& pdf, std::size_t& cell) const;
    float pdf(float x) const;

private:
    std::vector<float> weights_;
    std::vector<float> cdf_;  // size() + 1 entries, cdf_[0] = 0, cdf_.back() = 1
    float integral_ = 0.0f;
};

// A piecewise-constant density over [0, 1)^2 from a width x height grid of weights (row 0 at
// v = 0): the marginal over rows, then the row's conditional (pbrt's Distribution2D).
class ENGINE_API Distribution2D {
public:
    Distribution2D(const std::vector<float>& weights, int width, int height);

    float integral() const { return marginal_.integral(); }
    // A point in [0, 1)^2 with density weight / integral(); pdf 0 if every weight is 0.
    glm::vec2 sample(glm::vec2 u, float& pdf) const;
    float pdf(glm::vec2 p) const;

private:
    std::vector<Distribution1D> rows_;
    Distribution1D marginal_;
};

}  // namespace engine::sampling

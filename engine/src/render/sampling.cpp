#include "render/sampling.h"

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace engine::sampling {

glm::vec2 concentricDisk(glm::vec2 u) {
    const glm::vec2 offset = 2.0f * u - glm::vec2(1.0f);
    if (offset.x == 0.0f && offset.y == 0.0f) return glm::vec2(0.0f);
    float r, theta;
    if (std::abs(offset.x) > std::abs(offset.y)) {
        r = offset.x;
        theta = (kPi / 4.0f) * (offset.y / offset.x);
    } else {
        r = offset.y;
        theta = kPi / 2.0f - (kPi / 4.0f) * (offset.x / offset.y);
    }
    return r * glm::vec2(std::cos(theta), std::sin(theta));
}

glm::vec3 cosineHemisphere(glm::vec2 u) {
    const glm::vec2 d = concentricDisk(u);
    return {d.x, d.y, std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y))};
}

glm::vec3 uniformSphere(glm::vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

glm::vec3 uniformCone(glm::vec2 u, float cosThetaMax) { return uniformCone(u, cosThetaMax, 1.0f - cosThetaMax); }

glm::vec3 uniformCone(glm::vec2 u, float, float oneMinusCosThetaMax) {
    // Work with 1 - cos(theta) throughout: sin^2 = (1 - cos)(1 + cos) stays accurate near the
    // axis, where 1 - cos^2 would cancel.
    const float oneMinusCos = u.x * oneMinusCosThetaMax;
    const float cosTheta = 1.0f - oneMinusCos;
    const float sinTheta = std::sqrt(std::max(0.0f, oneMinusCos * (2.0f - oneMinusCos)));
    const float phi = 2.0f * kPi * u.y;
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

namespace ggx {

float D(const glm::vec3& wh, float alpha) {
    if (wh.z <= 0.0f) return 0.0f;
    const float a2 = alpha * alpha;
    const float t = wh.z * wh.z * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * t * t);
}

float lambda(const glm::vec3& w, float alpha) {
    const float cos2 = w.z * w.z;
    if (cos2 <= 0.0f) return kInfinity;
    const float tan2 = std::max(0.0f, 1.0f - cos2) / cos2;
    return 0.5f * (-1.0f + std::sqrt(1.0f + alpha * alpha * tan2));
}

glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alpha, glm::vec2 u) {
    // Stretch to the hemisphere configuration, sample the projected disk, unstretch.
    const glm::vec3 vh = glm::normalize(glm::vec3(alpha * wo.x, alpha * wo.y, wo.z));
    const float lengthSquared = vh.x * vh.x + vh.y * vh.y;
    const glm::vec3 t1 = lengthSquared > 0.0f ? glm::vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lengthSquared)
                                              : glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 t2 = glm::cross(vh, t1);
    const float r = std::sqrt(u.x);
    const float phi = 2.0f * kPi * u.y;
    const float p1 = r * std::cos(phi);
    const float s = 0.5f * (1.0f + vh.z);
    const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
    const glm::vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, std::max(1e-7f, nh.z)));
}

float visibleNormalPdf(const glm::vec3& wo, const glm::vec3& wh, float alpha) {
    if (wo.z <= 0.0f) return 0.0f;
    return G1(wo, alpha) * std::max(0.0f, glm::dot(wo, wh)) * D(wh, alpha) / wo.z;
}

}  // namespace ggx

float fresnelDielectric(float cosThetaI, float eta) {
    cosThetaI = std::clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0.0f) {
        eta = 1.0f / eta;
        cosThetaI = -cosThetaI;
    }
    const float sin2ThetaT = (1.0f - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2ThetaT >= 1.0f) return 1.0f;
    const float cosThetaT = std::sqrt(1.0f - sin2ThetaT);
    const float parallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    const float perpendicular = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return 0.5f * (parallel * parallel + perpendicular * perpendicular);
}

bool refract(const glm::vec3& w, const glm::vec3& n, float eta, glm::vec3& transmitted) {
    const float cosThetaI = glm::dot(w, n);
    const float sin2ThetaT = std::max(0.0f, 1.0f - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2ThetaT >= 1.0f) return false;
    const float cosThetaT = std::sqrt(1.0f - sin2ThetaT);
    transmitted = -w / eta + (cosThetaI / eta - cosThetaT) * n;
    return true;
}

Distribution1D::Distribution1D(std::vector<float> weights) : weights_(std::move(weights)) {
    if (weights_.empty()) throw Error("Distribution1D: no weights");
    // Partial sums in double and normalised before rounding, so that cells of zero weight get
    // exactly equal cdf bounds (zero width: never sampled), trailing ones included.
    std::vector<double> partial(weights_.size() + 1, 0.0);
    for (std::size_t i = 0; i < weights_.size(); ++i) {
        if (!(weights_[i] >= 0.0f) || !std::isfinite(weights_[i]))
            throw Error("Distribution1D: weight " + std::to_string(i) + " is negative or not finite");
        partial[i + 1] = partial[i] + double(weights_[i]);
    }
    const double sum = partial.back();
    integral_ = float(sum / double(weights_.size()));
    cdf_.resize(partial.size());
    for (std::size_t i = 0; i < cdf_.size(); ++i)
        cdf_[i] = sum > 0.0 ? float(partial[i] / sum) : float(double(i) / double(weights_.size()));
    cdf_.back() = 1.0f;
}

float Distribution1D::sample(float u, float& pdf, std::size_t& cell) const {
    // The last cell whose cdf start is <= u, which skips cells of zero weight.
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
    cell = std::min<std::size_t>(std::size_t(std::max<std::ptrdiff_t>(0, it - cdf_.begin() - 1)), weights_.size() - 1);
    const float width = cdf_[cell + 1] - cdf_[cell];
    const float offset = width > 0.0f ? std::clamp((u - cdf_[cell]) / width, 0.0f, 1.0f) : 0.5f;
    pdf = integral_ > 0.0f ? weights_[cell] / integral_ : 0.0f;
    // Rounding can carry the point across a cell boundary; keep it inside the cell whose
    // density is returned, by the same arithmetic pdf() uses to find the cell.
    const float n = float(weights_.size());
    float x = std::min((float(cell) + offset) / n, 1.0f - 0x1p-24f);
    while (x > 0.0f && std::size_t(x * n) > cell) x = std::nextafter(x, 0.0f);
    while (std::size_t(x * n) < cell) x = std::nextafter(x, 1.0f);
    return x;
}

float Distribution1D::pdf(float x) const {
    if (integral_ <= 0.0f || !(x >= 0.0f && x < 1.0f)) return 0.0f;
    const std::size_t cell = std::min(std::size_t(x * float(weights_.size())), weights_.size() - 1);
    return weights_[cell] / integral_;
}

namespace {
std::vector<Distribution1D> makeRows(const std::vector<float>& weights, int width, int height) {
    if (width <= 0 || height <= 0 || weights.size() != std::size_t(width) * std::size_t(height))
        throw Error("Distribution2D: " + std::to_string(weights.size()) + " weights for a " + std::to_string(width) +
                    " x " + std::to_string(height) + " grid");
    std::vector<Distribution1D> rows;
    rows.reserve(std::size_t(height));
    for (int y = 0; y < height; ++y) {
        const auto begin = weights.begin() + std::ptrdiff_t(y) * width;
        rows.emplace_back(std::vector<float>(begin, begin + width));
    }
    return rows;
}

std::vector<float> rowIntegrals(const std::vector<Distribution1D>& rows) {
    std::vector<float> integrals;
    integrals.reserve(rows.size());
    for (const Distribution1D& row : rows) integrals.push_back(row.integral());
    return integrals;
}
}  // namespace

Distribution2D::Distribution2D(const std::vector<float>& weights, int width, int height)
    : rows_(makeRows(weights, width, height)), marginal_(rowIntegrals(rows_)) {}

glm::vec2 Distribution2D::sample(glm::vec2 u, float& pdf) const {
    float pdfRow = 0.0f, pdfColumn = 0.0f;
    std::size_t row = 0, column = 0;
    const float v = marginal_.sample(u.y, pdfRow, row);
    const float x = rows_[row].sample(u.x, pdfColumn, column);
    pdf = pdfRow * pdfColumn;
    return {x, v};
}

float Distribution2D::pdf(glm::vec2 p) const {
    if (marginal_.integral() <= 0.0f || !(p.y >= 0.0f && p.y < 1.0f)) return 0.0f;
    const std::size_t row = std::min(std::size_t(p.y * float(rows_.size())), rows_.size() - 1);
    return rows_[row].pdf(p.x) * rows_[row].integral() / marginal_.integral();
}

}  // namespace engine::sampling

#include "environment_map.h"

#include "texture_cache.h"

#include <cmath>
#include <vector>

namespace engine::gl {

namespace {

constexpr int kEnvironmentWidth = 256, kEnvironmentHeight = 128;

// The direction of lat-long coordinates (s, t) as scene.frag.glsl reads them.
glm::vec3 latLongDirection(float s, float t) {
    const float theta = kPi * t, phi = 2.0f * kPi * s;
    const float sinTheta = std::sin(theta);
    return {-sinTheta * std::sin(phi), std::cos(theta), sinTheta * std::cos(phi)};
}

// Order-2 spherical-harmonic basis in the order scene.frag.glsl combines it, without the
// normalisation constants (those go into the coefficients).
std::array<float, 9> shBasis(const glm::vec3& n) {
    return {1.0f, n.y, n.z, n.x, n.x * n.y, n.y * n.z, 3.0f * n.z * n.z - 1.0f, n.x * n.z, n.x * n.x - n.y * n.y};
}

// The constant of each basis function (Y_lm = k * basis) and the band's convolution with the
// clamped cosine (Ramamoorthi and Hanrahan 2001), divided by pi: irradiance / pi.
constexpr std::array<float, 9> kShConstant = {0.282095f, 0.488603f, 0.488603f, 0.488603f, 1.092548f,
                                              1.092548f, 0.315392f, 1.092548f, 0.546274f};
constexpr std::array<float, 9> kShBand = {1.0f, 2.0f / 3.0f, 2.0f / 3.0f, 2.0f / 3.0f, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f};

}  // namespace

EnvironmentMap::~EnvironmentMap() {
    if (texture_) glDeleteTextures(1, &texture_);
}

void EnvironmentMap::bake(const Light* environment) {
    if (environment == baked_) return;
    baked_ = environment;
    if (texture_) glDeleteTextures(1, &texture_);
    texture_ = 0;
    irradianceSH_.fill(glm::vec3(0.0f));
    if (!environment) return;
    std::vector<glm::vec3> texels(std::size_t(kEnvironmentWidth) * kEnvironmentHeight);
    std::array<glm::dvec3, 9> projection{};
    for (int y = 0; y < kEnvironmentHeight; ++y) {
        const float t = (float(y) + 0.5f) / float(kEnvironmentHeight);
        // Solid angle of a texel: sin(theta) dtheta dphi.
        const double solidAngle = std::sin(kPi * t) * (kPi / kEnvironmentHeight) * (2.0 * kPi / kEnvironmentWidth);
        for (int x = 0; x < kEnvironmentWidth; ++x) {
            const glm::vec3 d = latLongDirection((float(x) + 0.5f) / float(kEnvironmentWidth), t);
            glm::vec3 radiance = environment->environment(d);
            if (!std::isfinite(radiance.x) || !std::isfinite(radiance.y) || !std::isfinite(radiance.z)) radiance = glm::vec3(0.0f);
            texels[std::size_t(y) * kEnvironmentWidth + std::size_t(x)] = radiance;
            const std::array<float, 9> basis = shBasis(d);
            for (int k = 0; k < 9; ++k)
                projection[std::size_t(k)] += glm::dvec3(radiance) * double(basis[std::size_t(k)] * kShConstant[std::size_t(k)]) * solidAngle;
        }
    }
    for (int k = 0; k < 9; ++k)
        irradianceSH_[std::size_t(k)] = glm::vec3(projection[std::size_t(k)]) * (kShBand[std::size_t(k)] * kShConstant[std::size_t(k)]);
    // Row 0 is t = 0 (+y): the lat-long lookup's t runs down from the top as texture t does.
    texture_ = makeTexture(kEnvironmentWidth, kEnvironmentHeight, texels, true, GL_REPEAT, GL_CLAMP_TO_EDGE);
    levels_ = std::floor(std::log2(float(kEnvironmentWidth))) + 1.0f;
}

}  // namespace engine::gl

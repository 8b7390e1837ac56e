#pragma once

// The environment light baked for shading: a mipmapped lat-long radiance map (mirror and
// glass reflections, the background) and its irradiance as order-2 spherical harmonics
// (diffuse light).

#include "engine_gl/gl.h"

#include <engine/light.h>

#include <array>

namespace engine::gl {

class EnvironmentMap {
public:
    EnvironmentMap() = default;
    ~EnvironmentMap();
    EnvironmentMap(const EnvironmentMap&) = delete;
    EnvironmentMap& operator=(const EnvironmentMap&) = delete;

    // Bakes `environment` unless it is the one baked last; null: no environment.
    void bake(const Light* environment);

    GLuint texture() const { return texture_; }  // 0 without an environment
    float levels() const { return levels_; }      // MIP levels of texture()
    // Irradiance / pi, in scene.frag.glsl's basis order.
    const std::array<glm::vec3, 9>& irradianceSH() const { return irradianceSH_; }

private:
    const Light* baked_ = nullptr;
    GLuint texture_ = 0;
    float levels_ = 1.0f;
    std::array<glm::vec3, 9> irradianceSH_{};
};

}  // namespace engine::gl

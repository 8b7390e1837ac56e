#pragma once

#include <engine/api.h>
#include <engine/math.h>
#include <engine/registry.h>

namespace engine {

// Where a texture is looked up, with the footprint of one pixel in uv space so that image
// textures can pick a MIP level and filter.
struct TextureCoord {
    glm::vec2 uv{0.0f};
    glm::vec3 position{0.0f};    // world space, for solid (3D) textures
    glm::vec2 duvdx{0.0f};       // change of uv across one pixel, x and y
    glm::vec2 duvdy{0.0f};
    // The scene time in seconds at which the surface is seen (within the shutter when it is
    // open), for textures that change over an animation.
    double time = 0.0;
};

// A colour that varies over a surface, and may vary over time (TextureCoord::time). Values are
// linear RGB.
class ENGINE_API Texture : public SceneObject {
public:
    static constexpr Category kCategory = Category::Texture;
    virtual glm::vec3 eval(const TextureCoord& coord) const = 0;
    // The mean colour, for quick previews and the albedo of untextured fallbacks.
    virtual glm::vec3 average() const = 0;
    // Texels across and down of the image behind the texture, so that a rasterizing backend
    // can bake eval() over uv [0, 1]^2 into an image of that size without resampling: {1, 1}
    // for a constant, {0, 0} (the default) for procedural textures, which the backend bakes
    // at a resolution of its choice.
    virtual glm::ivec2 resolution() const { return {0, 0}; }
    // True if eval() depends on TextureCoord::time: a rasterizing backend then bakes the
    // texture again whenever the time it draws changes, and only then (the OpenGL viewer).
    virtual bool changesOverTime() const { return false; }
};

class ENGINE_API ConstantTexture : public Texture {
public:
    explicit ConstantTexture(glm::vec3 value) : value_(value) {}
    glm::vec3 eval(const TextureCoord&) const override { return value_; }
    glm::vec3 average() const override { return value_; }
    glm::ivec2 resolution() const override { return {1, 1}; }

private:
    glm::vec3 value_;
};

}  // namespace engine

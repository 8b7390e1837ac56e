#pragma once

// Material textures baked into OpenGL textures, one per engine::Texture the frame shows.

#include "engine_gl/gl.h"

#include <engine/math.h>
#include <engine/texture.h>

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

namespace engine::gl {

// An RGB16F texture of width x height texels (rows from the bottom), mipmapped if asked.
GLuint makeTexture(int width, int height, const std::vector<glm::vec3>& texels, bool mipmaps, GLenum wrapS, GLenum wrapT);

class TextureCache {
public:
    TextureCache();
    ~TextureCache();
    TextureCache(const TextureCache&) = delete;
    TextureCache& operator=(const TextureCache&) = delete;

    // time: the scene time the frame draws, which textures are baked at.
    void beginFrame(std::uint64_t frame, double time) {
        frame_ = frame;
        time_ = time;
    }
    // The texture baked from `source` (eval() over uv [0, 1]^2 at its resolution(), at the
    // frame's time), baked on first use, and again when the time has changed since if the
    // texture changes over time (Texture::changesOverTime()); black for null.
    GLuint texture(const std::shared_ptr<const Texture>& source);
    // Bound where a sampler must have something.
    GLuint black() const { return black_; }
    // Releases the textures this frame did not use: a material may give a new texture with
    // every preview() (the default Material::preview() does), and those must not pile up
    // while the scene animates.
    void dropUnused();
    std::size_t size() const { return textures_.size(); }
    std::size_t bakes() const { return bakes_; }  // textures baked since the cache was made

private:
    // Holds the texture so that its address is not reused while cached.
    struct Entry {
        std::shared_ptr<const Texture> source;
        GLuint id = 0;
        std::uint64_t lastUsed = 0;
        double bakedAt = 0.0;  // the scene time of the bake
    };
    // eval() of `source` at texel centres at the frame's time, rows from the bottom.
    std::vector<glm::vec3> bake(const Texture& source, glm::ivec2 size) const;
    std::unordered_map<const Texture*, Entry> textures_;
    GLuint black_ = 0;
    std::uint64_t frame_ = 0;
    double time_ = 0.0;
    std::size_t bakes_ = 0;
};

}  // namespace engine::gl

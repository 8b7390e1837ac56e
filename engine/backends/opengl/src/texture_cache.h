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

    void beginFrame(std::uint64_t frame) { frame_ = frame; }
    // The texture baked from `source` (eval() over uv [0, 1]^2 at its resolution()), baked on
    // first use; black for null.
    GLuint texture(const std::shared_ptr<const Texture>& source);
    // Bound where a sampler must have something.
    GLuint black() const { return black_; }
    // Releases the textures this frame did not use: a material may give a new texture with
    // every preview() (the default Material::preview() does), and those must not pile up
    // while the scene animates.
    void dropUnused();
    std::size_t size() const { return textures_.size(); }

private:
    // Holds the texture so that its address is not reused while cached.
    struct Entry {
        std::shared_ptr<const Texture> source;
        GLuint id = 0;
        std::uint64_t lastUsed = 0;
    };
    std::unordered_map<const Texture*, Entry> textures_;
    GLuint black_ = 0;
    std::uint64_t frame_ = 0;
};

}  // namespace engine::gl

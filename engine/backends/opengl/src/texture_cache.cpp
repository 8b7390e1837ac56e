#include "texture_cache.h"

#include "frame.h"

#include <engine/image.h>

namespace engine::gl {

namespace {

constexpr int kProceduralTextureSize = 512;

}  // namespace

GLuint makeTexture(int width, int height, const std::vector<glm::vec3>& texels, bool mipmaps, GLenum wrapS, GLenum wrapT) {
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB16F, width, height, 0, GL_RGB, GL_FLOAT, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(wrapS));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(wrapT));
    if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
    return texture;
}

TextureCache::TextureCache() : black_(makeTexture(1, 1, {glm::vec3(0.0f)}, false, GL_REPEAT, GL_REPEAT)) {}

TextureCache::~TextureCache() {
    for (auto& [texture, entry] : textures_) glDeleteTextures(1, &entry.id);
    glDeleteTextures(1, &black_);
}

namespace {

glm::ivec2 bakedSize(const Texture& source) {
    glm::ivec2 size = source.resolution();
    if (size.x <= 0 || size.y <= 0) size = {kProceduralTextureSize, kProceduralTextureSize};
    return glm::min(size, glm::ivec2(kMaxImageSide));
}

}  // namespace

std::vector<glm::vec3> TextureCache::bake(const Texture& source, glm::ivec2 size) const {
    // Texel centres in uv, row 0 at v near 0 (OpenGL's first row is the bottom one).
    std::vector<glm::vec3> texels(std::size_t(size.x) * std::size_t(size.y));
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
            TextureCoord coord;
            coord.uv = {(float(x) + 0.5f) / float(size.x), (float(y) + 0.5f) / float(size.y)};
            coord.time = time_;
            texels[std::size_t(y) * std::size_t(size.x) + std::size_t(x)] = source.eval(coord);
        }
    return texels;
}

GLuint TextureCache::texture(const std::shared_ptr<const Texture>& source) {
    if (!source) return black_;
    const glm::ivec2 size = bakedSize(*source);
    auto it = textures_.find(source.get());
    if (it != textures_.end()) {
        Entry& entry = it->second;
        entry.lastUsed = frame_;
        if (entry.bakedAt != time_ && source->changesOverTime()) {
            // The same size and format: replace the texels and remake the MIP levels.
            const std::vector<glm::vec3> texels = bake(*source, size);
            glBindTexture(GL_TEXTURE_2D, entry.id);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, size.x, size.y, GL_RGB, GL_FLOAT, texels.data());
            if (size.x > 1 || size.y > 1) glGenerateMipmap(GL_TEXTURE_2D);
            entry.bakedAt = time_;
            ++bakes_;
        }
        return entry.id;
    }
    const GLuint id = makeTexture(size.x, size.y, bake(*source, size), size.x > 1 || size.y > 1, GL_REPEAT, GL_REPEAT);
    textures_.emplace(source.get(), Entry{source, id, frame_, time_});
    ++bakes_;
    return id;
}

void TextureCache::dropUnused() {
    gl::dropUnused(textures_, frame_, [](const Entry& entry) { glDeleteTextures(1, &entry.id); });
}

}  // namespace engine::gl

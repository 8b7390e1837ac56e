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

GLuint TextureCache::texture(const std::shared_ptr<const Texture>& source) {
    if (!source) return black_;
    auto it = textures_.find(source.get());
    if (it != textures_.end()) {
        it->second.lastUsed = frame_;
        return it->second.id;
    }
    glm::ivec2 size = source->resolution();
    if (size.x <= 0 || size.y <= 0) size = {kProceduralTextureSize, kProceduralTextureSize};
    size = glm::min(size, glm::ivec2(kMaxImageSide));
    // Texel centres in uv, row 0 at v near 0 (OpenGL's first row is the bottom one).
    std::vector<glm::vec3> texels(std::size_t(size.x) * std::size_t(size.y));
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
            TextureCoord coord;
            coord.uv = {(float(x) + 0.5f) / float(size.x), (float(y) + 0.5f) / float(size.y)};
            texels[std::size_t(y) * std::size_t(size.x) + std::size_t(x)] = source->eval(coord);
        }
    const GLuint id = makeTexture(size.x, size.y, texels, size.x > 1 || size.y > 1, GL_REPEAT, GL_REPEAT);
    textures_.emplace(source.get(), Entry{source, id, frame_});
    return id;
}

void TextureCache::dropUnused() {
    gl::dropUnused(textures_, frame_, [](const Entry& entry) { glDeleteTextures(1, &entry.id); });
}

}  // namespace engine::gl

#pragma once

// A glTF texture as an engine texture: the image (decoded by the engine's image I/O, in
// linear light) times a colour factor, looked up with the glTF sampler's wrap modes.

#include <engine/image.h>
#include <engine/texture.h>

#include <memory>
#include <vector>

namespace character {

// glTF's wrapS / wrapT: REPEAT (10497), MIRRORED_REPEAT (33648), CLAMP_TO_EDGE (33071).
enum class TextureWrap { Repeat, MirroredRepeat, ClampToEdge };

// Lookups are bilinear between texel centres and trilinear over a box-filtered MIP pyramid,
// the level chosen from the larger side of the pixel footprint (TextureCoord::duvdx/duvdy); a
// footprint of zero reads the full-resolution image. uv (0, 0) is the image's bottom-left
// corner, as for the engine's image textures (the glTF importer flips v), and the wrap modes
// apply to glTF's texture coordinates (s = u, t = 1 - v). Alpha is ignored.
class GltfTexture final : public engine::Texture {
public:
    // `image` has 1 to 4 channels (grey, grey and alpha, RGB, RGBA) of finite values.
    GltfTexture(const engine::Image& image, glm::vec3 factor, TextureWrap wrapS, TextureWrap wrapT);

    glm::vec3 eval(const engine::TextureCoord& coord) const override;
    glm::vec3 average() const override { return average_; }
    glm::ivec2 resolution() const override { return {levels_.front().width, levels_.front().height}; }

private:
    struct Level {
        int width = 0;
        int height = 0;
        std::vector<glm::vec3> texels;  // rows top to bottom, factor applied
        const glm::vec3& at(int x, int y) const { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    };

    glm::vec3 bilinear(const Level& level, glm::vec2 st) const;

    std::vector<Level> levels_;  // [0] the image, then each half the size down to 1 x 1
    TextureWrap wrapS_, wrapT_;
    glm::vec3 average_{0.0f};
};

}  // namespace character

namespace engine {
class HostServices;
class Properties;
}  // namespace engine

namespace character {

// The scene's "gltf_texture" texture type: {"file": "Fox.glb", "texture": 0, "factor": [r, g, b]},
// texture `texture` of a glTF file times `factor`. The character geometry makes one for each
// material's base colour texture. Errors (readGltfTexture's) are at the `file` key.
std::shared_ptr<engine::Texture> createGltfTexture(const engine::Properties& properties, engine::HostServices& services);

}  // namespace character

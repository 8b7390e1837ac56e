#include "gltf_texture.h"

#include "gltf_import.h"

#include <engine/error.h>
#include <engine/properties.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace character {

namespace {

// Texel index i of a level `size` texels long, for a texel index that may lie outside it.
int wrapIndex(int i, int size, TextureWrap wrap) {
    switch (wrap) {
    case TextureWrap::Repeat: return (i % size + size) % size;
    case TextureWrap::MirroredRepeat: {
        const int period = 2 * size;
        const int j = (i % period + period) % period;
        return j < size ? j : period - 1 - j;
    }
    case TextureWrap::ClampToEdge: break;
    }
    return std::clamp(i, 0, size - 1);
}

}  // namespace

GltfTexture::GltfTexture(const engine::Image& image, glm::vec3 factor, TextureWrap wrapS, TextureWrap wrapT)
    : wrapS_(wrapS), wrapT_(wrapT) {
    if (image.channels < 1 || image.width < 1 || image.height < 1) throw engine::Error("texture image has no pixels");
    Level base{image.width, image.height, {}};
    base.texels.reserve(std::size_t(image.width) * std::size_t(image.height));
    glm::dvec3 sum(0.0);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const float* p = image.at(x, y);
            const glm::vec3 colour = factor * (image.channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]));
            base.texels.push_back(colour);
            sum += glm::dvec3(colour);
        }
    average_ = glm::vec3(sum / (double(image.width) * double(image.height)));
    levels_.push_back(std::move(base));
    // Each level the 2 x 2 box average of the one before (an odd last row or column is
    // averaged with itself), down to 1 x 1.
    while (levels_.back().width > 1 || levels_.back().height > 1) {
        const Level& fine = levels_.back();
        Level coarse{std::max(1, fine.width / 2), std::max(1, fine.height / 2), {}};
        coarse.texels.reserve(std::size_t(coarse.width) * std::size_t(coarse.height));
        for (int y = 0; y < coarse.height; ++y)
            for (int x = 0; x < coarse.width; ++x) {
                const int x0 = std::min(2 * x, fine.width - 1), x1 = std::min(2 * x + 1, fine.width - 1);
                const int y0 = std::min(2 * y, fine.height - 1), y1 = std::min(2 * y + 1, fine.height - 1);
                coarse.texels.push_back(0.25f * (fine.at(x0, y0) + fine.at(x1, y0) + fine.at(x0, y1) + fine.at(x1, y1)));
            }
        levels_.push_back(std::move(coarse));
    }
}

glm::vec3 GltfTexture::bilinear(const Level& level, glm::vec2 st) const {
    // Texel centres at (i + 0.5) / size.
    const float x = st.x * float(level.width) - 0.5f, y = st.y * float(level.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float wx = x - fx, wy = y - fy;
    const int x0 = wrapIndex(int(fx), level.width, wrapS_), x1 = wrapIndex(int(fx) + 1, level.width, wrapS_);
    const int y0 = wrapIndex(int(fy), level.height, wrapT_), y1 = wrapIndex(int(fy) + 1, level.height, wrapT_);
    const glm::vec3 top = glm::mix(level.at(x0, y0), level.at(x1, y0), wx);
    const glm::vec3 bottom = glm::mix(level.at(x0, y1), level.at(x1, y1), wx);
    return glm::mix(top, bottom, wy);
}

glm::vec3 GltfTexture::eval(const engine::TextureCoord& coord) const {
    glm::vec2 st(coord.uv.x, 1.0f - coord.uv.y);
    // Brought into (-2, 2) by whole periods of the wrap (fmod is exact; 2 is a period of both
    // repeats), or next to the texture when clamping, so that texel indices stay small.
    const TextureWrap wraps[2] = {wrapS_, wrapT_};
    for (int axis = 0; axis < 2; ++axis) {
        if (!std::isfinite(st[axis])) st[axis] = 0.0f;
        else if (wraps[axis] == TextureWrap::ClampToEdge) st[axis] = std::clamp(st[axis], -1.0f, 2.0f);
        else st[axis] = std::fmod(st[axis], 2.0f);
    }
    const Level& base = levels_.front();
    const float footprint = std::max({std::abs(coord.duvdx.x) * float(base.width), std::abs(coord.duvdy.x) * float(base.width),
                                      std::abs(coord.duvdx.y) * float(base.height), std::abs(coord.duvdy.y) * float(base.height)});
    // The level whose texels are about one footprint across.
    const float lod = footprint > 1.0f && std::isfinite(footprint) ? std::min(std::log2(footprint), float(levels_.size() - 1)) : 0.0f;
    const int fine = int(std::floor(lod));
    const float blend = lod - float(fine);
    const glm::vec3 value = bilinear(levels_[std::size_t(fine)], st);
    if (blend == 0.0f) return value;
    return glm::mix(value, bilinear(levels_[std::size_t(fine) + 1], st), blend);
}

std::shared_ptr<engine::Texture> createGltfTexture(const engine::Properties& properties, engine::HostServices&) {
    const std::filesystem::path file = properties.getPath("file");
    const int texture = properties.get<int>("texture", 0, engine::Range::nonNegative());
    const glm::vec3 factor = properties.getColor("factor", glm::vec3(1.0f));
    try {
        GltfTextureImage source = readGltfTexture(file, texture);
        return std::make_shared<GltfTexture>(source.image, factor, source.wrapS, source.wrapT);
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw properties.error("file", e.what());
    }
}

}  // namespace character

#pragma once

// An RGB image in memory with bilinear lookups, shared by the "image" texture and the
// "image" environment. Internal to the engine library.

#include <engine/image.h>
#include <engine/math.h>

#include <filesystem>
#include <vector>

namespace engine {

class ImageMap {
public:
    enum class Wrap { Repeat, Clamp };

    // Reads an image file (size limits are checked before anything is allocated). Grey
    // images become grey RGB, alpha is ignored, negative values are clamped to 0. Throws
    // engine::Error for unreadable files and for NaN or infinite pixels.
    static ImageMap load(const std::filesystem::path& path);
    // The same from an image already read (linear light); `path` names it in errors.
    static ImageMap fromImage(const Image& image, const std::filesystem::path& path);

    // pixels: width * height values, rows top to bottom.
    ImageMap(int width, int height, std::vector<glm::vec3> pixels);

    int width() const { return width_; }
    int height() const { return height_; }
    const glm::vec3& texel(int x, int y) const { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }

    // Bilinear interpolation between texel centres. s runs from the left edge (0) to the right
    // edge (1), t from the top edge (0) to the bottom edge (1).
    glm::vec3 bilinear(glm::vec2 st, Wrap wrapS, Wrap wrapT) const;
    glm::vec3 average() const { return average_; }

private:
    int width_;
    int height_;
    std::vector<glm::vec3> pixels_;
    glm::vec3 average_{0.0f};
};

}  // namespace engine

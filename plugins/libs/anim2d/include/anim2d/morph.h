#pragma once

// Beier–Neely morphing: the in-between image at t in [0, 1] warps the first image so that its
// feature lines move to the lines interpolated at t, warps the second image the same way, and
// cross-dissolves the two, (1 - t) first + t second.

#include <anim2d/feature_lines.h>

#include <engine/image.h>

namespace anim2d {

// The image reconstructed at a point between pixel centres (pixel coordinates, see
// feature_lines.h): bilinear, with the edge pixels extended outwards. Writes image.channels
// values. Exactly the pixel's value at a pixel centre.
void sampleBilinear(const engine::Image& image, glm::dvec2 point, float* out);

// Warps `image` so that each pair's source line moves onto its target line.
engine::Image warpImage(const engine::Image& image, const FeatureLineSet& lines);

class Morph {
public:
    static constexpr int kMaxChannels = 4;

    // Throws engine::Error if the images differ in size or channel count, have more than
    // kMaxChannels channels, or the lines are not valid (validate()).
    Morph(engine::Image first, engine::Image second, FeatureLineSet lines);

    int width() const { return first_.width; }
    int height() const { return first_.height; }
    int channels() const { return first_.channels; }
    const engine::Image& first() const { return first_; }
    const engine::Image& second() const { return second_; }

    // The in-between image at t (clamped to [0, 1]) at a point in pixel coordinates; writes
    // channels() values to `out`. Exactly the first image's pixel at t = 0 and the second's
    // at t = 1.
    void sample(glm::dvec2 point, double t, float* out) const;
    // The whole in-between image at t, one sample at each pixel centre.
    engine::Image frame(double t) const;

private:
    engine::Image first_, second_;
    FeatureLineSet lines_;
};

}  // namespace anim2d

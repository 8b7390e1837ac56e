// Beier–Neely morphing and warping of whole images.

#include <anim2d/morph.h>

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace anim2d {

namespace {

// One axis of a bilinear lookup: the two pixels around a coordinate and the weight of the
// second, the coordinate clamped to the outermost pixel centres (edge extension).
struct Taps {
    int first, second;
    double weight;
};

Taps taps(double coordinate, int size) {
    double x = coordinate - 0.5;  // pixel centres at i + 0.5
    x = std::isfinite(x) ? std::clamp(x, 0.0, double(size - 1)) : 0.0;  // clamped before the cast to int
    const int first = int(std::floor(x));
    return {first, std::min(first + 1, size - 1), x - double(first)};
}

// An image of `like`'s size and channels whose pixel (x, y) is pixel(centre, out).
template <class PixelFunction>
engine::Image imageOfPixels(const engine::Image& like, const PixelFunction& pixel) {
    engine::Image result(like.width, like.height, like.channels);
    result.channelNames = like.channelNames;
    // One thread: a frame of a few hundred thousand pixels and lines takes a fraction of a
    // second, and OpenImageIO's parallel_for header alone doubled this file's compile time.
    for (int y = 0; y < like.height; ++y)
        for (int x = 0; x < like.width; ++x) pixel(glm::dvec2(x + 0.5, y + 0.5), result.at(x, y));
    return result;
}

}  // namespace

void sampleBilinear(const engine::Image& image, glm::dvec2 point, float* out) {
    const Taps sx = taps(point.x, image.width), sy = taps(point.y, image.height);
    const float *p00 = image.at(sx.first, sy.first), *p10 = image.at(sx.second, sy.first);
    const float *p01 = image.at(sx.first, sy.second), *p11 = image.at(sx.second, sy.second);
    for (int c = 0; c < image.channels; ++c) {
        // (1 - w) a + w b: exactly a when w = 0, so pixel centres give back their pixel.
        const double top = (1.0 - sx.weight) * p00[c] + sx.weight * p10[c];
        const double bottom = (1.0 - sx.weight) * p01[c] + sx.weight * p11[c];
        out[c] = float((1.0 - sy.weight) * top + sy.weight * bottom);
    }
}

engine::Image warpImage(const engine::Image& image, const FeatureLineSet& lines) {
    validate(lines);
    return imageOfPixels(image, [&](glm::dvec2 centre, float* out) {
        DisplacementField field(centre, lines.weights);
        for (const LinePair& pair : lines.pairs) field.add(pair.target, pair.source);
        sampleBilinear(image, field.sampledPoint(), out);
    });
}

Morph::Morph(engine::Image first, engine::Image second, FeatureLineSet lines)
    : first_(std::move(first)), second_(std::move(second)), lines_(std::move(lines)) {
    const auto size = [](const engine::Image& image) {
        return std::to_string(image.width) + "x" + std::to_string(image.height) + " with " + std::to_string(image.channels) + " channels";
    };
    if (first_.width != second_.width || first_.height != second_.height || first_.channels != second_.channels)
        throw engine::Error("the two images of a morph must have the same size and channels: " + size(first_) + " and " + size(second_));
    if (first_.channels < 1 || first_.channels > kMaxChannels || first_.width < 1 || first_.height < 1)
        throw engine::Error("a morph needs images of 1 to " + std::to_string(kMaxChannels) + " channels, not " + size(first_));
    validate(lines_);
}

void Morph::sample(glm::dvec2 point, double t, float* out) const {
    t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
    DisplacementField toFirst(point, lines_.weights), toSecond(point, lines_.weights);
    for (const LinePair& pair : lines_.pairs) {
        const FeatureLine between = interpolate(pair.source, pair.target, t);
        toFirst.add(between, pair.source);
        toSecond.add(between, pair.target);
    }
    float a[kMaxChannels], b[kMaxChannels];
    sampleBilinear(first_, toFirst.sampledPoint(), a);
    sampleBilinear(second_, toSecond.sampledPoint(), b);
    for (int c = 0; c < channels(); ++c) out[c] = float((1.0 - t) * a[c] + t * b[c]);
}

engine::Image Morph::frame(double t) const {
    return imageOfPixels(first_, [&](glm::dvec2 centre, float* out) { sample(centre, t, out); });
}

}  // namespace anim2d

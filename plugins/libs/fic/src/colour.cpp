#include <fic/colour.h>

#include <engine/error.h>

#include <algorithm>
#include <string>

namespace fic {

ColourModel colourModelFor(const engine::Image& image) {
    if (image.channels == 1 || image.channels == 2) return ColourModel::Grey;
    if (image.channels == 3 || image.channels == 4) return ColourModel::YCbCr420;
    throw engine::Error("fic: cannot code an image of " + std::to_string(image.channels) + " channels (1 to 4)");
}

std::vector<Plane> channelPlanes(const engine::Image& image) {
    const int count = colourModelFor(image) == ColourModel::Grey ? 1 : 3;
    std::vector<Plane> planes(std::size_t(count), Plane(image.width, image.height));
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < count; ++c) planes[std::size_t(c)].at(x, y) = 255.0f * image.at(x, y)[c];
    return planes;
}

std::vector<Plane> toPlanes(const engine::Image& image) {
    std::vector<Plane> rgb = channelPlanes(image);
    if (rgb.size() == 1) return rgb;
    const int w = image.width, h = image.height;
    Plane luma(w, h), cb(w, h), cr(w, h);
    for (std::size_t i = 0; i < luma.values.size(); ++i) {
        const float r = rgb[0].values[i], g = rgb[1].values[i], b = rgb[2].values[i];
        luma.values[i] = 0.299f * r + 0.587f * g + 0.114f * b;
        cb.values[i] = 128.0f - 0.168736f * r - 0.331264f * g + 0.5f * b;
        cr.values[i] = 128.0f + 0.5f * r - 0.418688f * g - 0.081312f * b;
    }
    // Chroma: the mean of each 2x2 block (of the pixels that exist at odd edges).
    const auto subsample = [&](const Plane& full) {
        Plane half((w + 1) / 2, (h + 1) / 2);
        for (int y = 0; y < half.height; ++y)
            for (int x = 0; x < half.width; ++x) {
                float sum = 0.0f;
                int count = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx)
                        if (2 * x + dx < w && 2 * y + dy < h) sum += full.at(2 * x + dx, 2 * y + dy), ++count;
                half.at(x, y) = sum / float(count);
            }
        return half;
    };
    return {std::move(luma), subsample(cb), subsample(cr)};
}

engine::Image fromPlanes(const std::vector<Plane>& planes, ColourModel model) {
    const int w = planes.front().width, h = planes.front().height;
    const int channels = model == ColourModel::Grey ? 1 : 3;
    engine::Image image(w, h, channels);
    const auto unit = [](float v) { return std::clamp(v / 255.0f, 0.0f, 1.0f); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = image.at(x, y);
            const float luma = planes[0].at(x, y);
            if (channels == 1) {
                p[0] = unit(luma);
                continue;
            }
            const float cb = planes[1].at(x, y) - 128.0f, cr = planes[2].at(x, y) - 128.0f;
            p[0] = unit(luma + 1.402f * cr);
            p[1] = unit(luma - 0.344136f * cb - 0.714136f * cr);
            p[2] = unit(luma + 1.772f * cb);
        }
    return image;
}

}  // namespace fic

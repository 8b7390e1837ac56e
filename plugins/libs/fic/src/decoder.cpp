#include <fic/colour.h>
#include <fic/decoder.h>

#include "isometry.h"

#include <engine/error.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

namespace fic {

PlaneOperator::PlaneOperator(const EncodedPlane& plane, const CodingParameters& parameters, int scale)
    : scale_(scale), width_(paddedSide(plane.width, parameters) * scale), height_(paddedSide(plane.height, parameters) * scale) {
    engine::checkImageSize(width_, height_);
    const int halfStride = width_ / 2;
    for (int log2 = parameters.minRangeLog2; log2 <= parameters.maxRangeLog2; ++log2)
        for (int t = 0; t < kIsometries; ++t) offsetTables_.push_back(isometryOffsets(t, (1 << log2) * scale, halfStride));
    maps_.reserve(plane.transforms.size());
    for (const Transform& t : plane.transforms) {
        Map m;
        m.x = t.x * scale;
        m.y = t.y * scale;
        m.size = (1 << t.sizeLog2) * scale;
        // Domains lie on even pixels (domainLattice), so their shrunk image starts on a pixel.
        m.domainOffset = (t.domainY * scale / 2) * halfStride + t.domainX * scale / 2;
        m.sourceOffsets = offsetTables_[std::size_t((t.sizeLog2 - parameters.minRangeLog2) * kIsometries + t.isometry)].data();
        m.scale = float(t.scale());
        m.offset = float(t.offset(parameters.offsetStep));
        maps_.push_back(m);
    }
    half_.resize(std::size_t(width_ / 2) * std::size_t(height_ / 2));
}

void PlaneOperator::apply(const std::vector<float>& in, std::vector<float>& out) const {
    const int halfWidth = width_ / 2, halfHeight = height_ / 2;
    for (int y = 0; y < halfHeight; ++y) {
        const float* row0 = &in[std::size_t(2 * y) * std::size_t(width_)];
        const float* row1 = row0 + width_;
        float* h = &half_[std::size_t(y) * std::size_t(halfWidth)];
        for (int x = 0; x < halfWidth; ++x) h[x] = 0.25f * (row0[2 * x] + row0[2 * x + 1] + row1[2 * x] + row1[2 * x + 1]);
    }
    out.resize(in.size());
    for (const Map& m : maps_) {
        float* row = &out[std::size_t(m.y) * std::size_t(width_) + std::size_t(m.x)];
        if (m.scale == 0.0f) {
            for (int j = 0; j < m.size; ++j, row += width_) std::fill(row, row + m.size, m.offset);
            continue;
        }
        const float* domain = &half_[std::size_t(m.domainOffset)];
        const int* source = m.sourceOffsets;
        for (int j = 0; j < m.size; ++j, row += width_, source += m.size)
            for (int i = 0; i < m.size; ++i) row[i] = m.scale * domain[source[i]] + m.offset;
    }
}

double PlaneOperator::contractivity() const {
    double c = 0.0;
    for (const Map& m : maps_) c = std::max(c, double(std::abs(m.scale)));
    return c;
}

void PlaneOperator::smoothRangeEdges(std::vector<float>& image) const {
    // Fisher's weights across a block edge: each side moves a quarter of the way to the other.
    const auto blend = [](float& a, float& b) {
        const float pa = a, pb = b;
        a = 0.75f * pa + 0.25f * pb;
        b = 0.25f * pa + 0.75f * pb;
    };
    // Every edge between two ranges is the left or top edge of exactly one of them.
    for (const Map& m : maps_) {
        if (m.x > 0)
            for (int j = 0; j < m.size; ++j) {
                float* p = &image[std::size_t(m.y + j) * std::size_t(width_) + std::size_t(m.x)];
                blend(p[-1], p[0]);
            }
        if (m.y > 0)
            for (int i = 0; i < m.size; ++i) {
                float* p = &image[std::size_t(m.y) * std::size_t(width_) + std::size_t(m.x + i)];
                blend(p[-width_], p[0]);
            }
    }
}

namespace {

struct PlaneDecode {
    Plane plane;  // cropped to `width` x `height` of the fine grid
    int iterations = 0;
    bool converged = false;
};

PlaneDecode decodePlane(const EncodedPlane& encoded, const CodingParameters& parameters, int scale, int width, int height,
                        const DecodeOptions& options) {
    const PlaneOperator w(encoded, parameters, scale);
    std::vector<float> current(std::size_t(w.width()) * std::size_t(w.height()), 128.0f);
    if (options.start)
        for (int y = 0; y < w.height(); ++y)
            for (int x = 0; x < w.width(); ++x) current[std::size_t(y) * std::size_t(w.width()) + std::size_t(x)] = options.start(x, y);
    std::vector<float> next;
    PlaneDecode result;
    while (result.iterations < options.maxIterations) {
        w.apply(current, next);
        ++result.iterations;
        double change = 0.0;
        for (std::size_t i = 0; i < current.size(); ++i) {
            const double d = double(next[i]) - current[i];
            change += d * d;
        }
        current.swap(next);
        if (std::sqrt(change / double(current.size())) < options.threshold) {
            result.converged = true;
            break;
        }
    }
    if (options.postFilter) w.smoothRangeEdges(current);
    result.plane = Plane(width, height);
    for (int y = 0; y < height; ++y)
        std::copy_n(&current[std::size_t(y) * std::size_t(w.width())], width, &result.plane.values[std::size_t(y) * std::size_t(width)]);
    return result;
}

engine::Image resample(const engine::Image& image, int width, int height) {
    const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    const OIIO::ImageBuf source(spec, const_cast<float*>(image.pixels.data()));
    OIIO::ImageBuf target(OIIO::ImageSpec(width, height, image.channels, OIIO::TypeDesc::FLOAT));
    if (!OIIO::ImageBufAlgo::resize(target, source, "", 0.0f, target.roi(), 1))
        throw engine::Error("fic: cannot resample the decoded image: " + target.geterror());
    engine::Image out(width, height, image.channels);
    target.get_pixels(target.roi(), OIIO::TypeDesc::FLOAT, out.pixels.data());
    for (float& v : out.pixels) v = std::clamp(v, 0.0f, 1.0f);
    return out;
}

}  // namespace

DecodeResult decode(const EncodedImage& encoded, const DecodeOptions& options) {
    if (!(options.scale > 0.0) || !std::isfinite(options.scale))
        throw engine::Error("fic: decode scale " + std::to_string(options.scale) + " must be a positive number");
    if (options.width < 0) throw engine::Error("fic: decode width " + std::to_string(options.width) + " must be positive");
    if (options.maxIterations < 1) throw engine::Error("fic: at least one decoding iteration is needed");
    const double wantedWidth = options.width > 0 ? double(options.width) : encoded.width * options.scale;
    const double scale = wantedWidth / encoded.width;
    const auto side = [](double v) { return int(std::max(1.0, std::min(std::round(v), 1e9))); };
    const int outWidth = side(wantedWidth), outHeight = side(encoded.height * scale);
    engine::checkImageSize(outWidth, outHeight);

    // Integer scales run the maps on a finer grid; other scales decode at the next integer
    // scale and resample.
    const int gridScale = std::max(1, int(std::ceil(scale - 1e-9)));
    const int gridWidth = encoded.width * gridScale, gridHeight = encoded.height * gridScale;
    engine::checkImageSize(gridWidth, gridHeight);
    DecodeResult result;
    result.converged = true;
    std::vector<Plane> planes;
    for (std::size_t p = 0; p < encoded.planes.size(); ++p) {
        // Chroma planes are half size: decoding them twice as fine brings them to full size.
        const int planeScale = p == 0 ? gridScale : 2 * gridScale;
        PlaneDecode d = decodePlane(encoded.planes[p], encoded.parameters, planeScale, gridWidth, gridHeight, options);
        result.iterations = std::max(result.iterations, d.iterations);
        result.converged = result.converged && d.converged;
        planes.push_back(std::move(d.plane));
    }
    result.image = fromPlanes(planes, encoded.colour);
    if (outWidth != gridWidth || outHeight != gridHeight) result.image = resample(result.image, outWidth, outHeight);
    return result;
}

}  // namespace fic

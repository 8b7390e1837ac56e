#pragma once

// The fractal decoder: iterates the stored maps from a start image until the image stops
// changing, at any resolution.

#include <fic/ifs.h>
#include <fic/plane.h>

#include <engine/image.h>

#include <functional>
#include <vector>

namespace fic {

struct DecodeOptions {
    // Output size: width > 0 fixes it (height follows the aspect ratio), otherwise
    // round(scale * size). Integer scales run the maps on a grid `scale` times finer;
    // others decode at the next integer scale and resample (docs/fic.md).
    double scale = 1.0;
    int width = 0;
    // Iterate until the RMS change of an iteration is below `threshold` grey levels, or at
    // most maxIterations times.
    int maxIterations = 50;
    double threshold = 0.05;
    // Smooth the two pixels either side of every range edge after the last iteration.
    bool postFilter = true;
    // The start image, a grey level for each pixel of the decoding grid; empty: mid grey.
    std::function<float(int x, int y)> start;
};

struct DecodeResult {
    engine::Image image;  // 1 or 3 channels, values in [0, 1] as stored in 8-bit files
    int iterations = 0;   // the most any plane needed
    bool converged = false;  // every plane got below the threshold
};

// Throws engine::Error if the requested size is beyond engine::kMaxImageSide or
// engine::kMaxImagePixels, or the scale is not positive.
DecodeResult decode(const EncodedImage& encoded, const DecodeOptions& options = {});

// The map W of one plane on the grid `scale` times finer than the padded plane, for
// decoding and for checking that it is a contraction.
class PlaneOperator {
public:
    PlaneOperator(const EncodedPlane& plane, const CodingParameters& parameters, int scale);

    int width() const { return width_; }    // padded plane side times scale
    int height() const { return height_; }
    // out = W(in); both width() * height() values.
    void apply(const std::vector<float>& in, std::vector<float>& out) const;
    // max |s|: W shrinks sup-norm distances by at least this factor.
    double contractivity() const;
    // Fisher's post-filter across every range edge, in place.
    void smoothRangeEdges(std::vector<float>& image) const;

private:
    struct Map {
        int x, y, size;            // range, on the fine grid
        int domainOffset;          // top-left of the shrunk domain in the half-size image
        const int* sourceOffsets;  // per range pixel, into the half-size image
        float scale, offset;
    };
    int scale_;
    int width_, height_;
    std::vector<Map> maps_;
    std::vector<std::vector<int>> offsetTables_;  // per (size level, isometry)
    mutable std::vector<float> half_;  // apply()'s shrunk input: one operator per thread
};

}  // namespace fic

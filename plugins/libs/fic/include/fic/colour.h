#pragma once

// Between engine images (values as stored, in [0, 1]) and the planes the coder works on.

#include <fic/ifs.h>
#include <fic/plane.h>

#include <engine/image.h>

#include <vector>

namespace fic {

// One or two channels (grey, grey + alpha) give a Grey plane; three or four (RGB, RGBA) give
// Y, Cb, Cr with chroma averaged over 2x2 pixels. Alpha is dropped. Throws engine::Error for
// other channel counts.
ColourModel colourModelFor(const engine::Image& image);
std::vector<Plane> toPlanes(const engine::Image& image);
// The inverse: planes of the model at one size (chroma already brought to the luma size)
// to an image of 1 or 3 channels, values clamped to [0, 1].
engine::Image fromPlanes(const std::vector<Plane>& planes, ColourModel model);
// The planes of an image at full size, for comparing decoded images with originals: grey,
// or R, G, B (after the chroma subsampling the codec applies is undone, i.e. as stored).
std::vector<Plane> channelPlanes(const engine::Image& image);

}  // namespace fic

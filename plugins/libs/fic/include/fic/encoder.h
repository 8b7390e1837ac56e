#pragma once

// The fractal encoder: quadtree partition, Saupe's nearest-neighbour domain search, least-
// squares contrast and brightness, and a choice of partition by one of three targets.

#include <fic/ifs.h>

#include <engine/image.h>

#include <cstdint>
#include <vector>

namespace fic {

enum class Target {
    // Fisher's rule: a range is split while its RMS error exceeds `value` grey levels.
    Tolerance,
    // The smallest file error for at most width * height * channels / value bytes
    // (value = compression ratio against 8-bit samples; channels 1 or 3).
    Ratio,
    // The smallest file whose decoded PSNR is at least `value` dB.
    Psnr,
};

struct EncodeOptions {
    Target target = Target::Tolerance;
    double value = 8.0;
    CodingParameters parameters;
    // Search effort: candidates taken from the kd-tree for each sign of s, and how many of
    // its leaves a query may visit (approximate nearest neighbours).
    int candidates = 16;
    int maxLeaves = 16;
};

struct EncodeResult {
    EncodedImage encoded;
    std::vector<std::uint8_t> bytes;  // the .fic file
    double psnr = 0.0;  // of the default decode (DecodeOptions{}) against the input, 8-bit
    int decodeIterations = 0;  // of that decode
};

// Throws engine::Error for empty images, sizes beyond the format's limits, or targets out
// of range (value <= 0).
EncodeResult encode(const engine::Image& image, const EncodeOptions& options = {});

}  // namespace fic

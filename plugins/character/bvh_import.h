#pragma once

// BVH motion capture import: the HIERARCHY (joints, offsets, channels, End Sites) becomes a
// skeleton, the MOTION frames one clip with a key per frame.

#include "character_asset.h"

#include <filesystem>

namespace character {

// The CMU motion capture database's unit: 1 BVH unit = (1 / 0.45) inch = 0.056444 m.
inline constexpr float kCmuMetresPerUnit = 0.056444f;

// Most key values (frames times channels) a BVH file may hold; a larger file is refused
// before its frames are read.
inline constexpr std::size_t kMaxBvhValues = std::size_t(1) << 26;

// Reads a BVH file with its lengths multiplied by `metresPerUnit`. Each JOINT (and each End
// Site, named "<parent> end") is a joint whose rest translation is its OFFSET; rotation channels
// compose in the order the file lists them (CMU: "Zrotation Yrotation Xrotation", R = Rz Ry Rx,
// degrees); position channels are added to the offset. The clip (named after the file) has one
// LINEAR key per frame, frame i at i * Frame Time seconds. Line endings may be LF, CRLF or a
// mix. A malformed file (a missing brace or keyword, an unknown channel, a frame line with the
// wrong number of values, a value that is not a finite number, fewer frames than declared)
// throws engine::Error naming file:line.
CharacterAsset importBvh(const std::filesystem::path& file, float metresPerUnit = kCmuMetresPerUnit);

}  // namespace character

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

// A BVH file as it is written: the hierarchy in file order (each joint after its parent, End
// Sites as joints without channels) and the frames' values, in file units and degrees.
enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
struct BvhJoint {
    std::string name;            // End Sites: "<parent> end"
    int parent = -1;
    glm::vec3 offset{0.0f};
    std::vector<BvhChannel> channels;
    bool endSite = false;
    std::size_t firstValue = 0;  // of its channels in a frame
};
struct BvhMotion {
    std::vector<BvhJoint> joints;
    float frameTime = 1.0f / 120.0f;  // seconds
    std::size_t frames = 0;
    std::vector<float> values;        // frames x channelCount(), frame after frame
    std::size_t channelCount() const;
};

// Parses a BVH file as it is (errors as importBvh's).
BvhMotion readBvh(const std::filesystem::path& file);

// The motion as a character: lengths multiplied by `metresPerUnit`, one clip called `clipName`
// (see importBvh).
CharacterAsset assetFromBvh(const BvhMotion& motion, float metresPerUnit, const std::string& clipName);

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

#pragma once

// BVH motion capture output: a skeleton and a clip as a BVH file (ZYX Euler channels), and a
// BvhMotion as text, so that tools can convert a retargeted capture to BVH.

#include "bvh_import.h"

#include <filesystem>
#include <string>

namespace character {

// The clip sampled every `frameTime` seconds from its start to its end (the last frame at or
// before the end) as a BVH motion of the skeleton, lengths divided by `metresPerUnit`. Joints
// keep the skeleton's order (parents first, each joint's children together in a depth-first
// pass). Every joint has "Zrotation Yrotation Xrotation" channels (R = Rz Ry Rx, degrees, each
// angle kept within 180 degrees of the previous frame's); the root and every joint the clip
// translates also "Xposition Yposition Zposition" first, added to the offset (the rest
// translation). A leaf joint without channels in the clip and without a rest rotation becomes
// an End Site; another leaf gets an End Site of zero offset below it. Throws engine::Error for
// a skeleton that BVH cannot hold: more than one root, a joint that scales, a frame time that
// is not positive or more than kMaxBvhValues values.
BvhMotion bvhFromClip(const Skeleton& skeleton, const Clip& clip, float frameTime, float metresPerUnit = kCmuMetresPerUnit);

// The motion as BVH text: every number the shortest decimal that reads back as the same float
// (std::to_chars), so readBvh(writeBvh(m)) gives m's values exactly. Whitespace in joint names
// (which BVH cannot hold) becomes '_'.
std::string formatBvh(const BvhMotion& motion);

// formatBvh() into a file, atomically (engine::writeAtomically): the file appears whole or not
// at all. Throws engine::Error naming the file.
void writeBvh(const std::filesystem::path& file, const BvhMotion& motion);

}  // namespace character

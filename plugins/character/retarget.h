#pragma once

// Retargeting a motion capture (a BVH skeleton and clip) onto another skeleton (a glTF
// character's) through a joint-name map (docs/characters.md, "Retargeting").
//
// Rest-pose alignment: for each mapped pair (capture joint b, character joint g) a rotation C_g
// turns the character's bind-pose bones from g (towards its mapped children) onto the
// capture's rest-pose bones. At each key the capture's model-space rotation relative to its
// rest pose, D(t) = R_q(t) R_q,rest^-1, is applied after it: R_g(t) = D(t) C_g R_g,bind, where q
// is the capture joint that carries the bones (the parent of the first child's capture joint:
// CMU files put unmapped joints with rotations of their own, such as lowerback, between mapped
// ones). A final correction turns g's bones onto the capture's bones at that key (the first
// exactly, the others by the best twist about it), so the mapped bones point, in model space,
// the way the capture's bones point. The mapped root also follows the capture's root
// translation, scaled by the ratio of the two skeletons' leg lengths.

#include "character_asset.h"

#include <engine/error.h>

#include <filesystem>
#include <string>
#include <vector>

namespace character {

// A joint-name map file as written: pairs of (capture joint name, character joint name), each
// with where it was written.
//
//   {"description": "CMU subject 131 naming onto RiggedFigure",
//    "joints": {"Hips": "torso_joint_1", "LeftHip": "leg_joint_L_1", ...}}
struct JointMap {
    struct Entry {
        std::string source;
        std::string target;
        engine::FileLoc loc;  // the entry's key in the map file
    };
    std::vector<Entry> entries;
};

// Reads a map file; a syntax error, a missing "joints" object, a name that is not a string, an
// unknown key or a character joint named twice throws engine::Error at file:line:column.
JointMap readJointMap(const std::filesystem::path& file);

struct JointPair {
    int source = -1;  // capture joint
    int target = -1;  // character joint
};

// The map's names as joints of the two skeletons. A name a skeleton lacks throws
// engine::Error at the entry (file:line:column), naming the file that lacks it (`sourceFile`, `targetFile`)
// and listing its joints; so does a map without the capture's root joint.
std::vector<JointPair> resolveJointMap(const JointMap& map, const Skeleton& source, const std::string& sourceFile,
                                       const Skeleton& target, const std::string& targetFile);

// What retargeting computes once from the two rest poses.
struct Retargeting {
    struct Alignment {
        glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // C_g, model space
        int carrier = -1;                             // q: the capture joint whose rotation D(t) is
        std::vector<int> children;                    // pairs of g's mapped bones, matched at each key
    };
    std::vector<JointPair> pairs;     // in character joint order (parents first)
    std::vector<Alignment> align;     // one per pair
    float legScale = 1.0f;            // character leg length / capture leg length
    int rootPair = -1;                // the pair of the capture's root joint
    glm::vec3 sourceGroundedRoot{0.0f};  // the capture's rest root position, the pose stood on y = 0
    glm::vec3 targetGroundedRoot{0.0f};  // the character's bind root position, likewise
};

// Alignment of the capture's rest pose (source.rest: channels all zero) and the character's bind
// pose (target.rest). C_g turns the direction from g to its first mapped child (of the nearest
// mapped joints below it, in character joint order) onto the capture's exactly, then twists
// about it by the angle that best fits the other children (least squares); a joint without
// mapped children keeps its mapped parent's alignment. The leg length of each skeleton is the
// length of the joint chain from the root pair to the mapped joint lowest in the capture's rest
// pose. Throws engine::Error if the root pair's character joint has a mapped ancestor.
Retargeting alignRestPoses(const Skeleton& source, const Skeleton& target, std::vector<JointPair> pairs);

// The capture clip as a clip of the character: a LINEAR rotation key per capture key time for
// every mapped joint, and translation keys for the root pair's joint:
//   p_g(t) = targetGroundedRoot + legScale (p_b(t) - sourceGroundedRoot)   (model space)
// so that both skeletons' rest poses stand on y = 0 (CMU rest poses have the hips at the origin).
// Other joints keep their bind transforms. Needs uniform scales on the character's joints.
Clip retargetClip(const Retargeting& retargeting, const Skeleton& source, const Clip& capture, const Skeleton& target,
                  const std::string& name);

}  // namespace character

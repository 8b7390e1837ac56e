#pragma once

// The animation runtime, in the manner of ozz-animation: each step is a job, a struct of input
// spans, output spans and parameters, with validate() (are the inputs consistent?) and run()
// (validate, then compute; false without touching the outputs if invalid). Jobs never allocate:
// callers own every buffer, so a character can be evaluated every frame at a fixed cost.
//
//   SamplingJob       a clip at a time            -> local joint transforms
//   MorphWeightsJob   a clip at a time            -> one mesh's morph target weights
//   MorphJob          morph weights, vertices     -> morphed vertices (before skinning)
//   BlendingJob       weighted (masked) local poses, additive layers -> one local pose
//   AdditiveDifferenceJob  a pose and its reference -> the difference an additive layer adds
//   LocalToModelJob   local transforms            -> model-space matrices (one forward pass)
//   SkinningJob       skinning matrices, vertices -> posed positions and normals (skinning_jobs.h,
//                     with dual-quaternion skinning)
//   TwoBoneIkJob      three joint positions, target, pole -> rotations that reach the target
//   FabrikJob         a chain's joint positions, target  -> positions that reach the target

#include "character_asset.h"
#include "skinning_jobs.h"

#include <span>
#include <utility>

namespace character {

// How a clip plays: `speed` clip seconds per scene second (negative plays backwards); looping
// clips wrap around [start, end), others hold their first and last pose.
struct Playback {
    float speed = 1.0f;
    bool loop = true;
};

// The time on the clip's time line at scene time `time` (seconds).
float clipTime(const Clip& clip, double time, const Playback& playback);

// Phase-synchronised times of two cyclic clips blended by beta in [0, 1]: the blend's cycle lasts
// (1 - beta) a + beta b seconds (a, b: the clips' durations), and both clips are sampled at the
// same phase of their own cycle, so that events authored at the same phase (a foot contact)
// stay aligned however different the clips' lengths. Returns the two clip times.
std::pair<float, float> synchronisedClipTimes(const Clip& a, const Clip& b, float beta, double time, float speed);

// The weight of the incoming clip of a cross-fade that starts at `start` and lasts `duration`
// seconds: 0 before, 1 after, smoothstep in between (so the blend has no velocity jump).
float crossFadeWeight(double time, double start, double duration);

// Samples every channel of `clip` at `time` (clamped to [start, end]). Joints that no channel
// animates, and the properties a channel does not animate, keep their `rest` value.
// Translation and scale interpolate linearly, rotation by shortest-arc SLERP (normalised),
// CubicSpline by cubic Hermite between the keys' values and tangents (rotations normalised
// afterwards), Step holds each key's value.
struct SamplingJob {
    const Clip* clip = nullptr;
    float time = 0.0f;
    std::span<const JointTransform> rest;
    std::span<JointTransform> output;  // as many as rest

    bool validate() const;  // a clip, equal sizes, every channel's joint in range, finite time
    bool run() const;
};

// The morph target weights of the mesh on `joint` at `time`: the clip's weight channel on that
// joint (interpolated as SamplingJob interpolates), or `defaults` when the clip (which may be
// null) has none.
struct MorphWeightsJob {
    const Clip* clip = nullptr;
    float time = 0.0f;
    std::uint32_t joint = 0;
    std::span<const float> defaults;
    std::span<float> output;  // as many as defaults

    bool validate() const;  // equal sizes, the channel's weights in range, finite time
    bool run() const;

private:
    const WeightChannel* channel() const;
};

// Morph targets: out = base + sum_t weights[t] delta_t, for positions and (renormalised) normals.
struct MorphJob {
    const MorphTargets* targets = nullptr;
    std::span<const float> weights;  // targets->count
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;  // empty, or one per position
    std::span<glm::vec3> outPositions;   // one per position
    std::span<glm::vec3> outNormals;     // as many as normals

    bool validate() const;
    bool run() const;
};

// One pose of a blend and its weight (>= 0), optionally per joint: joint j's weight is
// weight * jointWeights[j] (a mask: 1 on the joints the layer drives, 0 elsewhere).
struct BlendLayer {
    std::span<const JointTransform> pose;
    float weight = 0.0f;
    std::span<const float> jointWeights;  // empty (1 for every joint), or one per joint, each >= 0
};

// The weighted average of local poses, joint by joint: translations and scales averaged,
// rotations averaged as quaternions turned into one hemisphere and normalised (exact for two
// layers at the ends, close to SLERP in between). Layers of weight 0 at a joint contribute
// nothing there, and a single contributing layer is copied unchanged, so a blend at beta = 0
// or 1 is exactly the clip. A joint no layer weighs keeps `rest`.
//
// Then each additive layer, in order, adds a difference pose (AdditiveDifferenceJob) with its
// weight w at each joint: translation + w dt, rotation times the unit quaternion w of the way
// from identity to dr (normalised lerp; dr itself at w = 1), scale times 1 + w (ds - 1).
// Weight 0 leaves the pose as it is; weight 1 on the reference pose gives back the clip.
struct BlendingJob {
    std::span<const BlendLayer> layers;
    std::span<const JointTransform> rest;
    std::span<JointTransform> output;      // as many as rest; must not overlap the inputs
    std::span<const BlendLayer> additive;  // difference poses, added on top in order

    bool validate() const;  // equal sizes, finite weights >= 0 (also per joint)
    bool run() const;
};

// An additive clip's difference from its reference pose, joint by joint: translation
// p.t - r.t, rotation conj(r.r) p.r, scale p.s / r.s; BlendingJob adds it back on top of any
// pose. With pose the sampled clip and reference the clip at its reference time.
struct AdditiveDifferenceJob {
    std::span<const JointTransform> pose;
    std::span<const JointTransform> reference;  // as many as pose, scales without a zero component
    std::span<JointTransform> output;           // as many as pose

    bool validate() const;
    bool run() const;
};

// A per-joint weight mask for BlendLayer::jointWeights: 1 on the joints listed in `roots` and
// on all their descendants, 0 elsewhere (one forward pass: parents come before children).
// `mask` must have one entry per joint; false if a root is out of range.
bool jointMask(const Skeleton& skeleton, std::span<const std::uint32_t> roots, std::span<float> mask);

// Model-space matrices: models[j] = models[parent[j]] * local[j], roots get root * local[j].
// One forward pass, because parents come before children.
struct LocalToModelJob {
    const Skeleton* skeleton = nullptr;
    std::span<const JointTransform> locals;
    glm::mat4 root{1.0f};
    std::span<glm::mat4> models;  // as many as joints

    bool validate() const;
    bool run() const;
};

// Analytic two-link inverse kinematics in 3D. A chain root -> mid -> end (model-space joint
// positions) of link lengths L1 = |mid - root| and L2 = |end - mid| is bent so that the end
// reaches `target`, in the plane through root and target that contains the pole vector (the
// side the middle joint bends towards, e.g. ahead of a knee). With d = |target - root| the
// bend angle between the links is theta2 = acos((d^2 - L1^2 - L2^2) / (2 L1 L2)). A target
// beyond reach (d > L1 + L2) gives the fully extended chain pointing at it; one closer than
// |L1 - L2| gives the folded chain. Outputs are the model-space rotations to apply at the root
// (to the whole chain) and then at the mid joint, and the new mid and end positions.
struct TwoBoneIkJob {
    glm::vec3 root{0.0f};
    glm::vec3 mid{0.0f};
    glm::vec3 end{0.0f};
    glm::vec3 target{0.0f};
    glm::vec3 pole{0.0f, 0.0f, 1.0f};  // a point the middle joint bends towards

    glm::quat* rootRotation = nullptr;
    glm::quat* midRotation = nullptr;
    glm::vec3* newMid = nullptr;
    glm::vec3* newEnd = nullptr;
    bool* reached = nullptr;  // optional: false when the target was out of reach

    bool validate() const;  // finite inputs, links of non-zero length, outputs set
    bool run() const;
};

// FABRIK (forward and backward reaching inverse kinematics) for a chain of any length: passes
// that drag the chain from its end to the target and back from its fixed root, keeping every
// link's length, until the end is within `tolerance` of the target or `maxIterations` passes
// have run. A target beyond reach gives the chain stretched straight towards it. Joint limits
// are not modelled. Positions in, positions out (the caller turns them into rotations).
struct FabrikJob {
    std::span<const glm::vec3> chain;  // root first; at least two joints, links of non-zero length
    glm::vec3 target{0.0f};
    float tolerance = 1e-5f;  // distance, same unit as the positions
    int maxIterations = 64;
    std::span<glm::vec3> output;  // as many as chain
    int* iterations = nullptr;    // optional: passes run
    bool* reached = nullptr;      // optional: end within tolerance of the target

    bool validate() const;
    bool run() const;
};

}  // namespace character

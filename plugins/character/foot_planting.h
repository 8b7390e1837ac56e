#pragma once

// Foot planting ("glue feet to the ground"), as a job in the manner of animation_jobs.h: an
// animated pose authored on flat ground (y = 0) is fitted onto a ground surface
// (engine/ground.h). Each leg is a chain hip -> knee -> ankle of the skeleton (each the
// parent of the next). For every leg whose ankle has ground under it:
//
//   1. the ankle's target is its animated position raised by the ground height h under it, so a
//      foot the animation puts on the floor lands on the surface and a swinging foot keeps its
//      clearance above it;
//   2. the whole body (the root transform) is moved up by the ground height under the middle
//      of the hips (the lowest h of the feet where there is no ground there), then lowered by
//      the most any leg lacks to reach its target from its hip (a downhill foot on a slope),
//      reach being the leg's length less 1e-4 of it (so that the knee's side stays defined);
//   3. each leg is bent by TwoBoneIkJob towards its target, in the plane of its animated bend
//      (the pole is the knee pushed away from the hip-ankle line), and its hip and knee local
//      rotations are replaced.
//
// The ankle joint keeps its local rotation (the foot turns with the shin). Joints between the
// legs and the root are assumed to carry uniform scale, as glTF skeletons do.

#include "character_asset.h"

#include <engine/ground.h>

#include <span>

namespace character {

struct Leg {
    std::uint32_t hip = 0, knee = 0, ankle = 0;  // skeleton joints: parents[knee] == hip, parents[ankle] == knee
};

struct FootPlantingJob {
    const Skeleton* skeleton = nullptr;
    std::span<const Leg> legs;
    const engine::Ground* ground = nullptr;
    glm::mat4 root{1.0f};                  // the model root transform, as for LocalToModelJob
    std::span<const JointTransform> pose;  // the animated local pose (one per joint)
    std::span<JointTransform> planted;     // out: the pose with the legs' hip and knee rotations
    std::span<glm::mat4> models;           // out: model matrices of `planted` under `plantedRoot`
    glm::mat4* plantedRoot = nullptr;      // optional out: root moved up or down (step 2)

    bool validate() const;  // sizes, a ground, legs of linked joints (a leg collapsed in the pose is left as it is)
    bool run() const;
};

}  // namespace character

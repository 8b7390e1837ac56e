#pragma once

// Inverse kinematics for chains of any length with joint limits, as jobs in the manner of
// animation_jobs.h (inputs, outputs, validate(), run(); run() refuses inconsistent inputs
// without touching the outputs, and nothing allocates):
//
//   CcdJob            a chain's joint positions, limits, target -> positions and link rotations
//   LimitedFabrikJob  the same problem solved by FABRIK with the limits applied on its way out
//
// A chain is joints 0 .. n-1 (root first) and links i = 0 .. n-2 from joint i to joint i + 1.
// Joint i's limit constrains the direction of link i relative to its *parent direction*: the
// direction of link i - 1 for i > 0, and `rootDirection` for the root (whose parent does not
// move). Limits are anatomical, not relative to the input pose: a hinge's angle 0 and a cone's
// axis are the parent direction, i.e. the straight chain.

#include <engine/math.h>

#include <span>

namespace character {

struct JointLimit {
    enum class Type {
        Free,   // any direction
        Hinge,  // the link turns about `axis` only, by a signed angle in [minAngle, maxAngle]
        Ball,   // the link stays within `cone` of the parent direction (any twist)
    };
    Type type = Type::Free;
    // Hinge: the rotation axis in the input pose (model space), perpendicular to the parent
    // direction and to the input link; it turns with the parent link as the chain moves. Within
    // about 1e-3 (0.06 degrees) is enough: the job makes it exactly perpendicular.
    glm::vec3 axis{0.0f, 0.0f, 1.0f};
    float minAngle = 0.0f;  // Hinge: radians, >= -pi; the angle is right-handed about axis
    float maxAngle = 0.0f;  // Hinge: radians, in [minAngle, pi]
    float cone = 0.0f;      // Ball: radians, in [0, pi]

    static JointLimit hinge(const glm::vec3& axis, float minAngle, float maxAngle) { return {Type::Hinge, axis, minAngle, maxAngle, 0.0f}; }
    static JointLimit ball(float cone) { return {Type::Ball, glm::vec3(0.0f, 0.0f, 1.0f), 0.0f, 0.0f, cone}; }
};

// What both solvers take and give. `rotations` is an output and the solvers' working memory:
// rotations[i] is the model-space rotation that takes link i from its input direction to its
// output one, including the twist a hinge needs (a skeleton applies it at joint i, after
// undoing the parent's: local_i = inverse(rotations[i - 1]) * rotations[i]).
struct IkChain {
    std::span<const glm::vec3> chain;    // root first; at least two joints, links of non-zero length
    std::span<const JointLimit> limits;  // empty (all free), or one per link (chain.size() - 1)
    glm::vec3 rootDirection{0.0f};       // the root's parent direction; zero: the input's first link
    glm::vec3 target{0.0f};
    float tolerance = 1e-5f;  // distance, same unit as the positions
    int maxIterations = 64;   // passes over the chain
    std::span<glm::vec3> output;     // as many as chain: the solved joint positions (output[0] = chain[0])
    std::span<glm::quat> rotations;  // one per link
    int* iterations = nullptr;       // optional: passes run
    bool* reached = nullptr;         // optional: end within tolerance of the target

    // Sizes agree, positions and target finite, links of non-zero length, tolerance >= 0,
    // maxIterations >= 1, rootDirection finite, limits in range, hinge axes (nearly)
    // perpendicular to their parent direction and input link.
    bool validate() const;
};

// Cyclic coordinate descent: each pass turns every joint, from the last to the root, by the
// shortest rotation that points the chain's end at the target, then projects the joint's link
// back into its limit (turning the links after it along, so their own limits still hold).
// After one pass every joint is within its limit; passes repeat until the end is within
// tolerance or maxIterations passes have run. Without limits a target beyond the chain's
// length gives the chain stretched straight towards it in one step.
struct CcdJob : IkChain {
    bool run() const;
};

// FABRIK with joint limits: each pass drags the chain from its end to the target (keeping link
// lengths), then rebuilds it from the fixed root, projecting each link into its limit, so
// limits hold after every pass. Without limits it is plain FABRIK (FabrikJob in
// animation_jobs.h, with link rotations as well); a target beyond reach gives the chain
// stretched straight towards it, as far as the limits let it.
struct LimitedFabrikJob : IkChain {
    bool run() const;
};

}  // namespace character

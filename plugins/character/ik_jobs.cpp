#include "ik_jobs.h"

#include "rotation_math.h"

#include <algorithm>
#include <cmath>

namespace character {

namespace {

// How far (relative) a hinge axis may be from perpendicular to its parent direction and input
// link before the chain is refused; closer than that it is made exactly perpendicular.
constexpr float kHingeAxisSlack = 1e-3f;

// The signed angle from unit `from` to `to` about unit `axis` (perpendicular to `from`), of
// `to`'s projection onto the plane perpendicular to axis; 0 when `to` is along the axis.
float angleAbout(const glm::vec3& axis, const glm::vec3& from, const glm::vec3& to) {
    return std::atan2(glm::dot(glm::cross(from, to), axis), glm::dot(from, to));
}

// The angle in [lo, hi] nearest to `angle` on the circle (all three in [-pi, pi]).
float clampOnCircle(float angle, float lo, float hi) {
    if (angle >= lo && angle <= hi) return angle;
    const auto distance = [angle](float bound) {
        const float d = std::abs(angle - bound);
        return std::min(d, 2.0f * engine::kPi - d);
    };
    return distance(lo) <= distance(hi) ? lo : hi;
}

// The direction nearest unit `link` within `cone` radians of unit `axis`.
glm::vec3 withinCone(const glm::vec3& axis, const glm::vec3& link, float cone) {
    const float angle = std::acos(std::clamp(glm::dot(axis, link), -1.0f, 1.0f));
    if (angle <= cone) return link;
    glm::vec3 turn = glm::cross(axis, link);
    // A link straight back along the axis: leave the cone on any side.
    if (!(glm::dot(turn, turn) > 1e-12f)) turn = shortestArc(glm::vec3(0, 0, 1), axis) * glm::vec3(1, 0, 0);
    return glm::angleAxis(cone, glm::normalize(turn)) * axis;
}

// A hinge in the input pose: its axis made exactly perpendicular to the parent direction and
// the input link, and the input link's angle about it from the parent direction.
struct HingeFrame {
    glm::vec3 axis{0.0f};
    float inputAngle = 0.0f;
    bool valid = false;  // the given axis was within kHingeAxisSlack of perpendicular
};

HingeFrame hingeFrame(const glm::vec3& givenAxis, const glm::vec3& parent, const glm::vec3& link) {
    HingeFrame hinge;
    const float length = glm::length(givenAxis);
    if (!(length > 0.0f)) return hinge;
    const glm::vec3 given = givenAxis / length;
    // Gram-Schmidt against the parent direction and the part of the link perpendicular to it.
    glm::vec3 axis = given - glm::dot(given, parent) * parent;
    bool valid = std::abs(glm::dot(given, parent)) <= kHingeAxisSlack;
    const glm::vec3 side = link - glm::dot(link, parent) * parent;
    if (glm::dot(side, side) > 1e-12f) {
        const glm::vec3 unitSide = glm::normalize(side);
        valid = valid && std::abs(glm::dot(given, unitSide)) <= kHingeAxisSlack;
        axis -= glm::dot(axis, unitSide) * unitSide;
    }
    hinge.axis = glm::normalize(axis);
    hinge.inputAngle = angleAbout(hinge.axis, parent, link);
    hinge.valid = valid;
    return hinge;
}

// The chain being solved: its input and its state, the link rotations (IkChain::rotations),
// from which the joint positions (IkChain::output) follow.
class ChainState {
public:
    explicit ChainState(const IkChain& job) : job_(job), links_(job.chain.size() - 1) {}

    std::size_t links() const { return links_; }
    float length(std::size_t i) const { return glm::length(job_.chain[i + 1] - job_.chain[i]); }
    glm::vec3 inputDirection(std::size_t i) const { return glm::normalize(job_.chain[i + 1] - job_.chain[i]); }
    glm::vec3 direction(std::size_t i) const { return job_.rotations[i] * inputDirection(i); }

    glm::vec3 rootDirection() const {
        return glm::dot(job_.rootDirection, job_.rootDirection) > 0.0f ? glm::normalize(job_.rootDirection) : inputDirection(0);
    }
    glm::vec3 inputParentDirection(std::size_t i) const { return i == 0 ? rootDirection() : inputDirection(i - 1); }
    glm::vec3 parentDirection(std::size_t i) const { return i == 0 ? rootDirection() : direction(i - 1); }
    glm::quat parentRotation(std::size_t i) const { return i == 0 ? glm::quat(1.0f, 0.0f, 0.0f, 0.0f) : job_.rotations[i - 1]; }

    JointLimit::Type limitType(std::size_t i) const { return job_.limits.empty() ? JointLimit::Type::Free : job_.limits[i].type; }
    bool free() const {
        for (std::size_t i = 0; i < links_; ++i)
            if (limitType(i) != JointLimit::Type::Free) return false;
        return true;
    }

    float totalLength() const {
        float total = 0.0f;
        for (std::size_t i = 0; i < links_; ++i) total += length(i);
        return total;
    }

    void reset() const {
        std::copy(job_.chain.begin(), job_.chain.end(), job_.output.begin());
        std::fill(job_.rotations.begin(), job_.rotations.end(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    }

    // Joint positions after joint `first` from the rotations.
    void placeFrom(std::size_t first) const {
        for (std::size_t i = first; i < links_; ++i) job_.output[i + 1] = job_.output[i] + length(i) * direction(i);
    }

    // Turns link i and every link after it by q.
    void turnFrom(std::size_t i, const glm::quat& q) const {
        for (std::size_t k = i; k < links_; ++k) job_.rotations[k] = glm::normalize(q * job_.rotations[k]);
    }

    // Every link along the line from the root to the target.
    void stretchTowards(const glm::vec3& target) const {
        const glm::vec3 toTarget = target - job_.chain[0];
        for (std::size_t i = 0; i < links_; ++i) {
            const glm::vec3 wanted = glm::dot(toTarget, toTarget) > 0.0f ? toTarget : inputDirection(i);
            job_.rotations[i] = shortestArc(inputDirection(i), wanted);
        }
        placeFrom(0);
    }

    // Projects link i into its limit (relative to link i - 1 as it is now) by turning it alone;
    // returns the turn, which the caller applies to the links after i if they are to follow.
    glm::quat constrain(std::size_t i) const {
        const glm::quat before = job_.rotations[i];
        switch (limitType(i)) {
        case JointLimit::Type::Free:
            break;
        case JointLimit::Type::Ball: {
            const glm::vec3 link = direction(i);
            job_.rotations[i] = glm::normalize(shortestArc(link, withinCone(parentDirection(i), link, job_.limits[i].cone)) * before);
            break;
        }
        case JointLimit::Type::Hinge: {
            const JointLimit& limit = job_.limits[i];
            const HingeFrame hinge = hingeFrame(limit.axis, inputParentDirection(i), inputDirection(i));
            const glm::quat parentRotationNow = parentRotation(i);
            const glm::vec3 axis = parentRotationNow * hinge.axis;
            const float angle = clampOnCircle(angleAbout(axis, parentDirection(i), direction(i)), limit.minAngle, limit.maxAngle);
            // Exactly a turn about the hinge from the input pose, carried by the parent: no twist.
            job_.rotations[i] = glm::normalize(parentRotationNow * glm::angleAxis(angle - hinge.inputAngle, hinge.axis));
            break;
        }
        }
        return glm::normalize(job_.rotations[i] * glm::inverse(before));
    }

    // FABRIK's backward pass: the direction nearest unit `link` (link i) that the limit of
    // joint i + 1 allows with link i + 1 along unit `next`. The limit seen from the child's
    // side: a cone is symmetric, a hinge's range is reversed; a hinge's axis is taken from
    // link i's rotation before this pass.
    glm::vec3 allowedBefore(std::size_t i, const glm::vec3& link, const glm::vec3& next) const {
        if (i + 1 >= links_) return link;
        switch (limitType(i + 1)) {
        case JointLimit::Type::Free:
            return link;
        case JointLimit::Type::Ball:
            return withinCone(next, link, job_.limits[i + 1].cone);
        case JointLimit::Type::Hinge: {
            const JointLimit& limit = job_.limits[i + 1];
            const glm::vec3 axis = job_.rotations[i] * hingeFrame(limit.axis, inputParentDirection(i + 1), inputDirection(i + 1)).axis;
            const glm::vec3 inPlane = next - glm::dot(next, axis) * axis;
            if (!(glm::dot(inPlane, inPlane) > 1e-12f)) return link;
            const glm::vec3 from = glm::normalize(inPlane);
            const float angle = clampOnCircle(angleAbout(axis, from, link), -limit.maxAngle, -limit.minAngle);
            return glm::angleAxis(angle, axis) * from;
        }
        }
        return link;
    }

    void report(int passes) const {
        if (job_.iterations) *job_.iterations = passes;
        if (job_.reached) *job_.reached = glm::length(job_.output.back() - job_.target) <= job_.tolerance;
    }

    // A free chain and a target beyond its reach: the answer is the straight chain, at once.
    bool stretchedIfOutOfReach() const {
        if (!free() || glm::length(job_.target - job_.chain[0]) < totalLength()) return false;
        stretchTowards(job_.target);
        report(0);
        return true;
    }

    bool done() const { return glm::length(job_.output.back() - job_.target) <= job_.tolerance; }

private:
    const IkChain& job_;
    std::size_t links_;
};

}  // namespace

bool IkChain::validate() const {
    if (chain.size() < 2 || output.size() != chain.size() || rotations.size() != chain.size() - 1) return false;
    if (!limits.empty() && limits.size() != chain.size() - 1) return false;
    if (!allFinite(target) || !allFinite(rootDirection) || !(tolerance >= 0.0f) || maxIterations < 1) return false;
    for (std::size_t i = 0; i < chain.size(); ++i) {
        if (!allFinite(chain[i])) return false;
        if (i > 0 && !(glm::length(chain[i] - chain[i - 1]) > 0.0f)) return false;
    }
    const ChainState state(*this);
    for (std::size_t i = 0; i < limits.size(); ++i) {
        const JointLimit& limit = limits[i];
        switch (limit.type) {
        case JointLimit::Type::Free:
            break;
        case JointLimit::Type::Ball:
            if (!(limit.cone >= 0.0f && limit.cone <= engine::kPi)) return false;
            break;
        case JointLimit::Type::Hinge:
            if (!allFinite(limit.axis) || !(limit.minAngle >= -engine::kPi && limit.minAngle <= limit.maxAngle && limit.maxAngle <= engine::kPi))
                return false;
            if (!hingeFrame(limit.axis, state.inputParentDirection(i), state.inputDirection(i)).valid) return false;
            break;
        default:
            return false;
        }
    }
    return true;
}

bool CcdJob::run() const {
    if (!validate()) return false;
    const ChainState state(*this);
    state.reset();
    if (state.stretchedIfOutOfReach()) return true;
    int passes = 0;
    // At least one pass, so that the limits hold even when the input already reaches.
    do {
        ++passes;
        for (std::size_t j = state.links(); j-- > 0;) {
            const glm::vec3 toEnd = output.back() - output[j], toTarget = target - output[j];
            if (glm::dot(toEnd, toEnd) > 0.0f && glm::dot(toTarget, toTarget) > 0.0f) state.turnFrom(j, shortestArc(toEnd, toTarget));
            const glm::quat correction = state.constrain(j);
            state.turnFrom(j + 1, correction);
            state.placeFrom(j);
        }
    } while (passes < maxIterations && !state.done());
    state.report(passes);
    return true;
}

bool LimitedFabrikJob::run() const {
    if (!validate()) return false;
    const ChainState state(*this);
    state.reset();
    if (state.stretchedIfOutOfReach()) return true;
    const std::size_t n = chain.size();
    int passes = 0;
    do {
        ++passes;
        // Backward: the end on the target, each joint at its link's length from the next, its
        // link kept within what the next joint's limit allows (which speeds convergence; the
        // forward pass is what makes the limits hold).
        output[n - 1] = target;
        for (std::size_t i = n - 1; i-- > 0;) {
            const glm::vec3 forward = output[i + 1] - output[i];
            glm::vec3 link = glm::dot(forward, forward) > 0.0f ? glm::normalize(forward) : state.direction(i);
            if (i + 2 < n) link = state.allowedBefore(i, link, glm::normalize(output[i + 2] - output[i + 1]));
            output[i] = output[i + 1] - state.length(i) * link;
        }
        // Forward: from the fixed root, each link towards where the backward pass put its end,
        // then into its limit relative to the link before it (already final for this pass).
        output[0] = chain[0];
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const glm::vec3 wanted = output[i + 1] - output[i];
            if (glm::dot(wanted, wanted) > 0.0f) rotations[i] = glm::normalize(shortestArc(state.direction(i), wanted) * rotations[i]);
            state.constrain(i);
            output[i + 1] = output[i] + state.length(i) * state.direction(i);
        }
    } while (passes < maxIterations && !state.done());
    state.report(passes);
    return true;
}

}  // namespace character

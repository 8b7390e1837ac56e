#include "foot_planting.h"

#include "animation_jobs.h"

#include <algorithm>
#include <cmath>

namespace character {

namespace {

// The rotation of a matrix whose 3x3 part is a rotation times a uniform (or any positive) scale.
glm::quat rotationOf(const glm::mat4& m) {
    return glm::normalize(glm::quat_cast(glm::mat3(glm::normalize(glm::vec3(m[0])), glm::normalize(glm::vec3(m[1])), glm::normalize(glm::vec3(m[2])))));
}

glm::vec3 positionOf(const glm::mat4& m) { return glm::vec3(m[3]); }

// A leg bends this much short of straight at most, so that the knee's side stays defined.
constexpr float kReachMargin = 1e-4f;

}  // namespace

bool FootPlantingJob::validate() const {
    if (!skeleton || !ground || pose.size() != skeleton->size() || planted.size() != pose.size() || models.size() != pose.size()) return false;
    for (const Leg& leg : legs) {
        if (leg.hip >= skeleton->size() || leg.knee >= skeleton->size() || leg.ankle >= skeleton->size()) return false;
        if (skeleton->parents[leg.knee] != int(leg.hip) || skeleton->parents[leg.ankle] != int(leg.knee)) return false;
    }
    return true;
}

bool FootPlantingJob::run() const {
    if (!validate()) return false;
    std::copy(pose.begin(), pose.end(), planted.begin());
    if (!LocalToModelJob{skeleton, pose, root, models}.run()) return false;

    // Step 2: the body's vertical move, from the animated pose: the ground under the middle of
    // the hips (or, where there is none, the lowest ground under a foot).
    glm::vec3 hips(0.0f);
    bool anyGround = false;
    float lowestUnderFoot = 0.0f;
    for (const Leg& leg : legs) {
        hips += positionOf(models[leg.hip]) / float(legs.size());
        const glm::vec3 ankle = positionOf(models[leg.ankle]);
        if (const std::optional<float> h = ground->heightAt(ankle.x, ankle.z)) {
            lowestUnderFoot = anyGround ? std::min(lowestUnderFoot, *h) : *h;
            anyGround = true;
        }
    }
    if (!anyGround) {
        if (plantedRoot) *plantedRoot = root;
        return true;
    }
    const float lift = ground->heightAt(hips.x, hips.z).value_or(lowestUnderFoot);
    float drop = 0.0f;
    for (const Leg& leg : legs) {
        const glm::vec3 hip = positionOf(models[leg.hip]), knee = positionOf(models[leg.knee]), ankle = positionOf(models[leg.ankle]);
        const std::optional<float> h = ground->heightAt(ankle.x, ankle.z);
        if (!h) continue;
        const float reach = (glm::length(knee - hip) + glm::length(ankle - knee)) * (1.0f - kReachMargin);
        const glm::vec3 target = ankle + glm::vec3(0.0f, *h, 0.0f);
        const float across = glm::length(glm::vec2(target.x - hip.x, target.z - hip.z));
        const float above = hip.y + lift - target.y;  // the hip's height over the target after the lift
        // The most the hip may stand above the target for the leg to reach it.
        const float allowed = across < reach ? std::sqrt(reach * reach - across * across) : 0.0f;
        drop = std::max(drop, above - allowed);
    }
    const glm::mat4 moved = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, lift - drop, 0.0f)) * root;
    if (plantedRoot) *plantedRoot = moved;
    LocalToModelJob{skeleton, planted, moved, models}.run();

    // Step 3: each leg bent onto its target. Legs are separate subtrees, so one leg's new
    // rotations do not move another's joints and one pass of forward kinematics follows.
    for (const Leg& leg : legs) {
        const glm::vec3 hip = positionOf(models[leg.hip]), knee = positionOf(models[leg.knee]), ankle = positionOf(models[leg.ankle]);
        const std::optional<float> h = ground->heightAt(ankle.x, ankle.z);
        if (!h) continue;
        // The animated ankle, before the body moved, raised by the ground under it.
        const glm::vec3 target = ankle + glm::vec3(0.0f, *h - (lift - drop), 0.0f);
        const glm::vec3 line = ankle - hip;
        const float t = glm::dot(line, line) > 0.0f ? glm::dot(knee - hip, line) / glm::dot(line, line) : 0.0f;
        const glm::vec3 pole = knee + (knee - (hip + t * line));
        glm::quat hipTurn, kneeTurn;
        glm::vec3 newKnee, newAnkle;
        if (!TwoBoneIkJob{hip, knee, ankle, target, pole, &hipTurn, &kneeTurn, &newKnee, &newAnkle}.run()) continue;  // a collapsed leg
        const int parent = skeleton->parents[leg.hip];
        const glm::quat parentRotation = rotationOf(parent >= 0 ? models[std::size_t(parent)] : moved);
        const glm::quat hipRotation = rotationOf(models[leg.hip]);
        // Model-space turns into local rotations: the hip's new model rotation is
        // hipTurn * H, the knee's kneeTurn * hipTurn * K.
        JointTransform& hipLocal = planted[leg.hip];
        JointTransform& kneeLocal = planted[leg.knee];
        hipLocal.rotation = glm::normalize(glm::inverse(parentRotation) * hipTurn * parentRotation * hipLocal.rotation);
        kneeLocal.rotation =
            glm::normalize(glm::inverse(hipTurn * hipRotation) * kneeTurn * hipTurn * hipRotation * kneeLocal.rotation);
    }
    LocalToModelJob{skeleton, planted, moved, models}.run();
    return true;
}

}  // namespace character

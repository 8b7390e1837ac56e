#include "retarget.h"

#include "animation_jobs.h"

#include <engine/document.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace character {

namespace {

[[noreturn]] void failAt(const engine::FileLoc& loc, const std::string& message) { throw engine::Error(loc.toString() + ": " + message); }

int findJoint(const Skeleton& skeleton, const std::string& name) {
    const auto found = std::find(skeleton.names.begin(), skeleton.names.end(), name);
    return found == skeleton.names.end() ? -1 : int(found - skeleton.names.begin());
}

std::string jointList(const Skeleton& skeleton) {
    std::string list;
    for (const std::string& name : skeleton.names) list += (list.empty() ? "\"" : ", \"") + name + "\"";
    return list;
}

// The rotation part of a model matrix (its scale divided out).
glm::quat rotationOf(const glm::mat4& model) {
    const glm::mat3 m(model);
    return glm::normalize(glm::quat_cast(glm::mat3(glm::normalize(m[0]), glm::normalize(m[1]), glm::normalize(m[2]))));
}

// The shortest rotation taking unit vector a onto unit vector b.
glm::quat arc(const glm::vec3& a, const glm::vec3& b) {
    const float d = glm::dot(a, b);
    if (d < -0.999999f) {
        // Opposite: half a turn about any axis perpendicular to a.
        const glm::vec3 axis = glm::normalize(std::abs(a.x) < 0.9f ? glm::cross(a, glm::vec3(1, 0, 0)) : glm::cross(a, glm::vec3(0, 1, 0)));
        return glm::quat(0.0f, axis.x, axis.y, axis.z);
    }
    const glm::vec3 c = glm::cross(a, b);
    return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

// The rotation taking from[0] onto to[0] exactly (all unit vectors), then turning about to[0]
// by the angle that best fits the other pairs (least squares over their components across
// to[0], in closed form): symmetric children such as two hips or two shoulders share the error
// of a pelvis or chest shaped differently.
glm::quat alignDirections(const std::vector<glm::vec3>& from, const std::vector<glm::vec3>& to) {
    const glm::quat first = arc(from[0], to[0]);
    const glm::vec3 axis = to[0];
    float sine = 0.0f, cosine = 0.0f;
    for (std::size_t i = 1; i < from.size(); ++i) {
        const glm::vec3 w = first * from[i];
        const glm::vec3 wAcross = w - glm::dot(w, axis) * axis, vAcross = to[i] - glm::dot(to[i], axis) * axis;
        sine += glm::dot(axis, glm::cross(wAcross, vAcross));
        cosine += glm::dot(wAcross, vAcross);
    }
    if (std::abs(sine) + std::abs(cosine) < 1e-12f) return first;
    return glm::normalize(glm::angleAxis(std::atan2(sine, cosine), axis) * first);
}

std::vector<glm::mat4> restModels(const Skeleton& skeleton) {
    std::vector<glm::mat4> models(skeleton.size());
    if (!LocalToModelJob{&skeleton, skeleton.rest, glm::mat4(1.0f), models}.run()) throw engine::Error("the skeleton's parents do not come first");
    return models;
}

glm::vec3 positionOf(const glm::mat4& model) { return glm::vec3(model[3]); }

// Length of the joint chain from `ancestor` down to `joint` (0 if it is not below it).
float chainLength(const Skeleton& skeleton, const std::vector<glm::mat4>& models, int ancestor, int joint) {
    float length = 0.0f;
    for (int j = joint; j != ancestor; j = skeleton.parents[std::size_t(j)]) {
        const int parent = skeleton.parents[std::size_t(j)];
        if (parent < 0) return 0.0f;
        length += glm::length(positionOf(models[std::size_t(j)]) - positionOf(models[std::size_t(parent)]));
    }
    return length;
}

}  // namespace

JointMap readJointMap(const std::filesystem::path& file) {
    engine::Value document;
    try {
        document = engine::parseJsonFile(file);
    } catch (const engine::SceneError& e) {
        throw engine::Error(e.what());
    }
    if (!document.isObject()) failAt(document.loc(), "a joint map is an object {\"joints\": {capture joint: character joint, ...}}");
    const engine::Value* joints = nullptr;
    for (std::size_t m = 0; m < document.members().size(); ++m) {
        const auto& [key, value] = document.members()[m];
        if (key == "joints") joints = &value;
        else if (key == "description") {
            if (!value.isString()) failAt(value.loc(), "\"description\" must be a string");
        } else {
            failAt(document.keyLoc(m), "unknown key \"" + key + "\" (a joint map has \"joints\" and \"description\")");
        }
    }
    if (!joints || !joints->isObject()) failAt(joints ? joints->loc() : document.loc(), "expected \"joints\": an object of capture joint: character joint");
    JointMap map;
    std::set<std::string> targets;
    for (std::size_t m = 0; m < joints->members().size(); ++m) {
        const auto& [source, target] = joints->members()[m];
        if (!target.isString()) failAt(target.loc(), "joint \"" + source + "\": expected the name of a character joint, got " + target.describe());
        if (!targets.insert(target.asString()).second) failAt(target.loc(), "character joint \"" + target.asString() + "\" is mapped twice");
        map.entries.push_back({source, target.asString(), joints->keyLoc(m)});
    }
    if (map.entries.empty()) failAt(joints->loc(), "the map maps no joints");
    return map;
}

std::vector<JointPair> resolveJointMap(const JointMap& map, const Skeleton& source, const std::string& sourceFile, const Skeleton& target,
                                       const std::string& targetFile) {
    std::vector<JointPair> pairs;
    bool hasRoot = false;
    for (const JointMap::Entry& entry : map.entries) {
        const JointPair pair{findJoint(source, entry.source), findJoint(target, entry.target)};
        if (pair.source < 0) failAt(entry.loc, "\"" + entry.source + "\" is not a joint of " + sourceFile + "; its joints: " + jointList(source));
        if (pair.target < 0) failAt(entry.loc, "\"" + entry.target + "\" is not a joint of " + targetFile + "; its joints: " + jointList(target));
        hasRoot = hasRoot || source.parents[std::size_t(pair.source)] < 0;
        pairs.push_back(pair);
    }
    if (!hasRoot) {
        const auto root = std::find(source.parents.begin(), source.parents.end(), -1);
        failAt(map.entries.front().loc, "the map must map the capture's root joint \"" + source.names[std::size_t(root - source.parents.begin())] + "\"");
    }
    return pairs;
}

Retargeting alignRestPoses(const Skeleton& source, const Skeleton& target, std::vector<JointPair> pairs) {
    Retargeting result;
    std::sort(pairs.begin(), pairs.end(), [](const JointPair& a, const JointPair& b) { return a.target < b.target; });
    result.pairs = std::move(pairs);
    const std::size_t n = result.pairs.size();
    const std::vector<glm::mat4> sourceRest = restModels(source), targetBind = restModels(target);

    // The pair of each character joint, and each pair's nearest mapped ancestor.
    std::vector<int> pairOfJoint(target.size(), -1);
    for (std::size_t p = 0; p < n; ++p) pairOfJoint[std::size_t(result.pairs[p].target)] = int(p);
    std::vector<int> mappedParent(n, -1);
    for (std::size_t p = 0; p < n; ++p) {
        for (int j = target.parents[std::size_t(result.pairs[p].target)]; j >= 0; j = target.parents[std::size_t(j)])
            if (pairOfJoint[std::size_t(j)] >= 0) {
                mappedParent[p] = pairOfJoint[std::size_t(j)];
                break;
            }
        if (source.parents[std::size_t(result.pairs[p].source)] < 0) result.rootPair = int(p);
    }
    if (result.rootPair < 0) throw engine::Error("the capture's root joint is not mapped");
    if (mappedParent[std::size_t(result.rootPair)] >= 0)
        throw engine::Error("the capture's root joint is mapped onto \"" + target.names[std::size_t(result.pairs[std::size_t(result.rootPair)].target)] +
                            "\", below another mapped joint (\"" +
                            target.names[std::size_t(result.pairs[std::size_t(mappedParent[std::size_t(result.rootPair)])].target)] + "\")");

    // Alignments, parents first (pairs are in character joint order).
    result.align.assign(n, {});
    for (std::size_t p = 0; p < n; ++p) {
        const JointPair& pair = result.pairs[p];
        Retargeting::Alignment& alignment = result.align[p];
        std::vector<int> children;
        std::vector<glm::vec3> from, to;  // unit bone directions: character bind, capture rest
        for (std::size_t c = 0; c < n; ++c) {
            if (mappedParent[c] != int(p)) continue;
            const glm::vec3 u = positionOf(targetBind[std::size_t(result.pairs[c].target)]) - positionOf(targetBind[std::size_t(pair.target)]);
            const glm::vec3 v = positionOf(sourceRest[std::size_t(result.pairs[c].source)]) - positionOf(sourceRest[std::size_t(pair.source)]);
            if (glm::length(u) < 1e-6f || glm::length(v) < 1e-6f) continue;  // no direction to match
            children.push_back(int(c));
            from.push_back(glm::normalize(u));
            to.push_back(glm::normalize(v));
        }
        alignment.carrier = pair.source;
        alignment.children = children;
        if (!children.empty()) {
            // The bones leave from where the first child's capture joint hangs.
            alignment.carrier = source.parents[std::size_t(result.pairs[std::size_t(children[0])].source)];
            alignment.rotation = alignDirections(from, to);
        } else if (mappedParent[p] >= 0) {
            alignment.rotation = result.align[std::size_t(mappedParent[p])].rotation;
        }
    }

    // Leg lengths: the chains from the root pair down to the mapped joint lowest in the capture's rest pose.
    const JointPair& root = result.pairs[std::size_t(result.rootPair)];
    std::size_t lowest = std::size_t(result.rootPair);
    for (std::size_t p = 0; p < n; ++p)
        if (sourceRest[std::size_t(result.pairs[p].source)][3].y < sourceRest[std::size_t(result.pairs[lowest].source)][3].y) lowest = p;
    const float sourceLeg = chainLength(source, sourceRest, root.source, result.pairs[lowest].source);
    const float targetLeg = chainLength(target, targetBind, root.target, result.pairs[lowest].target);
    if (sourceLeg > 0.0f && targetLeg > 0.0f) result.legScale = targetLeg / sourceLeg;

    // Both rest poses stood on the ground: the root moved so that the pose's lowest joint is at y = 0.
    auto groundedRoot = [](const std::vector<glm::mat4>& models, int rootJoint) {
        float ground = std::numeric_limits<float>::infinity();
        for (const glm::mat4& model : models) ground = std::min(ground, model[3].y);
        return positionOf(models[std::size_t(rootJoint)]) - glm::vec3(0.0f, ground, 0.0f);
    };
    result.sourceGroundedRoot = groundedRoot(sourceRest, root.source);
    result.targetGroundedRoot = groundedRoot(targetBind, root.target);
    return result;
}

Clip retargetClip(const Retargeting& retargeting, const Skeleton& source, const Clip& capture, const Skeleton& target, const std::string& name) {
    const std::size_t n = retargeting.pairs.size();
    const std::vector<glm::mat4> sourceRest = restModels(source), targetBind = restModels(target);
    std::vector<glm::quat> sourceRestRotation(source.size()), bindRotation(target.size());
    for (std::size_t j = 0; j < source.size(); ++j) sourceRestRotation[j] = rotationOf(sourceRest[j]);
    for (std::size_t j = 0; j < target.size(); ++j) bindRotation[j] = rotationOf(targetBind[j]);
    std::vector<int> pairOfJoint(target.size(), -1);
    for (std::size_t p = 0; p < n; ++p) pairOfJoint[std::size_t(retargeting.pairs[p].target)] = int(p);
    const JointPair& root = retargeting.pairs[std::size_t(retargeting.rootPair)];
    const int rootParent = target.parents[std::size_t(root.target)];
    // The root's parent is not animated (no mapped joint is above the root pair's).
    const glm::mat4 rootParentModel = rootParent >= 0 ? targetBind[std::size_t(rootParent)] : glm::mat4(1.0f);

    // The key times: every distinct time of the capture's keys.
    std::vector<float> times(capture.times);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());

    Clip clip;
    clip.name = name;
    clip.start = times.empty() ? 0.0f : times.front();
    clip.end = times.empty() ? 0.0f : times.back();
    clip.times = times;
    const auto keys = std::uint32_t(times.size());
    // Values: the root's translations, then each pair's rotations, key after key.
    clip.values.resize(std::size_t(keys) * (n + 1));
    clip.channels.push_back({std::uint32_t(root.target), ChannelTarget::Translation, Interpolation::Linear, 0, keys, 0});
    for (std::size_t p = 0; p < n; ++p)
        clip.channels.push_back({std::uint32_t(retargeting.pairs[p].target), ChannelTarget::Rotation, Interpolation::Linear, 0, keys,
                                 std::uint32_t((p + 1) * keys)});

    std::vector<JointTransform> pose(source.size());
    std::vector<glm::mat4> sourceModels(source.size());
    std::vector<glm::quat> modelRotation(target.size());
    std::vector<glm::vec3> scratchFrom, scratchTo;
    for (std::size_t k = 0; k < times.size(); ++k) {
        SamplingJob{&capture, times[k], source.rest, pose}.run();
        LocalToModelJob{&source, pose, glm::mat4(1.0f), sourceModels}.run();
        for (std::size_t j = 0; j < target.size(); ++j) {
            const int parent = target.parents[j];
            const glm::quat parentRotation = parent >= 0 ? modelRotation[std::size_t(parent)] : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
            const int p = pairOfJoint[j];
            if (p < 0) {
                modelRotation[j] = glm::normalize(parentRotation * target.rest[j].rotation);
                continue;
            }
            const Retargeting::Alignment& alignment = retargeting.align[std::size_t(p)];
            const auto q = std::size_t(alignment.carrier);
            const glm::quat delta = rotationOf(sourceModels[q]) * glm::inverse(sourceRestRotation[q]);
            glm::quat rotation = glm::normalize(delta * alignment.rotation * bindRotation[j]);
            // The bones as that rotation points them, turned onto the capture's at this key.
            if (!alignment.children.empty()) {
                const glm::quat bindToNow = rotation * glm::inverse(bindRotation[j]);
                const auto from = std::size_t(retargeting.pairs[std::size_t(p)].source);
                std::vector<glm::vec3>& posed = scratchFrom, &captured = scratchTo;
                posed.clear();
                captured.clear();
                for (const int child : alignment.children) {
                    const JointPair& c = retargeting.pairs[std::size_t(child)];
                    const glm::vec3 v = positionOf(sourceModels[std::size_t(c.source)]) - positionOf(sourceModels[from]);
                    if (glm::length(v) < 1e-6f) continue;
                    posed.push_back(glm::normalize(bindToNow * (positionOf(targetBind[std::size_t(c.target)]) - positionOf(targetBind[j]))));
                    captured.push_back(glm::normalize(v));
                }
                if (!posed.empty()) rotation = glm::normalize(alignDirections(posed, captured) * rotation);
            }
            modelRotation[j] = rotation;
            glm::quat local = glm::normalize(glm::inverse(parentRotation) * modelRotation[j]);
            clip.values[(std::size_t(p) + 1) * keys + k] = {local.x, local.y, local.z, local.w};
        }
        const glm::vec3 position =
            retargeting.targetGroundedRoot + retargeting.legScale * (positionOf(sourceModels[std::size_t(root.source)]) - retargeting.sourceGroundedRoot);
        clip.values[k] = glm::vec4(glm::vec3(glm::inverse(rootParentModel) * glm::vec4(position, 1.0f)), 0.0f);
    }
    // Neighbouring keys on the same hemisphere, so that interpolation takes the short way.
    for (std::size_t p = 0; p < n; ++p)
        for (std::size_t k = 1; k < times.size(); ++k) {
            glm::vec4& q = clip.values[(p + 1) * keys + k];
            if (glm::dot(q, clip.values[(p + 1) * keys + k - 1]) < 0.0f) q = -q;
        }
    return clip;
}

}  // namespace character

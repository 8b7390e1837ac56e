// Retargeting CMU captures (both naming conventions, with the provided joint maps) onto
// RiggedFigure: the property retargeting promises, checked by forward kinematics of both
// skeletons (each mapped bone points in model space the way the capture's bone points), the
// rest pose mapping onto the bind pose, the root's path scaled, and the map's errors.

#include "character_test_support.h"

#include <animation_jobs.h>
#include <bvh_import.h>
#include <gltf_import.h>
#include <retarget.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

std::filesystem::path jointMap(const std::string& name) { return std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/characters/joint-maps" / name; }

std::vector<glm::mat4> modelsAt(const character::Skeleton& skeleton, const character::Clip& clip, float time) {
    std::vector<character::JointTransform> locals(skeleton.size());
    std::vector<glm::mat4> models(skeleton.size());
    EXPECT_TRUE((character::SamplingJob{&clip, time, skeleton.rest, locals}.run()));
    EXPECT_TRUE((character::LocalToModelJob{&skeleton, locals, glm::mat4(1.0f), models}.run()));
    return models;
}

glm::vec3 positionOf(const glm::mat4& m) { return glm::vec3(m[3]); }

double angleDegrees(glm::vec3 a, glm::vec3 b) {
    const double c = glm::dot(glm::normalize(glm::dvec3(a)), glm::normalize(glm::dvec3(b)));
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

struct Retargeted {
    character::CharacterAsset figure, capture;
    character::Retargeting retargeting;
    character::Clip clip;
};

Retargeted retarget(const std::string& bvh, const std::string& map) {
    Retargeted r;
    r.figure = character::importGltf(character_test::dataFile("RiggedFigure/RiggedFigure.glb"));
    r.capture = character::importBvh(character_test::dataFile(bvh));
    auto pairs = character::resolveJointMap(character::readJointMap(jointMap(map)), r.capture.skeleton, bvh, r.figure.skeleton, "RiggedFigure.glb");
    r.retargeting = character::alignRestPoses(r.capture.skeleton, r.figure.skeleton, std::move(pairs));
    r.clip = character::retargetClip(r.retargeting, r.capture.skeleton, r.capture.clips.front(), r.figure.skeleton, "retargeted");
    return r;
}

// For each mapped joint, the bones to its nearest mapped descendants on the figure, in figure
// joint order: (pair, child pair).
std::vector<std::pair<std::size_t, std::size_t>> mappedBones(const Retargeted& r) {
    const auto& pairs = r.retargeting.pairs;
    const auto& parents = r.figure.skeleton.parents;
    std::vector<std::pair<std::size_t, std::size_t>> bones;
    for (std::size_t c = 0; c < pairs.size(); ++c)
        for (int j = parents[std::size_t(pairs[c].target)]; j >= 0; j = parents[std::size_t(j)]) {
            const auto found = std::find_if(pairs.begin(), pairs.end(), [j](const character::JointPair& p) { return p.target == j; });
            if (found == pairs.end()) continue;
            bones.push_back({std::size_t(found - pairs.begin()), c});
            break;
        }
    std::sort(bones.begin(), bones.end());
    return bones;
}

}  // namespace

TEST(Retargeting, MappedBonesPointTheWayTheCapturesBonesPoint) {
    for (const auto& [bvh, map] : {std::pair<std::string, std::string>{"bvh/131_01_first12.bvh", "cmu-131.json"},
                                   std::pair<std::string, std::string>{"bvh/01_01_first12.bvh", "cmu-01.json"}}) {
        const Retargeted r = retarget(bvh, map);
        ASSERT_EQ(r.retargeting.pairs.size(), 19u) << map;
        const auto bones = mappedBones(r);
        ASSERT_EQ(bones.size(), 18u) << map;
        for (const float time : {0.0f, 5.0f / 120.0f, 11.0f / 120.0f, 0.03f}) {
            const std::vector<glm::mat4> figure = modelsAt(r.figure.skeleton, r.clip, time);
            const std::vector<glm::mat4> capture = modelsAt(r.capture.skeleton, r.capture.clips.front(), time);
            for (const auto& [parent, child] : bones) {
                const auto& p = r.retargeting.pairs[parent];
                const auto& c = r.retargeting.pairs[child];
                const glm::vec3 figureBone = positionOf(figure[std::size_t(c.target)]) - positionOf(figure[std::size_t(p.target)]);
                const glm::vec3 captureBone = positionOf(capture[std::size_t(c.source)]) - positionOf(capture[std::size_t(p.source)]);
                ASSERT_GT(glm::length(captureBone), 1e-6f) << map << ": a mapped bone of no length";
                const double angle = angleDegrees(figureBone, captureBone);
                // The first bone of each joint is matched exactly; its other bones (to the hips
                // from the pelvis, to the shoulders from the chest) as nearly as the two
                // skeletons' proportions allow: CMU's hip joints sit forward of the pelvis.
                const auto& children = r.retargeting.align[parent].children;
                const bool first = !children.empty() && children.front() == int(child);
                EXPECT_LT(angle, first ? 0.05 : 30.0) << map << " t=" << time << " bone " << r.figure.skeleton.names[std::size_t(p.target)] << " -> "
                                                      << r.figure.skeleton.names[std::size_t(c.target)] << (first ? " (first)" : "");
            }
        }
        // The root follows the capture's root, by the leg-length ratio.
        EXPECT_GT(r.retargeting.legScale, 0.3f) << map;
        EXPECT_LT(r.retargeting.legScale, 0.9f) << map;
        const auto& root = r.retargeting.pairs[std::size_t(r.retargeting.rootPair)];
        const std::vector<glm::mat4> figure0 = modelsAt(r.figure.skeleton, r.clip, 0.0f), figure1 = modelsAt(r.figure.skeleton, r.clip, 0.09f);
        const std::vector<glm::mat4> capture0 = modelsAt(r.capture.skeleton, r.capture.clips.front(), 0.0f),
                                     capture1 = modelsAt(r.capture.skeleton, r.capture.clips.front(), 0.09f);
        const glm::vec3 moved = positionOf(figure1[std::size_t(root.target)]) - positionOf(figure0[std::size_t(root.target)]);
        const glm::vec3 captured = positionOf(capture1[std::size_t(root.source)]) - positionOf(capture0[std::size_t(root.source)]);
        ASSERT_GT(glm::length(captured), 1e-3f) << map;
        for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(moved[axis], r.retargeting.legScale * captured[axis], 1e-5f) << map;
    }
}

// A capture of the figure's own skeleton (its rest pose the figure's bind pose) through the
// identity map: a frame in the capture's rest pose leaves the bind pose, and any other frame
// is reproduced joint for joint (nothing to align, legs of equal length).
TEST(Retargeting, ACaptureInItsOwnRestPoseLeavesTheBindPose) {
    const character::CharacterAsset figure = character::importGltf(character_test::dataFile("RiggedFigure/RiggedFigure.glb"));
    const character::Skeleton& skeleton = figure.skeleton;
    character::Clip capture;
    capture.name = "own";
    capture.end = 1.0f;
    capture.times = {0.0f, 1.0f};
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        const character::JointTransform& rest = skeleton.rest[j];
        capture.channels.push_back({std::uint32_t(j), character::ChannelTarget::Rotation, character::Interpolation::Linear, 0, 2,
                                    std::uint32_t(capture.values.size())});
        // Key 1: every joint turned by its own angle about its own axis.
        const glm::quat turned = glm::normalize(glm::angleAxis(0.1f + 0.03f * float(j), glm::normalize(glm::vec3(1.0f, float(j % 3), 0.5f))) * rest.rotation);
        capture.values.push_back({rest.rotation.x, rest.rotation.y, rest.rotation.z, rest.rotation.w});
        capture.values.push_back({turned.x, turned.y, turned.z, turned.w});
    }
    capture.channels.push_back({0, character::ChannelTarget::Translation, character::Interpolation::Linear, 0, 2, std::uint32_t(capture.values.size())});
    capture.values.push_back(glm::vec4(skeleton.rest[0].translation, 0.0f));
    capture.values.push_back(glm::vec4(skeleton.rest[0].translation + glm::vec3(0.3f, 0.05f, -0.2f), 0.0f));

    character::JointMap map;
    for (const std::string& name : skeleton.names) map.entries.push_back({name, name, {}});
    auto pairs = character::resolveJointMap(map, skeleton, "own.bvh", skeleton, "RiggedFigure.glb");
    const character::Retargeting retargeting = character::alignRestPoses(skeleton, skeleton, std::move(pairs));
    EXPECT_NEAR(retargeting.legScale, 1.0f, 1e-6f);
    const character::Clip clip = character::retargetClip(retargeting, skeleton, capture, skeleton, "retargeted");

    std::vector<character::JointTransform> locals(skeleton.size());
    ASSERT_TRUE((character::SamplingJob{&clip, 0.0f, skeleton.rest, locals}.run()));
    for (std::size_t j = 0; j < locals.size(); ++j) {
        EXPECT_NEAR(std::abs(glm::dot(locals[j].rotation, skeleton.rest[j].rotation)), 1.0f, 1e-6f) << skeleton.names[j];
        for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(locals[j].translation[axis], skeleton.rest[j].translation[axis], 1e-5f) << skeleton.names[j];
    }
    const std::vector<glm::mat4> retargeted = modelsAt(skeleton, clip, 1.0f), captured = modelsAt(skeleton, capture, 1.0f);
    double largest = 0.0;
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(retargeted[j][3][axis], captured[j][3][axis], 1e-4f) << skeleton.names[j];
        largest = std::max(largest, double(glm::length(positionOf(captured[j]) - positionOf(modelsAt(skeleton, capture, 0.0f)[j]))));
    }
    EXPECT_GT(largest, 0.1) << "key 1 is not the rest pose";
}

TEST(Retargeting, TheGeometryPlaysTheRetargetedCapture) {
    const auto geometry = character_test::createCharacter(
        R"({"type": "character", "file": "RiggedFigure/RiggedFigure.glb", "motion": "bvh/131_01_first12.bvh", "joint_map": ")" +
        jointMap("cmu-131.json").string() + "\"}");
    const auto a = geometry->evaluate(0.0)->triangles()->positions, b = geometry->evaluate(0.08)->triangles()->positions;
    ASSERT_EQ(a.size(), b.size());
    double moved = 0.0;
    for (std::size_t v = 0; v < a.size(); ++v) moved = std::max(moved, double(glm::length(a[v] - b[v])));
    EXPECT_GT(moved, 1e-3) << "the capture moves the figure";
}

TEST(Retargeting, MapErrorsAreAtTheKeyNamingTheMapFileAndTheJoint) {
    struct Case {
        std::string motion, map;
        std::vector<std::string> parts;
    };
    const std::string figure = R"({"type": "character", "file": "RiggedFigure/RiggedFigure.glb", )";
    for (const Case& c : {Case{"bvh/131_01_first12.bvh", "joint-maps/unknown_capture_joint.json",
                               {"joint_map", "unknown_capture_joint.json:4:5", "\"LeftHipp\" is not a joint of 131_01_first12.bvh", "LeftHip"}},
                          Case{"bvh/131_01_first12.bvh", "joint-maps/unknown_character_joint.json",
                               {"joint_map", "unknown_character_joint.json:4:5", "\"leg_joint_L_9\" is not a joint of RiggedFigure.glb", "leg_joint_L_1"}},
                          Case{"bvh/131_01_first12.bvh", "joint-maps/without_root.json", {"joint_map", "without_root.json:3:5", "root joint \"Hips\""}},
                          Case{"bvh/131_01_first12.bvh", "joint-maps/mapped_twice.json", {"joint_map", "mapped_twice.json:5:17", "mapped twice"}},
                          Case{"bvh/01_01_first12.bvh", jointMap("cmu-131.json").string(), {"joint_map", "cmu-131.json", "\"LeftHip\" is not a joint of 01_01_first12.bvh"}},
                          Case{"bvh/no_such.bvh", "joint-maps/mapped_twice.json", {"motion", "no_such.bvh"}}}) {
        std::string message;
        try {
            character_test::createCharacter(figure + R"("motion": ")" + c.motion + R"(", "joint_map": ")" + c.map + "\"}");
        } catch (const engine::Error& e) {
            message = e.what();
        }
        ASSERT_FALSE(message.empty()) << c.map;
        EXPECT_NE(message.find("test.json:1:"), std::string::npos) << message;
        for (const std::string& part : c.parts) EXPECT_NE(message.find(part), std::string::npos) << "\"" << part << "\" in: " << message;
    }
    std::string message;
    try {
        character_test::createCharacter(R"({"type": "character", "file": "bvh/131_01_first12.bvh", "motion": "bvh/131_01_first12.bvh", "joint_map": ")" +
                                        jointMap("cmu-131.json").string() + "\"}");
    } catch (const engine::Error& e) {
        message = e.what();
    }
    EXPECT_NE(message.find("motion"), std::string::npos) << message;
}

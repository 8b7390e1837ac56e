// Layers (plugins/character: BlendingJob's joint weights and additive layers,
// AdditiveDifferenceJob, jointMask, and the character geometry's "layers" and "skinning"
// keys): a masked layer changes only its joints, an additive layer of weight 0 is the
// identity and of weight 1 on the reference pose gives back the clip.

#include "character_test_support.h"

#include <animation_jobs.h>
#include <gltf_import.h>

#include <gtest/gtest.h>

#include <random>

using namespace character;

namespace {

// Joints 0 -> 1 -> 2 and 0 -> 3: a root with a two-joint limb and a one-joint limb.
Skeleton fourJoints() {
    Skeleton skeleton;
    skeleton.names = {"root", "upper", "lower", "other"};
    skeleton.parents = {-1, 0, 1, 0};
    skeleton.rest.assign(4, JointTransform{});
    return skeleton;
}

std::vector<JointTransform> randomPose(std::mt19937& rng, std::size_t joints) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), scale(0.5f, 2.0f);
    std::vector<JointTransform> pose(joints);
    for (JointTransform& joint : pose)
        joint = {glm::vec3(unit(rng), unit(rng), unit(rng)), glm::normalize(glm::quat(unit(rng), unit(rng), unit(rng), unit(rng))),
                 glm::vec3(scale(rng), scale(rng), scale(rng))};
    return pose;
}

void expectPoseNear(const JointTransform& a, const JointTransform& b, float tolerance) {
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a.translation[c], b.translation[c], tolerance);
        EXPECT_NEAR(a.scale[c], b.scale[c], tolerance);
    }
    // q and -q are one rotation.
    const float sign = glm::dot(a.rotation, b.rotation) < 0.0f ? -1.0f : 1.0f;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a.rotation[c], sign * b.rotation[c], tolerance);
}

std::string foxJson(const std::string& extra) { return R"({"type": "character", "file": "Fox/Fox.glb")" + extra + "}"; }

std::vector<glm::vec3> foxPositionsAt(const std::string& extra, double time) {
    return character_test::createCharacter(foxJson(extra))->evaluate(time)->triangles()->positions;
}

std::string foxCreationError(const std::string& extra) {
    try {
        character_test::createCharacter(foxJson(extra));
    } catch (const engine::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(BlendingJob, AMaskedLayerChangesOnlyItsJoints) {
    const Skeleton skeleton = fourJoints();
    std::vector<float> mask(4);
    const std::uint32_t upper[] = {1};
    ASSERT_TRUE(jointMask(skeleton, upper, mask));
    EXPECT_EQ(mask, (std::vector<float>{0, 1, 1, 0}));  // the joint and its descendant
    std::mt19937 rng(2);
    const std::vector<JointTransform> base = randomPose(rng, 4), layer = randomPose(rng, 4);
    for (float weight : {1.0f, 0.5f}) {
        // The base's share is 1 - weight on the mask's joints, 1 elsewhere.
        std::vector<float> complement(4);
        for (std::size_t j = 0; j < 4; ++j) complement[j] = 1.0f - weight * mask[j];
        const BlendLayer layers[] = {{base, 1.0f, complement}, {layer, weight, mask}};
        std::vector<JointTransform> out(4);
        ASSERT_TRUE((BlendingJob{layers, skeleton.rest, out}.run()));
        EXPECT_EQ(out[0], base[0]);
        EXPECT_EQ(out[3], base[3]);
        for (std::size_t j : {1, 2}) {
            if (weight == 1.0f) EXPECT_EQ(out[j], layer[j]);
            else EXPECT_NEAR(glm::length(out[j].translation - 0.5f * (base[j].translation + layer[j].translation)), 0.0f, 1e-6f);
        }
    }
    const std::uint32_t past[] = {4};
    EXPECT_FALSE(jointMask(skeleton, past, mask));
}

TEST(BlendingJob, AdditiveLayersOfWeightZeroAreTheIdentityAndOfWeightOneOnTheReferenceGiveTheClip) {
    const Skeleton skeleton = fourJoints();
    std::mt19937 rng(4);
    const std::vector<JointTransform> reference = randomPose(rng, 4), clip = randomPose(rng, 4), other = randomPose(rng, 4);
    std::vector<JointTransform> difference(4), out(4);
    ASSERT_TRUE((AdditiveDifferenceJob{clip, reference, difference}.run()));
    const BlendLayer onReference[] = {{reference, 1.0f}}, onOther[] = {{other, 1.0f}};
    const BlendLayer full[] = {{difference, 1.0f}}, none[] = {{difference, 0.0f}};
    ASSERT_TRUE((BlendingJob{onReference, skeleton.rest, out, full}.run()));
    for (std::size_t j = 0; j < 4; ++j) expectPoseNear(out[j], clip[j], 1e-6f);
    ASSERT_TRUE((BlendingJob{onOther, skeleton.rest, out, none}.run()));
    EXPECT_EQ(out, other);
    // Half the weight: half the translation offset, and a rotation of half the angle.
    const BlendLayer half[] = {{difference, 0.5f}};
    ASSERT_TRUE((BlendingJob{onOther, skeleton.rest, out, half}.run()));
    for (std::size_t j = 0; j < 4; ++j) {
        EXPECT_NEAR(glm::length(out[j].translation - (other[j].translation + 0.5f * difference[j].translation)), 0.0f, 1e-6f);
        const float angle = glm::angle(glm::conjugate(other[j].rotation) * out[j].rotation);
        const float full = glm::angle(difference[j].rotation.w < 0.0f ? -difference[j].rotation : difference[j].rotation);
        EXPECT_LT(std::min(angle, engine::kTwoPi - angle), full) << "joint " << j;
    }
    // A mask limits the additive layer too.
    const std::vector<float> onlyRoot{1, 0, 0, 0};
    const BlendLayer masked[] = {{difference, 1.0f, onlyRoot}};
    ASSERT_TRUE((BlendingJob{onOther, skeleton.rest, out, masked}.run()));
    EXPECT_NE(out[0], other[0]);
    EXPECT_EQ(out[1], other[1]);
}

TEST(BlendingJob, RefusesBadJointWeightsAndAdditiveLayers) {
    const Skeleton skeleton = fourJoints();
    std::vector<JointTransform> pose(4), out(4);
    out[0].translation = glm::vec3(7.0f);
    const std::vector<float> short_{1, 1}, negative{1, -1, 1, 1}, nan{1, std::nanf(""), 1, 1};
    for (const std::vector<float>* weights : {&short_, &negative, &nan}) {
        const BlendLayer layers[] = {{pose, 1.0f, *weights}};
        EXPECT_FALSE((BlendingJob{layers, skeleton.rest, out}.run()));
        const BlendLayer base[] = {{pose, 1.0f}};
        EXPECT_FALSE((BlendingJob{base, skeleton.rest, out, layers}.run()));
    }
    const BlendLayer base[] = {{pose, 1.0f}}, shortAdditive[] = {{std::span<const JointTransform>(pose).first(3), 1.0f}};
    EXPECT_FALSE((BlendingJob{base, skeleton.rest, out, shortAdditive}.run()));
    EXPECT_EQ(out[0].translation, glm::vec3(7.0f));
    std::vector<JointTransform> flat(4);
    flat[2].scale = glm::vec3(1.0f, 0.0f, 1.0f);
    EXPECT_FALSE((AdditiveDifferenceJob{pose, flat, out}.run()));
}

TEST(CharacterGeometry, LayersBlendOnTheirMaskedJointsAndAddDifferences) {
    const CharacterAsset fox = importGltf(character_test::dataFile("Fox/Fox.glb"));
    // The joints of the tail's subtree, from the skeleton's parents.
    std::vector<bool> tail(fox.skeleton.size());
    for (std::size_t j = 0; j < fox.skeleton.size(); ++j) {
        const int parent = fox.skeleton.parents[j];
        tail[j] = fox.skeleton.names[j] == "b_Tail01_012" || (parent >= 0 && tail[std::size_t(parent)]);
    }
    const std::string walk = R"(, "animation": "Walk")";
    const std::string tailRun = R"(, "layers": [{"animation": "Run", "mask": ["b_Tail01_012"]}])";
    for (double t : {0.3, 0.8}) {
        const auto plain = foxPositionsAt(walk, t), layered = foxPositionsAt(walk + tailRun, t);
        ASSERT_EQ(plain.size(), layered.size());
        // Vertices that no tail joint moves are where Walk puts them; some tail vertices are not.
        std::size_t offset = 0, moved = 0;
        for (const SkinnedMesh& mesh : fox.meshes) {
            for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
                bool onTail = false;
                for (int i = 0; i < 4; ++i) onTail = onTail || (mesh.weights[v][i] > 0.0f && tail[mesh.palette[mesh.joints[v][i]]]);
                if (!onTail) EXPECT_EQ(layered[offset + v], plain[offset + v]) << "vertex " << offset + v;
                else moved += layered[offset + v] != plain[offset + v];
            }
            offset += mesh.positions.size();
        }
        EXPECT_GT(moved, 10u);
        // A full-weight unmasked blend layer is its clip; additive weight 0 changes nothing.
        EXPECT_EQ(foxPositionsAt(walk + R"(, "layers": [{"animation": "Run"}])", t), foxPositionsAt(R"(, "animation": "Run")", t));
        EXPECT_EQ(foxPositionsAt(walk + R"(, "layers": [{"animation": "Survey", "mode": "additive", "weight": 0}])", t), plain);
        EXPECT_NE(foxPositionsAt(walk + R"(, "layers": [{"animation": "Survey", "mode": "additive", "reference": 0.5}])", t), plain);
    }
}

TEST(CharacterGeometry, LayerAndSkinningKeyErrorsNameTheKey) {
    const std::string joint = foxCreationError(R"(, "layers": [{"animation": "Run", "mask": ["b_Tail99"]}])");
    EXPECT_NE(joint.find("mask"), std::string::npos) << joint;
    EXPECT_NE(joint.find("no joint \"b_Tail99\""), std::string::npos) << joint;
    const std::string mode = foxCreationError(R"(, "layers": [{"animation": "Run", "mode": "sideways"}])");
    EXPECT_NE(mode.find("mode"), std::string::npos) << mode;
    EXPECT_NE(foxCreationError(R"(, "layers": [{"animation": "Gallop"}])").find("no clip \"Gallop\""), std::string::npos);
    EXPECT_NE(foxCreationError(R"(, "layers": [{"animation": "Run", "weight": 2}])").find("weight"), std::string::npos);
    // A reference time belongs to additive layers only (an unused key otherwise), within the clip.
    EXPECT_NE(foxCreationError(R"(, "layers": [{"animation": "Run", "reference": 0.1}])").find("reference"), std::string::npos);
    EXPECT_NE(foxCreationError(R"(, "layers": [{"animation": "Run", "mode": "additive", "reference": 99}])").find("reference"), std::string::npos);
    const std::string skinning = foxCreationError(R"(, "skinning": "cubic")");
    EXPECT_NE(skinning.find("skinning"), std::string::npos) << skinning;
    EXPECT_NE(skinning.find("dual_quaternion"), std::string::npos) << skinning;
}

TEST(CharacterGeometry, DualQuaternionSkinningStaysCloseToLinearOnTheFox) {
    // The Fox's joints bend by moderate angles: the two methods differ, but by a few percent
    // of its size at most; with all influences rigid the difference is where weights are shared.
    const auto linear = foxPositionsAt(R"(, "animation": "Run")", 0.4);
    const auto dual = foxPositionsAt(R"(, "animation": "Run", "skinning": "dual_quaternion")", 0.4);
    ASSERT_EQ(linear.size(), dual.size());
    glm::vec3 low(engine::kInfinity), high(-engine::kInfinity);
    for (const glm::vec3& p : linear) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    float largest = 0.0f;
    for (std::size_t v = 0; v < linear.size(); ++v) largest = std::max(largest, glm::length(dual[v] - linear[v]));
    EXPECT_GT(largest, 0.0f);
    EXPECT_LT(largest, 0.05f * glm::length(high - low));
}

// The BVH writer (plugins/character/bvh_writer.h): the CMU excerpt read and written again gives
// back every value exactly; BVH -> engine -> BVH -> engine reproduces every joint's local
// transform at every frame; a retargeted capture written as BVH plays the same poses.

#include "character_test_support.h"
#include "render_support.h"

#include <animation_jobs.h>
#include <bvh_writer.h>
#include <gltf_import.h>
#include <retarget.h>

#include <gtest/gtest.h>

#include <fstream>

namespace {

std::filesystem::path outputFile(const std::string& name) { return engine_test::testOutputFolder("character_bvh_writer") / name; }

std::vector<character::JointTransform> poseAt(const character::CharacterAsset& asset, float time) {
    std::vector<character::JointTransform> pose(asset.skeleton.size());
    EXPECT_TRUE((character::SamplingJob{&asset.clips.front(), time, asset.skeleton.rest, pose}.run()));
    return pose;
}

void expectSamePose(const std::vector<character::JointTransform>& a, const std::vector<character::JointTransform>& b, const character::Skeleton& skeleton,
                    float rotationTolerance, float translationTolerance, const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t j = 0; j < a.size(); ++j) {
        // q and -q are the same rotation.
        const glm::vec4 qa(a[j].rotation.x, a[j].rotation.y, a[j].rotation.z, a[j].rotation.w);
        glm::vec4 qb(b[j].rotation.x, b[j].rotation.y, b[j].rotation.z, b[j].rotation.w);
        if (glm::dot(qa, qb) < 0.0f) qb = -qb;
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(qa[c], qb[c], rotationTolerance) << what << " " << skeleton.names[j];
        for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(a[j].translation[axis], b[j].translation[axis], translationTolerance) << what << " " << skeleton.names[j];
    }
}

}  // namespace

TEST(BvhWriter, TheCmuExcerptReadAndWrittenGivesBackEveryValueExactly) {
    const character::BvhMotion original = character::readBvh(character_test::dataFile("bvh/131_01_first12.bvh"));
    const std::filesystem::path file = outputFile("131_01_again.bvh");
    character::writeBvh(file, original);
    const character::BvhMotion again = character::readBvh(file);
    ASSERT_EQ(again.joints.size(), original.joints.size());
    for (std::size_t j = 0; j < original.joints.size(); ++j) {
        const character::BvhJoint &a = original.joints[j], &b = again.joints[j];
        EXPECT_EQ(b.name, a.name);
        EXPECT_EQ(b.parent, a.parent) << a.name;
        EXPECT_EQ(b.endSite, a.endSite) << a.name;
        EXPECT_EQ(b.channels, a.channels) << a.name;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(b.offset[c], a.offset[c]) << a.name;
    }
    EXPECT_EQ(again.frames, 12u);
    EXPECT_EQ(again.frameTime, original.frameTime);
    EXPECT_EQ(again.values, original.values);
    // What was written is BVH text another reader understands: the same keywords, one frame a line.
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first, "HIERARCHY");
}

TEST(BvhWriter, BvhToEngineToBvhToEngineReproducesEveryLocalTransform) {
    const character::CharacterAsset original = character::importBvh(character_test::dataFile("bvh/131_01_first12.bvh"));
    const float frameTime = character::readBvh(character_test::dataFile("bvh/131_01_first12.bvh")).frameTime;
    const std::filesystem::path file = outputFile("131_01_from_engine.bvh");
    character::writeBvh(file, character::bvhFromClip(original.skeleton, original.clips.front(), frameTime));
    const character::CharacterAsset again = character::importBvh(file);
    ASSERT_EQ(again.skeleton.names, original.skeleton.names);
    ASSERT_EQ(again.skeleton.parents, original.skeleton.parents);
    for (std::size_t j = 0; j < original.skeleton.size(); ++j)
        for (int axis = 0; axis < 3; ++axis)
            EXPECT_NEAR(again.skeleton.rest[j].translation[axis], original.skeleton.rest[j].translation[axis], 1e-6f) << original.skeleton.names[j];
    ASSERT_EQ(again.clips.front().times, original.clips.front().times);
    for (std::size_t f = 0; f < original.clips.front().times.size(); ++f) {
        const float time = original.clips.front().times[f];
        // Float precision: quaternion components to 1e-6 (angles are written as float degrees),
        // lengths to 2e-6 m.
        expectSamePose(poseAt(again, time), poseAt(original, time), original.skeleton, 1e-6f, 2e-6f, "frame " + std::to_string(f));
    }
}

TEST(BvhWriter, ARetargetedCaptureWrittenAsBvhPlaysTheSamePoses) {
    const character::CharacterAsset figure = character::importGltf(character_test::dataFile("RiggedFigure/RiggedFigure.glb"));
    const character::CharacterAsset capture = character::importBvh(character_test::dataFile("bvh/131_01_first12.bvh"));
    auto pairs = character::resolveJointMap(character::readJointMap(std::filesystem::path(ENGINE_SOURCE_DIR) / "scenes/characters/joint-maps/cmu-131.json"),
                                            capture.skeleton, "131_01", figure.skeleton, "RiggedFigure");
    const character::Retargeting retargeting = character::alignRestPoses(capture.skeleton, figure.skeleton, std::move(pairs));
    character::CharacterAsset retargeted;
    retargeted.skeleton = figure.skeleton;
    retargeted.clips.push_back(character::retargetClip(retargeting, capture.skeleton, capture.clips.front(), figure.skeleton, "walk"));
    const std::filesystem::path file = outputFile("retargeted.bvh");
    character::writeBvh(file, character::bvhFromClip(retargeted.skeleton, retargeted.clips.front(), 1.0f / 120.0f, 0.01f));
    const character::CharacterAsset again = character::importBvh(file, 0.01f);
    // The figure's joints, and End Sites below the leaves that turn.
    for (std::size_t j = 0; j < again.skeleton.size(); ++j) {
        const std::string& name = again.skeleton.names[j];
        const bool figures = std::find(figure.skeleton.names.begin(), figure.skeleton.names.end(), name) != figure.skeleton.names.end();
        EXPECT_TRUE(figures || name.ends_with(" end")) << name;
    }
    for (const float time : {0.0f, 0.05f, 11.0f / 120.0f}) {
        std::vector<glm::mat4> expected(figure.skeleton.size()), actual(again.skeleton.size());
        character::LocalToModelJob{&retargeted.skeleton, poseAt(retargeted, time), glm::mat4(1.0f), expected}.run();
        character::LocalToModelJob{&again.skeleton, poseAt(again, time), glm::mat4(1.0f), actual}.run();
        for (std::size_t j = 0; j < figure.skeleton.size(); ++j) {
            // A leaf that neither turns nor moves (Proxy) is an End Site, which BVH does not name.
            auto found = std::find(again.skeleton.names.begin(), again.skeleton.names.end(), figure.skeleton.names[j]);
            if (found == again.skeleton.names.end() && figure.skeleton.parents[j] >= 0)
                found = std::find(again.skeleton.names.begin(), again.skeleton.names.end(), figure.skeleton.names[std::size_t(figure.skeleton.parents[j])] + " end");
            ASSERT_NE(found, again.skeleton.names.end()) << figure.skeleton.names[j];
            const glm::mat4& m = actual[std::size_t(found - again.skeleton.names.begin())];
            for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(m[3][axis], expected[j][3][axis], 1e-5f) << figure.skeleton.names[j] << " t=" << time;
        }
    }
}

TEST(BvhWriter, RefusesWhatBvhCannotHold) {
    character::Skeleton skeleton;
    skeleton.names = {"a", "b"};
    skeleton.parents = {-1, -1};
    skeleton.rest.resize(2);
    character::Clip clip;
    EXPECT_THROW(character::bvhFromClip(skeleton, clip, 1.0f / 30.0f), engine::Error);  // two roots
    skeleton.parents = {-1, 0};
    skeleton.rest[1].scale = glm::vec3(2.0f);
    try {
        character::bvhFromClip(skeleton, clip, 1.0f / 30.0f);
        ADD_FAILURE() << "a scaled joint was written";
    } catch (const engine::Error& e) {
        EXPECT_NE(std::string(e.what()).find("\"b\" scales"), std::string::npos) << e.what();
    }
    skeleton.rest[1].scale = glm::vec3(1.0f);
    EXPECT_THROW(character::bvhFromClip(skeleton, clip, 0.0f), engine::Error);
    const character::BvhMotion motion = character::bvhFromClip(skeleton, clip, 1.0f / 30.0f);
    EXPECT_EQ(motion.frames, 1u) << "an empty clip is the rest pose";
    EXPECT_TRUE(motion.joints.back().endSite);
}

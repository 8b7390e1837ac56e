// BVH motion capture import (plugins/character/bvh_import.h): forward kinematics of a small
// hand-written file against rotation matrices composed in the test (double precision), the CMU
// excerpt with mixed line endings, the broken files (file:line), and the bones geometry at the
// CMU scale.

#include "character_test_support.h"
#include "render_support.h"

#include <animation_jobs.h>
#include <bvh_import.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <fstream>

using namespace character;

namespace {

// A root with six channels, a joint with three and an End Site; two frames.
constexpr const char* kTwoJoints =
    "HIERARCHY\r\nROOT Hips\r\n{\r\n  OFFSET 1 0 0\r\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\r\n"
    "  JOINT Knee\n  {\n    OFFSET 0 -10 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "    End Site\n    {\n      OFFSET 0 0 5\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.5\n"
    "0 0 0 0 0 0 0 0 0\n"
    "2 3 4 30 45 60 -20 10 70\n";

std::filesystem::path writeFile(const std::string& name, const std::string& text) {
    const std::filesystem::path file = engine_test::testOutputFolder("character_bvh") / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
}

glm::dmat4 rotateZyx(double z, double y, double x) {
    const glm::dmat4 one(1.0);
    return glm::rotate(one, glm::radians(z), glm::dvec3(0, 0, 1)) * glm::rotate(one, glm::radians(y), glm::dvec3(0, 1, 0)) *
           glm::rotate(one, glm::radians(x), glm::dvec3(1, 0, 0));
}

std::vector<glm::mat4> modelMatrices(const CharacterAsset& asset, float time) {
    std::vector<JointTransform> locals(asset.skeleton.size());
    std::vector<glm::mat4> models(asset.skeleton.size());
    EXPECT_TRUE((SamplingJob{&asset.clips[0], time, asset.skeleton.rest, locals}.run()));
    EXPECT_TRUE((LocalToModelJob{&asset.skeleton, locals, glm::mat4(1.0f), models}.run()));
    return models;
}

void expectNear(const glm::vec3& actual, const glm::dvec3& expected, double tolerance, const std::string& what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], tolerance) << what << " component " << c;
}

std::string importError(const std::filesystem::path& file) {
    try {
        importBvh(file);
    } catch (const engine::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(BvhImport, ForwardKinematicsComposesOffsetsAndZyxEulerChannels) {
    const double unit = 0.5;
    const CharacterAsset asset = importBvh(writeFile("two_joints.bvh", kTwoJoints), float(unit));
    ASSERT_EQ(asset.skeleton.size(), 3u);
    EXPECT_EQ(asset.skeleton.names[2], "Knee end");
    ASSERT_EQ(asset.clips.size(), 1u);
    EXPECT_FLOAT_EQ(asset.clips[0].duration(), 0.5f);

    // Frame 0 has zero channels: the joints sit at their accumulated offsets.
    const std::vector<glm::mat4> rest = modelMatrices(asset, 0.0f);
    expectNear(glm::vec3(rest[1][3]), unit * glm::dvec3(1, -10, 0), 1e-6, "knee, frame 0");
    expectNear(glm::vec3(rest[2][3]), unit * glm::dvec3(1, -10, 5), 1e-6, "end, frame 0");

    // Frame 1: root at offset + position, rotated Rz(30) Ry(45) Rx(60); the knee by Rz(-20) Ry(10) Rx(70).
    const glm::dmat4 root = glm::translate(glm::dmat4(1.0), unit * glm::dvec3(1 + 2, 3, 4)) * rotateZyx(30, 45, 60);
    const glm::dmat4 knee = root * glm::translate(glm::dmat4(1.0), unit * glm::dvec3(0, -10, 0)) * rotateZyx(-20, 10, 70);
    const glm::dvec3 end = glm::dvec3(knee * glm::dvec4(unit * glm::dvec3(0, 0, 5), 1.0));
    const std::vector<glm::mat4> posed = modelMatrices(asset, 0.5f);
    expectNear(glm::vec3(posed[1][3]), glm::dvec3(knee[3]), 1e-5, "knee, frame 1");
    expectNear(glm::vec3(posed[2][3]), end, 1e-5, "end, frame 1");
}

TEST(BvhImport, ReadsTheCmuExcerptWithMixedLineEndings) {
    const CharacterAsset asset = importBvh(character_test::dataFile("bvh/131_01_first12.bvh"));
    std::size_t joints = 0, ends = 0;
    for (const std::string& name : asset.skeleton.names) (name.ends_with(" end") ? ends : joints) += 1;
    EXPECT_EQ(joints, 31u);
    EXPECT_GT(ends, 0u);
    EXPECT_EQ(asset.skeleton.names[0], "Hips");
    EXPECT_EQ(asset.clips[0].times.size(), 12u);
    EXPECT_NEAR(asset.clips[0].duration(), 11 * 0.0083333f, 1e-6f);
}

TEST(BvhImport, BrokenFilesAreErrorsNamingFileAndLine) {
    const std::string wrongCount = importError(character_test::dataFile("broken/wrong_channel_count.bvh"));
    EXPECT_NE(wrongCount.find("wrong_channel_count.bvh:191: frame 3 has 95 values, the hierarchy has 96 channels"), std::string::npos)
        << wrongCount;
    const std::string missing = importError(character_test::dataFile("broken/missing_frames.bvh"));
    EXPECT_NE(missing.find("missing_frames.bvh:"), std::string::npos) << missing;
    EXPECT_NE(missing.find("ends after 12 of 20 frames"), std::string::npos) << missing;
    std::string text = kTwoJoints;
    text.replace(text.find("Yrotation Xrotation\n"), 9, "Wrotation");
    const std::string unknown = importError(writeFile("unknown_channel.bvh", text));
    EXPECT_NE(unknown.find("unknown_channel.bvh:9: unknown channel \"Wrotation\""), std::string::npos) << unknown;
    text = kTwoJoints;
    text.replace(text.find("-20"), 3, "nan");
    const std::string notNumber = importError(writeFile("nan_value.bvh", text));
    EXPECT_NE(notNumber.find("nan_value.bvh:20: \"nan\" is not a finite number"), std::string::npos) << notNumber;
}

TEST(BvhImport, TheBonesGeometryIsAPersonTallAtTheCmuScale) {
    const auto geometry = character_test::createCharacter(R"({"type": "character", "file": "bvh/131_01_first12.bvh"})");
    EXPECT_TRUE(geometry->isAnimated());
    const auto first = geometry->evaluate(0.0), later = geometry->evaluate(0.08);
    const engine::Bounds3 bounds = first->bounds();
    // A standing adult, in metres, with 1 unit = 0.056444 m.
    EXPECT_GT(bounds.extent().y, 1.3f);
    EXPECT_LT(bounds.extent().y, 2.1f);
    EXPECT_EQ(first->topologyId(), later->topologyId());
    EXPECT_NE(first->triangles()->positions, later->triangles()->positions);
    const auto inches = character_test::createCharacter(R"({"type": "character", "file": "bvh/131_01_first12.bvh", "bvh_unit": 0.0254})");
    EXPECT_NEAR(inches->evaluate(0.0)->bounds().extent().y, bounds.extent().y * 0.0254f / kCmuMetresPerUnit, 1e-3f);
}

// Keyframe spans and track evaluation: step, linear, smooth, and SLERP along the short arc.

#include <engine/animation.h>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

using engine::Interpolation;
using engine::Keyframe;
using engine::Track;

namespace {

Track<glm::vec3> vecTrack(Interpolation mode) {
    Track<glm::vec3> track;
    track.interpolation = mode;
    track.keys = {{0.0, glm::vec3(0.0f)}, {1.0, glm::vec3(10.0f, 0.0f, 0.0f)}, {3.0, glm::vec3(10.0f, 20.0f, 0.0f)}};
    return track;
}

glm::quat aroundY(float degrees) { return glm::angleAxis(glm::radians(degrees), glm::vec3(0, 1, 0)); }

// The angle of a rotation about y, in degrees (for rotations about y only).
float yAngle(const glm::quat& q) {
    const glm::vec3 x = q * glm::vec3(1, 0, 0);
    return glm::degrees(std::atan2(-x.z, x.x));
}

}  // namespace

TEST(Animation, FindKeySpan) {
    // Only the times matter to the search.
    const std::vector<Keyframe<float>> times{{0.0, 0.0f}, {1.0, 0.0f}, {3.0, 0.0f}};
    auto span = engine::findKeySpan(times, -1.0, Interpolation::Linear);
    EXPECT_EQ(span.first, 0u);
    EXPECT_EQ(span.s, 0.0);
    span = engine::findKeySpan(times, 2.0, Interpolation::Linear);
    EXPECT_EQ(span.first, 1u);
    EXPECT_DOUBLE_EQ(span.s, 0.5);
    span = engine::findKeySpan(times, 1.0, Interpolation::Linear);  // exactly on a key
    EXPECT_EQ(span.first, 1u);
    EXPECT_DOUBLE_EQ(span.s, 0.0);
    span = engine::findKeySpan(times, 2.5, Interpolation::Smooth);  // s = 0.75 -> 0.84375
    EXPECT_EQ(span.first, 1u);
    EXPECT_DOUBLE_EQ(span.s, 0.84375);
    span = engine::findKeySpan(times, 2.5, Interpolation::Step);
    EXPECT_EQ(span.first, 1u);
    EXPECT_EQ(span.s, 0.0);
    span = engine::findKeySpan(times, 7.0, Interpolation::Linear);
    EXPECT_EQ(span.first, 2u);
    EXPECT_EQ(span.s, 0.0);
}

TEST(Animation, LinearVectorTrackHoldsEnds) {
    const auto track = vecTrack(Interpolation::Linear);
    EXPECT_EQ(track.evaluate(-5.0), glm::vec3(0.0f));
    EXPECT_EQ(track.evaluate(0.25), glm::vec3(2.5f, 0.0f, 0.0f));
    EXPECT_EQ(track.evaluate(2.0), glm::vec3(10.0f, 10.0f, 0.0f));
    EXPECT_EQ(track.evaluate(99.0), glm::vec3(10.0f, 20.0f, 0.0f));
}

TEST(Animation, StepHoldsUntilNextKey) {
    const auto track = vecTrack(Interpolation::Step);
    EXPECT_EQ(track.evaluate(0.999), glm::vec3(0.0f));
    EXPECT_EQ(track.evaluate(1.0), glm::vec3(10.0f, 0.0f, 0.0f));
    EXPECT_EQ(track.evaluate(2.9), glm::vec3(10.0f, 0.0f, 0.0f));
}

TEST(Animation, SmoothEasesInAndOut) {
    const auto track = vecTrack(Interpolation::Smooth);
    EXPECT_FLOAT_EQ(track.evaluate(0.5).x, 5.0f);    // symmetric about the middle
    EXPECT_FLOAT_EQ(track.evaluate(0.25).x, 1.5625f);  // 3(0.25)^2 - 2(0.25)^3 = 0.15625
}

TEST(Animation, SingleKeyIsConstant) {
    Track<glm::vec3> track;
    track.keys = {{2.0, glm::vec3(1, 2, 3)}};
    EXPECT_EQ(track.evaluate(0.0), glm::vec3(1, 2, 3));
    EXPECT_EQ(track.evaluate(5.0), glm::vec3(1, 2, 3));
}

TEST(Animation, SlerpTakesShortArc) {
    Track<glm::quat> track;
    track.keys = {{0.0, aroundY(0.0f)}, {1.0, aroundY(90.0f)}};
    EXPECT_NEAR(yAngle(track.evaluate(0.5)), 45.0f, 1e-4f);
    // 350 degrees is -10 degrees; the short way from 0 passes through -5, not 175.
    track.keys = {{0.0, aroundY(0.0f)}, {1.0, aroundY(350.0f)}};
    EXPECT_NEAR(yAngle(track.evaluate(0.5)), -5.0f, 1e-3f);
    // Same when the second key is stored with the opposite sign.
    track.keys = {{0.0, aroundY(10.0f)}, {1.0, -aroundY(30.0f)}};
    EXPECT_NEAR(yAngle(track.evaluate(0.5)), 20.0f, 1e-3f);
    EXPECT_NEAR(glm::length(track.evaluate(0.3)), 1.0f, 1e-6f);
}

TEST(Animation, TransformAnimationReplacesOnlyAnimatedParts) {
    engine::Transform rest;
    rest.translation = glm::vec3(1, 2, 3);
    rest.scale = glm::vec3(2.0f);
    engine::TransformAnimation animation;
    EXPECT_TRUE(animation.empty());
    animation.rotation.keys = {{0.0, aroundY(0.0f)}, {2.0, aroundY(90.0f)}};
    EXPECT_FALSE(animation.empty());
    const engine::Transform t = animation.evaluate(rest, 1.0);
    EXPECT_EQ(t.translation, rest.translation);
    EXPECT_EQ(t.scale, rest.scale);
    EXPECT_NEAR(yAngle(t.rotation), 45.0f, 1e-4f);
}

// The animation jobs (plugins/character/animation_jobs.h) on small hand-made inputs: what each
// job refuses, sampling properties (SLERP, Hermite, step, clamping, looping), forward
// kinematics, skinning of positions and normals, blending and two-link IK.

#include <animation_jobs.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace character;

namespace {

glm::vec4 asVec4(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

// A one-joint skeleton at rest at the origin.
Skeleton oneJoint() {
    Skeleton skeleton;
    skeleton.names = {"joint"};
    skeleton.parents = {-1};
    skeleton.rest = {JointTransform{}};
    return skeleton;
}

// A clip of one channel on joint 0 with the given keys (values: one per key, three for cubic).
Clip oneChannel(ChannelTarget target, Interpolation interpolation, std::vector<float> times, std::vector<glm::vec4> values) {
    Clip clip;
    clip.name = "test";
    clip.start = times.front();
    clip.end = times.back();
    clip.channels.push_back({0, target, interpolation, 0, std::uint32_t(times.size()), 0});
    clip.times = std::move(times);
    clip.values = std::move(values);
    return clip;
}

JointTransform sampleAt(const Clip& clip, float time) {
    const Skeleton skeleton = oneJoint();
    JointTransform out;
    EXPECT_TRUE((SamplingJob{&clip, time, skeleton.rest, std::span<JointTransform>(&out, 1)}.run()));
    return out;
}

// The angle of the rotation between unit quaternions a and b, accurate also near 0 (where
// acos of their dot product is not): 4 atan(|a - b| / |a + b|) in one hemisphere.
float angleBetween(const glm::quat& a, glm::quat b) {
    if (glm::dot(a, b) < 0.0f) b = -b;
    return 4.0f * std::atan2(glm::length(a - b), glm::length(a + b));
}

}  // namespace

TEST(SamplingJob, RefusesInconsistentInputsAndLeavesTheOutput) {
    const Skeleton skeleton = oneJoint();
    Clip clip = oneChannel(ChannelTarget::Translation, Interpolation::Linear, {0.0f, 1.0f}, {glm::vec4(0.0f), glm::vec4(1.0f)});
    JointTransform out[2];
    out[0].translation = glm::vec3(7.0f);
    EXPECT_FALSE((SamplingJob{nullptr, 0.0f, skeleton.rest, std::span<JointTransform>(out, 1)}.run()));
    EXPECT_FALSE((SamplingJob{&clip, 0.0f, skeleton.rest, std::span<JointTransform>(out, 2)}.run()));  // sizes differ
    EXPECT_FALSE((SamplingJob{&clip, std::nanf(""), skeleton.rest, std::span<JointTransform>(out, 1)}.run()));
    Clip badJoint = clip;
    badJoint.channels[0].joint = 1;
    EXPECT_FALSE((SamplingJob{&badJoint, 0.0f, skeleton.rest, std::span<JointTransform>(out, 1)}.run()));
    Clip cubicWithoutTangents = clip;
    cubicWithoutTangents.channels[0].interpolation = Interpolation::CubicSpline;  // needs 6 values, has 2
    EXPECT_FALSE((SamplingJob{&cubicWithoutTangents, 0.0f, skeleton.rest, std::span<JointTransform>(out, 1)}.run()));
    EXPECT_EQ(out[0].translation, glm::vec3(7.0f));
    EXPECT_TRUE((SamplingJob{&clip, 0.5f, skeleton.rest, std::span<JointTransform>(out, 1)}.run()));
    EXPECT_EQ(out[0].translation, glm::vec3(0.5f));
}

TEST(SamplingJob, LinearTranslationClampsOutsideTheKeysAndStepHolds) {
    const Clip linear = oneChannel(ChannelTarget::Translation, Interpolation::Linear, {1.0f, 3.0f}, {glm::vec4(2, 0, 0, 0), glm::vec4(6, 4, 0, 0)});
    EXPECT_EQ(sampleAt(linear, 0.0f).translation, glm::vec3(2, 0, 0));
    EXPECT_EQ(sampleAt(linear, 9.0f).translation, glm::vec3(6, 4, 0));
    EXPECT_NEAR(sampleAt(linear, 1.5f).translation.x, 3.0f, 1e-6f);
    EXPECT_NEAR(sampleAt(linear, 1.5f).translation.y, 1.0f, 1e-6f);
    const Clip step = oneChannel(ChannelTarget::Scale, Interpolation::Step, {0.0f, 1.0f, 2.0f}, {glm::vec4(1), glm::vec4(2), glm::vec4(3)});
    EXPECT_EQ(sampleAt(step, 0.99f).scale, glm::vec3(1));
    EXPECT_EQ(sampleAt(step, 1.0f).scale, glm::vec3(2));
    EXPECT_EQ(sampleAt(step, 1.7f).scale, glm::vec3(2));
    EXPECT_EQ(sampleAt(step, 2.5f).scale, glm::vec3(3));
}

TEST(SamplingJob, SlerpIsUnitLengthAtConstantAngularSpeedAlongTheShortArc) {
    const glm::quat a = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 2, 3)));
    const glm::quat b = glm::angleAxis(2.1f, glm::normalize(glm::vec3(-1, 0, 2)));
    // -b is the same rotation as b: the interpolation must take the shorter way either way.
    for (const glm::quat& end : {b, -b}) {
        const Clip clip = oneChannel(ChannelTarget::Rotation, Interpolation::Linear, {0.0f, 2.0f}, {asVec4(a), asVec4(end)});
        const float total = angleBetween(a, b);
        ASSERT_LT(total, engine::kPi);
        for (float s : {0.0f, 0.1f, 0.25f, 0.5f, 0.8f, 1.0f}) {
            const glm::quat q = sampleAt(clip, 2.0f * s).rotation;
            EXPECT_NEAR(glm::length(q), 1.0f, 1e-6f);
            EXPECT_NEAR(angleBetween(a, q), s * total, 2e-4f) << "s = " << s;
            EXPECT_NEAR(angleBetween(q, b), (1.0f - s) * total, 2e-4f) << "s = " << s;
        }
    }
}

TEST(SamplingJob, CubicSplineIsTheHermiteCurveOfTheKeysAndTangents) {
    // f(t) = t^3 - t on keys 0, 1, 3, with tangents f'(t) = 3t^2 - 1: Hermite reproduces a cubic.
    auto f = [](float t) { return t * t * t - t; };
    auto df = [](float t) { return 3.0f * t * t - 1.0f; };
    std::vector<float> times{0.0f, 1.0f, 3.0f};
    std::vector<glm::vec4> values;
    for (float t : times) values.insert(values.end(), {glm::vec4(df(t), 0, 0, 0), glm::vec4(f(t), 2, 0, 0), glm::vec4(df(t), 0, 0, 0)});
    const Clip clip = oneChannel(ChannelTarget::Translation, Interpolation::CubicSpline, times, values);
    for (float t : {0.0f, 0.3f, 1.0f, 1.5f, 2.2f, 3.0f}) {
        EXPECT_NEAR(sampleAt(clip, t).translation.x, f(t), 1e-5f) << "t = " << t;
        EXPECT_EQ(sampleAt(clip, t).translation.y, 2.0f);
    }
    // Cubic rotations are normalised.
    const glm::quat q0 = glm::angleAxis(0.2f, glm::vec3(0, 1, 0)), q1 = glm::angleAxis(1.2f, glm::vec3(0, 1, 0));
    const Clip rotation = oneChannel(ChannelTarget::Rotation, Interpolation::CubicSpline, {0.0f, 1.0f},
                                     {glm::vec4(0), asVec4(q0), glm::vec4(0), glm::vec4(0), asVec4(q1), glm::vec4(0)});
    EXPECT_NEAR(glm::length(sampleAt(rotation, 0.5f).rotation), 1.0f, 1e-6f);
}

TEST(Playback, LoopsClampsAndScalesTime) {
    Clip clip;
    clip.start = 1.0f;
    clip.end = 3.0f;
    EXPECT_FLOAT_EQ(clipTime(clip, 0.5, {1.0f, true}), 1.5f);
    EXPECT_FLOAT_EQ(clipTime(clip, 2.5, {1.0f, true}), 1.5f);
    EXPECT_FLOAT_EQ(clipTime(clip, -0.5, {1.0f, true}), 2.5f);
    EXPECT_FLOAT_EQ(clipTime(clip, 1.5, {2.0f, true}), 2.0f);
    EXPECT_FLOAT_EQ(clipTime(clip, 5.0, {1.0f, false}), 3.0f);
    EXPECT_FLOAT_EQ(clipTime(clip, -1.0, {1.0f, false}), 1.0f);
}

TEST(Playback, SynchronisedClipsShareTheirPhase) {
    Clip walk, run;
    walk.end = 2.0f;
    run.start = 0.5f;
    run.end = 1.5f;
    for (float beta : {0.0f, 0.3f, 1.0f})
        for (double t : {0.0, 0.4, 1.7, 3.1}) {
            const auto [a, b] = synchronisedClipTimes(walk, run, beta, t, 1.0f);
            EXPECT_NEAR((a - walk.start) / walk.duration(), (b - run.start) / run.duration(), 1e-6);
            const double cycle = (1.0 - beta) * 2.0 + beta * 1.0;
            EXPECT_NEAR(a / 2.0, std::fmod(t / cycle, 1.0), 1e-6);
        }
    EXPECT_EQ(crossFadeWeight(0.9, 1.0, 0.5), 0.0f);
    EXPECT_EQ(crossFadeWeight(1.5, 1.0, 0.5), 1.0f);
    EXPECT_NEAR(crossFadeWeight(1.25, 1.0, 0.5), 0.5f, 1e-6f);
}

TEST(LocalToModelJob, ComposesParentsBeforeChildrenAndRefusesOtherOrders) {
    Skeleton skeleton;
    skeleton.parents = {-1, 0, 1, 0};
    skeleton.names = {"a", "b", "c", "d"};
    std::vector<JointTransform> locals(4);
    locals[0] = {glm::vec3(1, 0, 0), glm::angleAxis(0.5f, glm::vec3(0, 0, 1)), glm::vec3(2.0f)};
    locals[1] = {glm::vec3(0, 1, 0), glm::angleAxis(-0.25f, glm::vec3(1, 0, 0)), glm::vec3(1.0f)};
    locals[2] = {glm::vec3(0, 0, 3), glm::quat(1, 0, 0, 0), glm::vec3(0.5f, 1.0f, 1.0f)};
    locals[3] = {glm::vec3(0, 0, -1), glm::quat(1, 0, 0, 0), glm::vec3(1.0f)};
    skeleton.rest = locals;
    std::vector<glm::mat4> models(4);
    const glm::mat4 root = glm::translate(glm::mat4(1.0f), glm::vec3(0, 5, 0));
    ASSERT_TRUE((LocalToModelJob{&skeleton, locals, root, models}.run()));
    const glm::mat4 expectedC = root * toMatrix(locals[0]) * toMatrix(locals[1]) * toMatrix(locals[2]);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(models[2][c][r], expectedC[c][r], 1e-5f);
    EXPECT_EQ(models[3], root * toMatrix(locals[0]) * toMatrix(locals[3]));
    skeleton.parents = {-1, 2, -1, 0};  // a child before its parent
    EXPECT_FALSE((LocalToModelJob{&skeleton, locals, root, models}.run()));
    skeleton.parents = {-1, 0, 1, 0};
    EXPECT_FALSE((LocalToModelJob{&skeleton, std::span<const JointTransform>(locals).first(3), root, models}.run()));
}

TEST(SkinningJob, BlendsMatricesAndTransformsNormalsByTheInverseTranspose) {
    // A non-uniform scale shears normals: n' must be the inverse transpose times n, normalised.
    const glm::mat4 stretch = glm::scale(glm::mat4(1.0f), glm::vec3(3.0f, 1.0f, 1.0f));
    const glm::mat4 lift = glm::translate(glm::mat4(1.0f), glm::vec3(0, 2, 0));
    const std::vector<glm::mat4> skinning{stretch, lift};
    const std::vector<glm::u16vec4> joints{{0, 0, 0, 0}, {0, 1, 0, 0}};
    const std::vector<glm::vec4> weights{{1, 0, 0, 0}, {0.25f, 0.75f, 0, 0}};
    const std::vector<glm::vec3> positions{{1, 1, 0}, {1, 0, 0}};
    const std::vector<glm::vec3> normals{glm::normalize(glm::vec3(1, 1, 0)), {0, 0, 1}};
    std::vector<glm::vec3> outPositions(2), outNormals(2);
    ASSERT_TRUE((SkinningJob{skinning, joints, weights, positions, normals, outPositions, outNormals}.run()));
    EXPECT_EQ(outPositions[0], glm::vec3(3, 1, 0));
    const glm::vec3 expectedNormal = glm::normalize(glm::transpose(glm::inverse(glm::mat3(stretch))) * normals[0]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(outNormals[0][c], expectedNormal[c], 1e-6f);
    const glm::vec3 blended = 0.25f * glm::vec3(stretch * glm::vec4(1, 0, 0, 1)) + 0.75f * glm::vec3(lift * glm::vec4(1, 0, 0, 1));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(outPositions[1][c], blended[c], 1e-6f);

    const std::vector<glm::u16vec4> pastPalette{{0, 0, 0, 0}, {0, 2, 0, 0}};
    EXPECT_FALSE((SkinningJob{skinning, pastPalette, weights, positions, normals, outPositions, outNormals}.run()));
    EXPECT_FALSE((SkinningJob{skinning, joints, weights, positions, normals, outPositions, std::span<glm::vec3>()}.run()));
}

TEST(BlendingJob, EndsReproduceEachPoseExactlyAndTheMiddleAverages) {
    std::vector<JointTransform> rest(2), walk(2), run(2), out(2);
    walk[0] = {glm::vec3(1, 2, 3), glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f)), glm::vec3(1.0f)};
    walk[1] = {glm::vec3(-1, 0, 0), glm::angleAxis(0.4f, glm::vec3(0, 1, 0)), glm::vec3(2.0f)};
    run[0] = {glm::vec3(3, 2, 1), -glm::normalize(glm::quat(0.7f, -0.1f, 0.2f, 0.1f)), glm::vec3(1.0f)};  // other hemisphere
    run[1] = {glm::vec3(1, 0, 0), glm::angleAxis(1.0f, glm::vec3(0, 1, 0)), glm::vec3(4.0f)};
    for (float beta : {0.0f, 1.0f}) {
        const BlendLayer layers[] = {{walk, 1.0f - beta}, {run, beta}};
        ASSERT_TRUE((BlendingJob{layers, rest, out}.run()));
        EXPECT_EQ(out, beta == 0.0f ? walk : run) << "beta = " << beta;
    }
    const BlendLayer half[] = {{walk, 0.5f}, {run, 0.5f}};
    ASSERT_TRUE((BlendingJob{half, rest, out}.run()));
    EXPECT_NEAR(out[0].translation.x, 2.0f, 1e-6f);
    EXPECT_NEAR(out[1].scale.x, 3.0f, 1e-6f);
    // Halfway in rotation, on the short arc despite run[0]'s sign.
    EXPECT_NEAR(angleBetween(out[0].rotation, walk[0].rotation), angleBetween(out[0].rotation, run[0].rotation), 1e-4f);
    EXPECT_NEAR(angleBetween(out[1].rotation, walk[1].rotation), 0.3f, 1e-4f);
    const BlendLayer negative[] = {{walk, -0.5f}, {run, 1.5f}};
    EXPECT_FALSE((BlendingJob{negative, rest, out}.run()));
}

namespace {

struct IkResult {
    glm::vec3 mid, end;
    bool reached = false;
};

// Solves, then applies the job's rotations to the original chain as a skeleton would.
IkResult solveAndApply(const glm::vec3& root, const glm::vec3& mid, const glm::vec3& end, const glm::vec3& target, const glm::vec3& pole) {
    glm::quat rootRotation, midRotation;
    glm::vec3 newMid, newEnd;
    IkResult result;
    EXPECT_TRUE((TwoBoneIkJob{root, mid, end, target, pole, &rootRotation, &midRotation, &newMid, &newEnd, &result.reached}.run()));
    result.mid = root + rootRotation * (mid - root);
    result.end = result.mid + midRotation * (rootRotation * (end - mid));
    EXPECT_LT(glm::length(result.mid - newMid), 1e-5f);
    EXPECT_LT(glm::length(result.end - newEnd), 1e-5f);
    return result;
}

}  // namespace

TEST(TwoBoneIkJob, ReachesRandomReachableTargetsWithTheNotesBendAngle) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
    auto randomVector = [&] { return glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng)); };
    int tested = 0;
    while (tested < 200) {
        const glm::vec3 root = randomVector(), mid = root + randomVector(), end = mid + randomVector();
        const float l1 = glm::length(mid - root), l2 = glm::length(end - mid);
        const glm::vec3 target = root + randomVector();
        const float d = glm::length(target - root);
        if (l1 < 0.1f || l2 < 0.1f || d > 0.98f * (l1 + l2) || d < std::abs(l1 - l2) + 0.02f) continue;
        const glm::vec3 pole = root + randomVector();
        const IkResult r = solveAndApply(root, mid, end, target, pole);
        ++tested;
        EXPECT_TRUE(r.reached);
        EXPECT_LT(glm::length(r.end - target), 1e-5f) << "target " << tested;
        EXPECT_NEAR(glm::length(r.mid - root), l1, 1e-5f);
        EXPECT_NEAR(glm::length(r.end - r.mid), l2, 1e-5f);
        // The notes' bend angle (with the parenthesis where it belongs).
        const float theta2 = std::acos((d * d - l1 * l1 - l2 * l2) / (2.0f * l1 * l2));
        EXPECT_NEAR(std::acos(glm::dot(glm::normalize(r.mid - root), glm::normalize(r.end - r.mid))), theta2, 2e-3f);
        // The knee bends towards the pole: both on the same side of the root-target line.
        const glm::vec3 u = glm::normalize(target - root);
        const glm::vec3 knee = (r.mid - root) - glm::dot(r.mid - root, u) * u, towards = (pole - root) - glm::dot(pole - root, u) * u;
        if (glm::length(towards) > 0.05f && glm::length(knee) > 0.05f) {
            EXPECT_GT(glm::dot(knee, towards), 0.0f);
        }
    }
}

TEST(TwoBoneIkJob, UnreachableTargetsGiveTheFullyExtendedChainTowardsThem) {
    const glm::vec3 root(0.0f), mid(1, 0, 0), end(1, 1, 0), target(3, 4, 0);  // |target| = 5 > 2
    const IkResult r = solveAndApply(root, mid, end, target, glm::vec3(0, 0, 1));
    EXPECT_FALSE(r.reached);
    const glm::vec3 direction = glm::normalize(target);
    EXPECT_LT(glm::length(r.end - 2.0f * direction), 1e-5f);
    EXPECT_LT(glm::length(r.mid - direction), 1e-5f);
    glm::quat q1, q2;
    glm::vec3 m, e;
    EXPECT_FALSE((TwoBoneIkJob{root, root, end, target, glm::vec3(0, 0, 1), &q1, &q2, &m, &e, nullptr}.run()));  // a zero link
    EXPECT_FALSE((TwoBoneIkJob{root, mid, end, target, glm::vec3(0, 0, 1), nullptr, &q2, &m, &e, nullptr}.run()));
}

TEST(MorphJobs, WeightsFollowTheirChannelAndTargetsAddScaledDeltas) {
    // Two targets; weights keyed linearly at t = 0 (0, 1) and t = 2 (1, 0), cubic tangents unused.
    Clip clip;
    clip.times = {0.0f, 2.0f};
    clip.weights = {0.0f, 1.0f, 1.0f, 0.0f};
    clip.weightChannels.push_back({3, Interpolation::Linear, 0, 2, 0, 2});
    const std::vector<float> defaults{0.25f, 0.5f};
    float weights[2];
    ASSERT_TRUE((MorphWeightsJob{&clip, 0.5f, 3, defaults, weights}.run()));
    EXPECT_FLOAT_EQ(weights[0], 0.25f);
    EXPECT_FLOAT_EQ(weights[1], 0.75f);
    ASSERT_TRUE((MorphWeightsJob{&clip, 0.5f, 4, defaults, weights}.run()));  // no channel on joint 4
    EXPECT_EQ(weights[0], 0.25f);
    clip.weightChannels[0].interpolation = Interpolation::Step;
    ASSERT_TRUE((MorphWeightsJob{&clip, 1.9f, 3, defaults, weights}.run()));
    EXPECT_EQ(weights[1], 1.0f);
    clip.weightChannels[0].count = 3;  // more weights than the output holds
    EXPECT_FALSE((MorphWeightsJob{&clip, 0.5f, 3, defaults, weights}.run()));

    MorphTargets targets;
    targets.count = 2;
    targets.positionDeltas = {{1, 0, 0}, {0, 0, 0}, {0, 2, 0}, {0, 0, 4}};  // target 0 then target 1, two vertices
    targets.normalDeltas = {{0, 1, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const std::vector<glm::vec3> positions{{0, 0, 0}, {1, 1, 1}}, normals{{1, 0, 0}, {0, 1, 0}};
    const float w[] = {0.5f, 0.25f};
    std::vector<glm::vec3> outPositions(2), outNormals(2);
    ASSERT_TRUE((MorphJob{&targets, w, positions, normals, outPositions, outNormals}.run()));
    EXPECT_EQ(outPositions[0], glm::vec3(0.5f, 0.5f, 0.0f));
    EXPECT_EQ(outPositions[1], glm::vec3(1.0f, 1.0f, 2.0f));
    EXPECT_NEAR(outNormals[0].x, 1.0f / std::sqrt(1.25f), 1e-6f);
    EXPECT_NEAR(glm::length(outNormals[0]), 1.0f, 1e-6f);
    EXPECT_FALSE((MorphJob{&targets, std::span<const float>(w, 1), positions, normals, outPositions, outNormals}.run()));
}

TEST(FabrikJob, ReachesRandomTargetsKeepingLinkLengthsAndStretchesTowardsFarOnes) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
    auto randomVector = [&] { return glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng)); };
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<glm::vec3> chain{randomVector()};
        float total = 0.0f;
        for (int i = 0; i < 5; ++i) {
            glm::vec3 link = randomVector();
            if (glm::length(link) < 0.2f) link = glm::vec3(0.3f, 0.0f, 0.0f);
            chain.push_back(chain.back() + link);
            total += glm::length(link);
        }
        const glm::vec3 direction = glm::normalize(randomVector() + glm::vec3(0.0f, 0.0f, 0.01f));
        const float distance = 0.8f * total * std::abs(coordinate(rng));
        const glm::vec3 target = chain[0] + distance * direction;
        std::vector<glm::vec3> solved(chain.size());
        bool reached = false;
        ASSERT_TRUE((FabrikJob{chain, target, 1e-5f, 200, solved, nullptr, &reached}.run()));
        EXPECT_TRUE(reached) << "trial " << trial;
        EXPECT_LT(glm::length(solved.back() - target), 1e-5f) << "trial " << trial;
        EXPECT_EQ(solved[0], chain[0]);
        for (std::size_t i = 0; i + 1 < chain.size(); ++i)
            EXPECT_NEAR(glm::length(solved[i + 1] - solved[i]), glm::length(chain[i + 1] - chain[i]), 1e-5f) << "link " << i;
    }
    const std::vector<glm::vec3> chain{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 2}};  // total length 4
    std::vector<glm::vec3> solved(4);
    bool reached = true;
    ASSERT_TRUE((FabrikJob{chain, glm::vec3(0, 10, 0), 1e-5f, 64, solved, nullptr, &reached}.run()));
    EXPECT_FALSE(reached);
    EXPECT_LT(glm::length(solved[1] - glm::vec3(0, 1, 0)), 1e-6f);
    EXPECT_LT(glm::length(solved[3] - glm::vec3(0, 4, 0)), 1e-5f);
    EXPECT_FALSE((FabrikJob{std::span<const glm::vec3>(chain).first(1), glm::vec3(0), 1e-5f, 64, std::span<glm::vec3>(solved).first(1)}.run()));
}

// SamplingJob's rotation interpolation (SLERP in floats, with its normalised-lerp fallback) against the trigonometric
// formula evaluated here in double precision, over random pairs of keys up to half a turn
// apart in either hemisphere.

#include <animation_jobs.h>

#include <gtest/gtest.h>

#include <random>

using namespace character;

TEST(SamplingJob, SlerpMatchesTheTrigonometricFormulaInDoublePrecision) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
    const std::vector<JointTransform> rest(1);
    double worst = 0.0;
    for (int pair = 0; pair < 2000; ++pair) {
        const glm::dquat a = glm::normalize(glm::dquat(unit(rng), unit(rng), unit(rng), unit(rng)));
        // Every third pair nearly parallel, where the formula's division loses precision.
        glm::dquat b = glm::normalize(glm::dquat(unit(rng), unit(rng), unit(rng), unit(rng)));
        if (pair % 3 == 0) b = glm::normalize(a + 1e-3 * b);
        Clip clip;
        clip.name = "pair";
        clip.end = 1.0f;
        clip.times = {0.0f, 1.0f};
        clip.values = {glm::vec4(float(a.x), float(a.y), float(a.z), float(a.w)), glm::vec4(float(b.x), float(b.y), float(b.z), float(b.w))};
        clip.channels.push_back({0, ChannelTarget::Rotation, Interpolation::Linear, 0, 2, 0});
        // The reference from the keys as floats, so that only the interpolation differs.
        const glm::dquat fa = glm::normalize(glm::dquat(clip.values[0].w, clip.values[0].x, clip.values[0].y, clip.values[0].z));
        glm::dquat fb = glm::normalize(glm::dquat(clip.values[1].w, clip.values[1].x, clip.values[1].y, clip.values[1].z));
        if (glm::dot(fa, fb) < 0.0) fb = -fb;
        // The angle, accurate also near 0 (where acos of the dot product is not).
        const double theta = 2.0 * std::atan2(glm::length(fa - fb), glm::length(fa + fb));
        for (int k = 0; k < 4; ++k) {
            const float s = float(fraction(rng));
            JointTransform out;
            ASSERT_TRUE((SamplingJob{&clip, s, rest, std::span<JointTransform>(&out, 1)}.run()));
            glm::dquat expected = theta < 1e-9 ? fa
                                               : fa * (std::sin((1.0 - s) * theta) / std::sin(theta)) + fb * (std::sin(s * theta) / std::sin(theta));
            expected = glm::normalize(expected);
            for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(double(out.rotation[c]) - expected[c]));
        }
    }
    EXPECT_LT(worst, 1e-6);
}

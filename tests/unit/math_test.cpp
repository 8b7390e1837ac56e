// The shared math conventions: bounds, frames and TRS transforms.

#include <engine/math.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace {

void expectNear(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

}  // namespace

TEST(Bounds3, StartsEmptyAndGrowsToHoldWhatIsAdded) {
    engine::Bounds3 b;
    EXPECT_TRUE(b.empty());
    b.extend(glm::vec3(1, -2, 3));
    EXPECT_FALSE(b.empty());
    b.extend(glm::vec3(-1, 4, 0));
    expectNear(b.lower, {-1, -2, 0});
    expectNear(b.upper, {1, 4, 3});
    expectNear(b.center(), {0, 1, 1.5f});
    expectNear(b.extent(), {2, 6, 3});
}

TEST(Bounds3, TransformedBoundsHoldEveryTransformedCorner) {
    engine::Bounds3 b;
    b.extend(glm::vec3(-1));
    b.extend(glm::vec3(1));
    const glm::mat4 m = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(5, 0, 0)), engine::radians(45.0f), glm::vec3(0, 0, 1));
    const engine::Bounds3 t = b.transformed(m);
    const float r = std::sqrt(2.0f);
    expectNear(t.lower, {5 - r, -r, -1});
    expectNear(t.upper, {5 + r, r, 1});
    EXPECT_TRUE(engine::Bounds3().transformed(m).empty());
}

TEST(Frame, IsOrthonormalAndRoundTripsForAnyNormal) {
    for (const glm::vec3& raw : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 2, 3), glm::vec3(-0.3f, 0.1f, -0.9f),
                                 glm::vec3(1e-7f, 0, -1)}) {
        const glm::vec3 n = glm::normalize(raw);
        const engine::Frame f = engine::Frame::fromNormal(n);
        EXPECT_NEAR(glm::dot(f.s, f.t), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(f.s, f.n), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::length(f.s), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::length(f.t), 1.0f, 1e-5f);
        expectNear(glm::cross(f.s, f.t), n);  // right-handed
        const glm::vec3 v(0.2f, -0.7f, 0.4f);
        expectNear(f.toWorld(f.toLocal(v)), v);
        expectNear(f.toLocal(n), {0, 0, 1});
    }
}

TEST(Transform, AppliesScaleThenRotationThenTranslation) {
    engine::Transform t;
    t.translation = {1, 2, 3};
    t.rotation = glm::angleAxis(engine::radians(90.0f), glm::vec3(0, 1, 0));  // +x goes to -z
    t.scale = {2, 3, 4};
    const glm::mat4 m = t.matrix();
    expectNear(glm::vec3(m * glm::vec4(1, 0, 0, 1)), {1, 2, 1});   // (2,0,0) -> (0,0,-2) -> +T
    expectNear(glm::vec3(m * glm::vec4(0, 1, 0, 1)), {1, 5, 3});   // (0,3,0) unchanged by the rotation
    expectNear(glm::vec3(m * glm::vec4(0, 0, 1, 1)), {5, 2, 3});   // (0,0,4) -> (4,0,0)
    const glm::mat4 expected = glm::translate(glm::mat4(1.0f), t.translation) * glm::mat4_cast(t.rotation) *
                               glm::scale(glm::mat4(1.0f), t.scale);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], expected[c][r], 1e-6f);
}

TEST(Ray, PointsAlongTheRay) {
    engine::Ray ray;
    ray.origin = {1, 1, 1};
    ray.direction = {0, 2, 0};
    expectNear(ray.at(1.5f), {1, 4, 1});
}

TEST(Luminance, WeighsGreenMostAndIsOneForWhite) {
    EXPECT_NEAR(engine::luminance(glm::vec3(1.0f)), 1.0f, 1e-6f);
    EXPECT_GT(engine::luminance({0, 1, 0}), engine::luminance({1, 0, 0}));
    EXPECT_GT(engine::luminance({1, 0, 0}), engine::luminance({0, 0, 1}));
}

// Built-in cameras: view direction, field of view per axis, film orientation, thin lens,
// orthographic extent, pixel footprints and errors for degenerate views.

#include "shading_test_support.h"

#include <engine/camera.h>

#include <gtest/gtest.h>

using namespace engine;
using engine::test::make;
using engine::test::sceneErrorOf;

namespace {

Ray rayAt(const Camera& camera, glm::vec2 film, float aspect, glm::vec2 lens = glm::vec2(0.5f)) {
    return camera.generateRay(CameraSample{film, lens}, aspect);
}

// atan2 of sine and cosine: acos loses the small angles between neighbouring pixels.
float angleBetween(const glm::vec3& a, const glm::vec3& b) {
    const glm::vec3 na = glm::normalize(a), nb = glm::normalize(b);
    return std::atan2(glm::length(glm::cross(na, nb)), glm::dot(na, nb));
}

}  // namespace

TEST(PerspectiveCamera, CentreRayPointsAtTo) {
    const auto camera = make<Camera>(R"({"type": "perspective", "from": [1, 2, 3], "to": [4, 0, -1]})");
    const Ray ray = rayAt(*camera, {0.5f, 0.5f}, 1.5f);
    EXPECT_EQ(ray.origin, glm::vec3(1, 2, 3));
    EXPECT_NEAR(glm::length(ray.direction), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::distance(ray.direction, glm::normalize(glm::vec3(3, -2, -4))), 0.0f, 1e-6f);
}

TEST(PerspectiveCamera, DefaultsLookDownMinusZ) {
    const auto camera = make<Camera>(R"({"type": "perspective"})");
    const Ray centre = rayAt(*camera, {0.5f, 0.5f}, 1.0f);
    EXPECT_EQ(centre.origin, glm::vec3(0, 0, 5));
    EXPECT_NEAR(glm::distance(centre.direction, glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
    // Film (0, 0) is the top-left: up and to the left (-x).
    const Ray topLeft = rayAt(*camera, {0.0f, 0.0f}, 1.0f);
    EXPECT_LT(topLeft.direction.x, 0.0f);
    EXPECT_GT(topLeft.direction.y, 0.0f);
    const Ray bottomRight = rayAt(*camera, {1.0f, 1.0f}, 1.0f);
    EXPECT_GT(bottomRight.direction.x, 0.0f);
    EXPECT_LT(bottomRight.direction.y, 0.0f);
    // Default fov is 40 degrees vertically.
    EXPECT_NEAR(angleBetween(rayAt(*camera, {0.5f, 0.0f}, 1.0f).direction, centre.direction), radians(20.0f), 1e-5f);
}

TEST(PerspectiveCamera, FieldOfViewAlongEachAxis) {
    const float aspect = 16.0f / 9.0f;
    const float half = radians(30.0f);
    {
        const auto camera = make<Camera>(R"({"type": "perspective", "fov": 60})");
        const glm::vec3 centre = rayAt(*camera, {0.5f, 0.5f}, aspect).direction;
        EXPECT_NEAR(angleBetween(rayAt(*camera, {0.5f, 0.0f}, aspect).direction, centre), half, 1e-5f);
        EXPECT_NEAR(angleBetween(rayAt(*camera, {0.5f, 1.0f}, aspect).direction, centre), half, 1e-5f);
        EXPECT_NEAR(std::tan(angleBetween(rayAt(*camera, {1.0f, 0.5f}, aspect).direction, centre)),
                    aspect * std::tan(half), 1e-5f);
    }
    {
        const auto camera = make<Camera>(R"({"type": "perspective", "fov": 60, "fov_axis": "x"})");
        const glm::vec3 centre = rayAt(*camera, {0.5f, 0.5f}, aspect).direction;
        EXPECT_NEAR(angleBetween(rayAt(*camera, {0.0f, 0.5f}, aspect).direction, centre), half, 1e-5f);
        EXPECT_NEAR(angleBetween(rayAt(*camera, {1.0f, 0.5f}, aspect).direction, centre), half, 1e-5f);
        EXPECT_NEAR(std::tan(angleBetween(rayAt(*camera, {0.5f, 0.0f}, aspect).direction, centre)),
                    std::tan(half) / aspect, 1e-5f);
    }
    {
        const auto camera = make<Camera>(R"({"type": "perspective", "fov": 60, "fov_axis": "diagonal"})");
        const glm::vec3 centre = rayAt(*camera, {0.5f, 0.5f}, aspect).direction;
        EXPECT_NEAR(angleBetween(rayAt(*camera, {0.0f, 0.0f}, aspect).direction, centre), half, 1e-5f);
        EXPECT_NEAR(angleBetween(rayAt(*camera, {1.0f, 1.0f}, aspect).direction, centre), half, 1e-5f);
    }
}

TEST(PerspectiveCamera, UpVectorSetsTheRoll) {
    // Looking down -z with +x as up: the top of the image is +x.
    const auto camera = make<Camera>(R"({"type": "perspective", "up": [1, 0, 0]})");
    const glm::vec3 top = rayAt(*camera, {0.5f, 0.0f}, 1.0f).direction;
    EXPECT_GT(top.x, 0.1f);
    EXPECT_NEAR(top.y, 0.0f, 1e-6f);
    // An up vector not perpendicular to the view still only sets the roll.
    const auto tilted = make<Camera>(R"({"type": "perspective", "up": [0, 1, 1]})");
    EXPECT_NEAR(glm::distance(rayAt(*tilted, {0.5f, 0.0f}, 1.0f).direction,
                              rayAt(*make<Camera>(R"({"type": "perspective"})"), {0.5f, 0.0f}, 1.0f).direction),
                0.0f, 1e-6f);
}

TEST(PerspectiveCamera, ThinLensFocusesOnThePlaneOfFocus) {
    const auto camera = make<Camera>(
        R"({"type": "perspective", "from": [0, 0, 0], "to": [0, 0, -1], "aperture_radius": 0.1, "focus_distance": 4})");
    Rng rng(3);
    for (glm::vec2 film : {glm::vec2(0.5f), glm::vec2(0.1f, 0.8f)}) {
        const Ray pinhole = rayAt(*camera, film, 1.0f, {0.5f, 0.5f});  // the lens centre
        EXPECT_EQ(pinhole.origin, glm::vec3(0.0f));
        const glm::vec3 focus = pinhole.origin + (4.0f / -pinhole.direction.z) * pinhole.direction;
        float spread = 0.0f;
        for (int i = 0; i < 100; ++i) {
            const Ray ray = rayAt(*camera, film, 1.0f, rng.next2D());
            EXPECT_NEAR(glm::length(ray.direction), 1.0f, 1e-6f);
            EXPECT_NEAR(ray.origin.z, 0.0f, 1e-6f);
            EXPECT_LE(glm::length(glm::vec2(ray.origin)), 0.1f + 1e-6f);
            spread = std::max(spread, glm::length(glm::vec2(ray.origin)));
            // Every ray through the lens meets the pinhole ray at the plane z = -4.
            const glm::vec3 p = ray.origin + ((-4.0f - ray.origin.z) / ray.direction.z) * ray.direction;
            EXPECT_NEAR(glm::distance(p, focus), 0.0f, 1e-4f);
        }
        EXPECT_GT(spread, 0.05f);
    }
}

TEST(PerspectiveCamera, FocusDistanceDefaultsToTheTarget) {
    const auto camera =
        make<Camera>(R"({"type": "perspective", "from": [0, 0, 0], "to": [0, 0, -3], "aperture_radius": 0.5})");
    const Ray ray = rayAt(*camera, {0.5f, 0.5f}, 1.0f, {0.9f, 0.2f});
    const glm::vec3 p = ray.origin + ((-3.0f - ray.origin.z) / ray.direction.z) * ray.direction;
    EXPECT_NEAR(glm::distance(p, glm::vec3(0, 0, -3)), 0.0f, 1e-5f);
}

TEST(PerspectiveCamera, PixelSpreadAngleMatchesNeighbouringRays) {
    const auto camera = make<Camera>(R"({"type": "perspective", "fov": 50})");
    const int width = 640, height = 480;
    const float aspect = float(width) / float(height);
    const float step = 1.0f / float(height);
    const float measured =
        angleBetween(rayAt(*camera, {0.5f, 0.5f - 0.5f * step}, aspect).direction,
                     rayAt(*camera, {0.5f, 0.5f + 0.5f * step}, aspect).direction);
    EXPECT_NEAR(camera->pixelSpreadAngle(width, height), measured, 1e-3f * measured);

    // Horizontal fov: the angle depends on the aspect ratio, which only the width gives.
    const auto horizontal = make<Camera>(R"({"type": "perspective", "fov": 50, "fov_axis": "x"})");
    const float measuredX =
        angleBetween(rayAt(*horizontal, {0.5f, 0.5f - 0.5f * step}, aspect).direction,
                     rayAt(*horizontal, {0.5f, 0.5f + 0.5f * step}, aspect).direction);
    EXPECT_NEAR(horizontal->pixelSpreadAngle(width, height), measuredX, 1e-3f * measuredX);
    EXPECT_EQ(camera->pixelWidth(height), 0.0f);
}

TEST(PerspectiveCamera, DegenerateViewsAreErrorsAtTheKey) {
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "from": [1, 1, 1], "to": [1, 1, 1]})"); }),
                    "test.to");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "up": [0, 0, 2]})"); }), "test.up");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "up": [0, 0, 0]})"); }), "test.up");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "fov": 180})"); }), "test.fov");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "fov": 0})"); }), "test.fov");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "fov_axis": "z"})"); }), "fov_axis");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "aperture_radius": -1})"); }),
                    "aperture_radius");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "perspective", "fvo": 30})"); }), "fvo");
}

TEST(OrthographicCamera, ParallelRaysOverTheImageHeight) {
    const auto camera = make<Camera>(R"({"type": "orthographic", "from": [0, 0, 10], "to": [0, 0, 0], "height": 4})");
    const float aspect = 2.0f;
    const Ray centre = rayAt(*camera, {0.5f, 0.5f}, aspect);
    EXPECT_EQ(centre.origin, glm::vec3(0, 0, 10));
    EXPECT_EQ(centre.direction, glm::vec3(0, 0, -1));
    const Ray topLeft = rayAt(*camera, {0.0f, 0.0f}, aspect);
    EXPECT_NEAR(glm::distance(topLeft.origin, glm::vec3(-4, 2, 10)), 0.0f, 1e-6f);
    EXPECT_EQ(topLeft.direction, centre.direction);
    const Ray bottomRight = rayAt(*camera, {1.0f, 1.0f}, aspect);
    EXPECT_NEAR(glm::distance(bottomRight.origin, glm::vec3(4, -2, 10)), 0.0f, 1e-6f);
    EXPECT_EQ(camera->pixelSpreadAngle(100, 100), 0.0f);
    EXPECT_FLOAT_EQ(camera->pixelWidth(100), 0.04f);
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "orthographic", "height": 0})"); }), "test.height");
    EXPECT_CONTAINS(sceneErrorOf([] { make<Camera>(R"({"type": "orthographic", "to": [0, 0, 5]})"); }), "test.to");
}

// Particles whose radius and colour run over their lives, rendered by the ray tracer: each
// sphere's projected area (from an orthographic camera: pi r^2) and colour in the image are
// those its age gives, computed here from the scene's numbers. The spheres glow (an emissive
// material, radiance 1, over a black environment), so a pixel's value is the particle's colour
// times the share of the pixel it covers.

#include "render_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

// One particle a step (0.1 s) from the origin along +x at 10 m/s, without gravity: at 0.5 s,
// five particles of ages 0.1 .. 0.5 s sit at x = 1 .. 5 m. Over a life of 1 s the radius runs
// from 0.1 to 0.4 m and the colour from red to blue.
const std::string kScene = R"({"version": 1,
  "render": {"width": 240, "height": 80, "spp": 16},
  "geometries": {"sparks": {"type": "particles", "rate": 10, "time_step": 0.1, "speed": 10, "spread": 0,
                            "direction": [1, 0, 0], "gravity": [0, 0, 0], "lifetime": 1,
                            "radius": 0.1, "end_radius": 0.4, "color": [1, 0, 0], "end_color": [0, 0, 1]}},
  "materials": {"glow": {"type": "emissive", "radiance": 1}},
  "cameras": [{"name": "top", "type": "orthographic", "from": [3, 0, 5], "to": [3, 0, 0], "height": 2}],
  "environment": {"type": "constant", "radiance": 0},
  "nodes": [{"name": "sparks", "geometry": "sparks", "material": "glow"}]})";

TEST(ParticleRender, EachSpheresProjectedAreaAndColourAreThoseOfItsAge) {
    const auto scene = engine_test::loadSceneText(kScene, "particle-looks");
    const engine::RenderResult result = engine_test::renderScene(*scene, scene->settings, {}, false, 1, 0.5);
    const engine::Image& image = result.color;
    const double pixel = 2.0 / 80.0;  // metres per pixel: the image is 6 x 2 m
    for (int k = 1; k <= 5; ++k) {
        const double age = 0.1 * k, life = age / 1.0;
        const double radius = 0.1 + life * (0.4 - 0.1);
        const glm::dvec3 color(1.0 - life, 0.0, life);
        // The pixels within 0.5 m of the sphere's centre (x = k m): spheres are 1 m apart and
        // at most 0.25 m in radius here, so these see one sphere.
        glm::dvec3 sum(0.0);
        const int column = int(std::lround(double(k) / pixel));
        for (int y = 0; y < image.height; ++y)
            for (int x = column - 20; x <= column + 20; ++x)
                for (int c = 0; c < 3; ++c) sum[c] += image.pixels[(std::size_t(y) * image.width + x) * image.channels + c];
        // The colour has r + g + b = 1, so the sum over the pixels is the area covered in pixels.
        const double area = (sum.r + sum.g + sum.b) * pixel * pixel;
        EXPECT_NEAR(area, 3.14159265 * radius * radius, 0.03 * 3.14159265 * radius * radius) << "particle aged " << age;
        const glm::dvec3 measured = sum / (sum.r + sum.g + sum.b);
        EXPECT_NEAR(measured.r, color.r, 1e-3) << "particle aged " << age;
        EXPECT_NEAR(measured.g, 0.0, 1e-6);
        EXPECT_NEAR(measured.b, color.b, 1e-3) << "particle aged " << age;
    }
}

}  // namespace

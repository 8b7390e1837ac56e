// Beier–Neely warping and morphing: identity and translated lines are exact, the morph's ends
// are its two images, and the weights (a, b, p) and the single-line transform follow the
// paper's formulas.

#include "anim2d_test_support.h"

#include <anim2d/morph.h>

#include <gtest/gtest.h>

namespace {

using anim2d::FeatureLine;
using anim2d::FeatureLineSet;
using anim2d::LinePair;
using anim2dtest::testImage;

const FeatureLine kEyeLine{{61.3, 80.7}, {118.2, 77.9}};
const FeatureLine kNoseLine{{120.5, 100.0}, {131.0, 150.25}};
const FeatureLine kChinLine{{90.0, 200.0}, {170.0, 210.0}};

FeatureLine shifted(const FeatureLine& line, glm::dvec2 by) { return {line.p + by, line.q + by}; }

TEST(FeatureLineWarp, IdentityLinesReproduceTheImageExactly) {
    const engine::Image camera = testImage("camera_256.png");
    const FeatureLineSet identity{{{kEyeLine, kEyeLine}, {kNoseLine, kNoseLine}, {kChinLine, kChinLine}}, {}};
    EXPECT_EQ(anim2d::warpImage(camera, identity).pixels, camera.pixels);
    // The morph of an image with itself along unmoved lines is that image at every t.
    const anim2d::Morph morph(camera, camera, identity);
    EXPECT_EQ(morph.frame(0.37).pixels, camera.pixels);
}

TEST(FeatureLineWarp, ATranslatedLinePairTranslatesTheImage) {
    const engine::Image camera = testImage("camera_256.png");
    const glm::ivec2 shift(7, -4);
    // Integer endpoints, so that the translated line is exactly representable.
    const FeatureLine line{{40.0, 60.0}, {200.0, 90.0}};
    const engine::Image warped = anim2d::warpImage(camera, {{{line, shifted(line, glm::dvec2(shift))}}, {}});
    int compared = 0;
    for (int y = 0; y < camera.height; ++y) {
        for (int x = 0; x < camera.width; ++x) {
            const glm::ivec2 from = glm::ivec2(x, y) - shift;
            if (from.x < 0 || from.y < 0 || from.x >= camera.width || from.y >= camera.height) continue;
            ASSERT_EQ(warped.at(x, y)[0], camera.at(from.x, from.y)[0]) << "pixel " << x << ", " << y;
            ++compared;
        }
    }
    EXPECT_EQ(compared, (256 - 7) * (256 - 4));
}

TEST(Morph, ItsEndsAreTheTwoImages) {
    const engine::Image camera = testImage("camera_256.png"), astronaut = testImage("astronaut_256.png");
    const FeatureLineSet lines{{{kEyeLine, shifted(kEyeLine, {5.0, 3.0})}, {kChinLine, kNoseLine}}, {}};
    const anim2d::Morph morph(camera, astronaut, lines);
    EXPECT_EQ(morph.frame(0.0).pixels, camera.pixels);
    EXPECT_EQ(morph.frame(1.0).pixels, astronaut.pixels);
    const engine::Image middle = morph.frame(0.5);
    EXPECT_NE(middle.pixels, camera.pixels);
    EXPECT_NE(middle.pixels, astronaut.pixels);
}

TEST(Morph, HalfwayAlongATranslationBlendsBothHalfShifts) {
    const engine::Image camera = testImage("camera_256.png");
    const FeatureLine line{{30.0, 50.0}, {220.0, 40.0}};
    const glm::ivec2 halfShift(3, -2);
    const anim2d::Morph morph(camera, camera, {{{line, shifted(line, 2.0 * glm::dvec2(halfShift))}}, {}});
    const engine::Image middle = morph.frame(0.5);
    // The lines meet halfway: the first image comes from half a shift back, the second from
    // half a shift on, and the two are dissolved half and half.
    for (int y = 8; y < camera.height - 8; y += 3) {
        for (int x = 8; x < camera.width - 8; x += 3) {
            const float back = camera.at(x - halfShift.x, y - halfShift.y)[0], on = camera.at(x + halfShift.x, y + halfShift.y)[0];
            ASSERT_NEAR(middle.at(x, y)[0], 0.5f * back + 0.5f * on, 1e-6f) << "pixel " << x << ", " << y;
        }
    }
}

TEST(FeatureLineWarp, OneLineRotatesAndStretchesAlongItselfButKeepsDistancesFromIt) {
    // The built image's line is the sampled one turned a quarter and made twice as long. By
    // the paper, u scales with the line and v stays in pixels.
    const FeatureLine sampled{{0.0, 0.0}, {10.0, 0.0}}, built{{0.0, 0.0}, {0.0, 20.0}};
    anim2d::DisplacementField field({-6.0, 8.0}, {});
    field.add(built, sampled);
    // u = (-6, 8).(0, 20) / 400 = 0.4; the built line's unit normal is (-1, 0), so v = 6;
    // X' = 0.4 (10, 0) + 6 (0, 1).
    const glm::dvec2 point = field.sampledPoint();
    EXPECT_NEAR(point.x, 4.0, 1e-12);
    EXPECT_NEAR(point.y, 6.0, 1e-12);
}

// Two horizontal lines moved in opposite directions, their displacements (+4, 0) and (-4, 0)
// averaged at a point with the weight (length^p / (a + distance))^b of each.
glm::dvec2 averagedDisplacement(glm::dvec2 point, const anim2d::LineWeights& weights) {
    const FeatureLine longLine{{0.0, 0.0}, {20.0, 0.0}}, shortLine{{0.0, 10.0}, {10.0, 10.0}};
    anim2d::DisplacementField field(point, weights);
    field.add(longLine, shifted(longLine, {4.0, 0.0}));
    field.add(shortLine, shifted(shortLine, {-4.0, 0.0}));
    return field.sampledPoint() - point;
}

TEST(FeatureLineWarp, WeightsFollowThePaper) {
    // (5, 5) is 5 pixels from both lines (20 and 10 long).
    const auto expected = [](double a, double b, double p, double distanceLong, double distanceShort) {
        const double wLong = std::pow(std::pow(20.0, p) / (a + distanceLong), b);
        const double wShort = std::pow(std::pow(10.0, p) / (a + distanceShort), b);
        return (4.0 * wLong - 4.0 * wShort) / (wLong + wShort);
    };
    EXPECT_NEAR(averagedDisplacement({5.0, 5.0}, {1.0, 0.0, 1.0}).x, 0.0, 1e-12);  // b = 0: every line alike
    EXPECT_NEAR(averagedDisplacement({5.0, 5.0}, {1.0, 1.0, 0.0}).x, 0.0, 1e-12);  // p = 0: length does not count
    EXPECT_NEAR(averagedDisplacement({5.0, 5.0}, {1.0, 1.0, 1.0}).x, 4.0 / 3.0, 1e-12);  // the long line twice as strong
    EXPECT_NEAR(averagedDisplacement({5.0, 5.0}, {0.5, 2.0, 0.5}).x, expected(0.5, 2.0, 0.5, 5.0, 5.0), 1e-12);
    // On the long line, a small a lets it dominate; past its end the distance is to the endpoint.
    EXPECT_NEAR(averagedDisplacement({8.0, 0.0}, {0.01, 2.0, 0.0}).x, expected(0.01, 2.0, 0.0, 0.0, 10.0), 1e-12);
    EXPECT_GT(averagedDisplacement({8.0, 0.0}, {0.01, 2.0, 0.0}).x, 3.99);
    EXPECT_NEAR(averagedDisplacement({-3.0, 4.0}, {1.0, 2.0, 0.5}).x, expected(1.0, 2.0, 0.5, 5.0, std::hypot(3.0, 6.0)), 1e-12);
    EXPECT_NEAR(averagedDisplacement({-3.0, 4.0}, {1.0, 2.0, 0.5}).y, 0.0, 1e-12);
}

TEST(Morph, RefusesImagesOfDifferentSizesAndLinesWithoutLength) {
    const engine::Image camera = testImage("camera_256.png");
    const engine::Image small = anim2dtest::makeImage(8, 8, 1, [](int, int, int) { return 0.5f; });
    EXPECT_NE(anim2dtest::errorOf([&] { anim2d::Morph(camera, small, {}); }).find("same size"), std::string::npos);
    const FeatureLine point{{3.0, 3.0}, {3.0, 3.0}};
    EXPECT_NE(anim2dtest::errorOf([&] { anim2d::Morph(camera, camera, {{{point, kEyeLine}}, {}}); }).find("zero length"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Line files

TEST(FeatureLineFile, ReadsLinesAndWeights) {
    const auto folder = anim2dtest::testFolder();
    const auto file = anim2dtest::writeText(folder / "lines.json", R"({"a": 0.5, "b": 1.5, "p": 0.25,
  "lines": [{"source": [1, 2, 3, 4], "target": [5, 6, 7, 8.5]}]})");
    const FeatureLineSet lines = anim2d::readFeatureLines(file);
    ASSERT_EQ(lines.pairs.size(), 1u);
    EXPECT_EQ(lines.pairs[0].source.p, glm::dvec2(1, 2));
    EXPECT_EQ(lines.pairs[0].target.q, glm::dvec2(7, 8.5));
    EXPECT_EQ(lines.weights.a, 0.5);
    EXPECT_EQ(lines.weights.b, 1.5);
    EXPECT_EQ(lines.weights.p, 0.25);
}

TEST(FeatureLineFile, ErrorsNameTheFileLineColumnAndKey) {
    const auto folder = anim2dtest::testFolder();
    const auto read = [&](const std::string& name, const std::string& text) {
        const auto file = anim2dtest::writeText(folder / name, text);
        return anim2dtest::errorOf([&] { anim2d::readFeatureLines(file); });
    };
    const std::string zero = read("zero.json", "{\"lines\": [\n  {\"source\": [1, 2, 3, 4],\n   \"target\": [5, 5, 5, 5]}]}");
    EXPECT_NE(zero.find("zero.json:3:14: lines[0].target:"), std::string::npos) << zero;
    EXPECT_NE(zero.find("same point"), std::string::npos) << zero;
    const std::string typo = read("typo.json", "{\"lines\": [],\n \"weight\": 2}");
    EXPECT_NE(typo.find("typo.json:2:2: weight:"), std::string::npos) << typo;
    const std::string missing = read("missing.json", "{\"a\": 1}");
    EXPECT_NE(missing.find("missing.json:1:1: lines:"), std::string::npos) << missing;
    const std::string shape = read("shape.json", "{\"lines\": [{\"source\": [1, 2, 3], \"target\": [1, 2, 3, 4]}]}");
    EXPECT_NE(shape.find("shape.json:1:23: lines[0].source:"), std::string::npos) << shape;
    const std::string weight = read("weight.json", "{\"a\": 0, \"lines\": []}");
    EXPECT_NE(weight.find("weight.json:1:7: a:"), std::string::npos) << weight;
    const std::string syntax = read("syntax.json", "{\"lines\": [\n}");
    EXPECT_NE(syntax.find("syntax.json:2:1"), std::string::npos) << syntax;
}

}  // namespace

// The spatial grouping of CSG operands (docs/csg.md, "Grouping the operands"): the order in
// which operands are written changes neither the tree's answers nor a rendered image, a root
// union's front-to-back nearest hit agrees with the full span evaluation (and reports no
// surface inside another part), the distance bound's skipping of far operands is exact, and a
// 10,000-part union loads and renders.

#include "render_support.h"

#include <csg/csg_shape.h>
#include <csg/parse.h>
#include <csg/solid.h>

#include <engine/document.h>
#include <engine/properties.h>
#include <engine/registry.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using csg::Operation;
using csg::Primitive;
using csg::Solid;
using glm::dvec3;

// ---- scene text: shuffled operands -----------------------------------------------------

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

// The JSON text of a value, with the operands of every CSG operation shuffled by `random` if it
// is not null (a difference keeps the solid it cuts first). Numbers are written with 17 digits, so they read back exact.
std::string shuffledJson(const engine::Value& value, std::mt19937* random) {
    switch (value.kind()) {
        case engine::Value::Kind::Null: return "null";
        case engine::Value::Kind::Bool: return value.asBool() ? "true" : "false";
        case engine::Value::Kind::Number: {
            char text[32];
            std::snprintf(text, sizeof text, "%.17g", value.asNumber());
            return text;
        }
        case engine::Value::Kind::String: return quoted(value.asString());
        case engine::Value::Kind::Array: {
            std::string out = "[";
            for (const engine::Value& item : value.items()) out += (out.size() > 1 ? "," : "") + shuffledJson(item, random);
            return out + "]";
        }
        case engine::Value::Kind::Object: break;
    }
    const engine::Value* op = value.find("op");
    std::string out = "{";
    for (const auto& [key, member] : value.members()) {
        out += (out.size() > 1 ? "," : "") + quoted(key) + ":";
        if (key != "operands" || !op) {
            out += shuffledJson(member, random);
            continue;
        }
        std::vector<std::string> operands;
        for (const engine::Value& operand : member.items()) operands.push_back(shuffledJson(operand, random));
        const bool difference = op->isString() && op->asString() == "difference";
        if (random) std::shuffle(operands.begin() + (difference ? 1 : 0), operands.end(), *random);
        out += "[";
        for (std::size_t i = 0; i < operands.size(); ++i) out += (i ? "," : "") + operands[i];
        out += "]";
    }
    return out + "}";
}

class CsgGoldenShuffle : public testing::TestWithParam<std::string> {};

TEST_P(CsgGoldenShuffle, ShuffledOperandsRenderTheSameImageBitForBit) {
    const std::filesystem::path file = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "golden" / (GetParam() + ".json");
    std::ifstream stream(file);
    std::stringstream text;
    text << stream.rdbuf();
    const engine::Value document = engine::parseJson(text.str(), file.string());
    const std::string written = shuffledJson(document, nullptr);  // re-serialised as it was
    std::mt19937 random(2);
    const std::string shuffled = shuffledJson(document, &random);
    ASSERT_NE(shuffled, written) << "the shuffle must reorder some operands to mean anything";

    auto render = [&](const std::string& scene, const std::string& name) {
        const auto loaded = engine_test::loadSceneText(scene, GetParam() + "-" + name);
        engine::RenderSettings settings = loaded->settings;
        settings.samplesPerPixel = 1;  // one sample: the image need not converge, only match
        return engine_test::renderScene(*loaded, settings, {engine::Aov::Normal, engine::Aov::Albedo}, true);
    };
    const engine::RenderResult a = render(written, "written");
    const engine::RenderResult b = render(shuffled, "shuffled");
    EXPECT_GT(engine_test::channelMean(a.mask, 0), 0.05);
    EXPECT_TRUE(a.color.pixels == b.color.pixels);
    EXPECT_TRUE(a.mask.pixels == b.mask.pixels);
    ASSERT_EQ(a.aovs.size(), b.aovs.size());
    for (std::size_t i = 0; i < a.aovs.size(); ++i) EXPECT_TRUE(a.aovs[i].second.pixels == b.aovs[i].second.pixels) << i;
}

INSTANTIATE_TEST_SUITE_P(GoldenScenes, CsgGoldenShuffle, testing::Values("csg-notes", "csg-machined-part", "csg-glass-lens"));

// ---- the tree -------------------------------------------------------------------------

struct Ball {
    dvec3 centre;
    double radius;
};

std::vector<Ball> randomBalls(int count, double side, double radius, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> place(-0.5 * side, 0.5 * side), size(0.5 * radius, radius);
    std::vector<Ball> balls;
    for (int i = 0; i < count; ++i) balls.push_back({{place(random), place(random), place(random)}, size(random)});
    return balls;
}

// The union of the balls, each minus a box over its upper corner, added in the given order.
void addParts(Solid& solid, const std::vector<Ball>& balls, const std::vector<std::size_t>& order, bool cutCorners) {
    std::vector<std::uint32_t> parts;
    for (const std::size_t i : order) {
        csg::Affine at;
        at.translation = balls[i].centre;
        std::uint32_t part = solid.addLeaf(Primitive::sphere(balls[i].radius), at);
        if (cutCorners) {
            csg::Affine corner;
            corner.translation = balls[i].centre + dvec3(0.5 * balls[i].radius);
            part = solid.addOperation(Operation::Difference, part, solid.addLeaf(Primitive::box(dvec3(balls[i].radius)), corner));
        }
        parts.push_back(part);
    }
    solid.finalize(solid.addOperation(Operation::Union, parts));
}

std::vector<std::size_t> identityOrder(std::size_t n) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    return order;
}

struct ProbeRay {
    dvec3 o, d;
};

// Rays from outside the cube of the given side through it, and rays starting inside it.
std::vector<ProbeRay> randomRays(int count, double side, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<ProbeRay> rays;
    for (int i = 0; i < count; ++i) {
        const dvec3 target(0.5 * side * unit(random), 0.5 * side * unit(random), 0.5 * side * unit(random));
        dvec3 d(unit(random), unit(random), unit(random));
        if (glm::length(d) < 1e-3) d = {1, 0, 0};
        d = glm::normalize(d);
        rays.push_back({i % 2 ? target : target - 2.0 * side * d, d});
    }
    return rays;
}

TEST(CsgGrouping, OperandOrderChangesNoAnswer) {
    const std::vector<Ball> balls = randomBalls(300, 8.0, 0.9, 7);
    std::vector<std::size_t> shuffled = identityOrder(balls.size());
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
    Solid written, reordered;
    addParts(written, balls, identityOrder(balls.size()), true);
    addParts(reordered, balls, shuffled, true);
    EXPECT_EQ(written.depth(), reordered.depth());
    EXPECT_LE(written.depth(), 12u);  // ceil(log2 300) = 9 levels of grouping, then the part's own two
    csg::Workspace wa, wb;
    for (const ProbeRay& ray : randomRays(400, 8.0, 11)) {
        const auto a = written.spans(ray.o, ray.d, 0.0, 100.0, wa);
        const auto b = reordered.spans(ray.o, ray.d, 0.0, 100.0, wb);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].enter.t, b[i].enter.t);
            EXPECT_EQ(a[i].exit.t, b[i].exit.t);
        }
        csg::SurfaceHit ha, hb;
        ASSERT_EQ(written.firstHit(ray.o, ray.d, 0.0, 100.0, wa, ha), reordered.firstHit(ray.o, ray.d, 0.0, 100.0, wb, hb));
        EXPECT_EQ(ha.t, hb.t);
        EXPECT_EQ(ha.normal, hb.normal);
        EXPECT_EQ(ha.uv, hb.uv);
        EXPECT_EQ(written.distanceBound(ray.o), reordered.distanceBound(ray.o));
        EXPECT_EQ(written.contains(ray.o), reordered.contains(ray.o));
    }
}

TEST(CsgGrouping, RootUnionFrontToBackAgreesWithTheFullSpansAndHidesInnerSurfaces) {
    // Densely overlapping parts: most part surfaces lie inside other parts, and half the rays
    // start inside the solid.
    const std::vector<Ball> balls = randomBalls(200, 4.0, 0.9, 5);
    Solid solid;
    addParts(solid, balls, identityOrder(balls.size()), true);
    csg::Workspace workspace;
    int hits = 0;
    for (const ProbeRay& ray : randomRays(1000, 4.0, 13)) {
        const double near = solid.selfHitDistance();
        double expected = -1.0;
        for (const csg::Span& span : solid.spans(ray.o, ray.d, 0.0, 100.0, workspace)) {
            for (const csg::Boundary* b : {&span.enter, &span.exit})
                if (expected < 0.0 && b->isSurface() && b->t > near) expected = b->t;
        }
        csg::SurfaceHit hit;
        const bool found = solid.firstHit(ray.o, ray.d, 0.0, 100.0, workspace, hit);
        ASSERT_EQ(found, expected >= 0.0) << "ray from " << ray.o.x << " " << ray.o.y << " " << ray.o.z;
        if (!found) continue;
        ++hits;
        EXPECT_NEAR(hit.t, expected, 1e-9);
        // The hit is on the boundary: inside just before it and outside just after, or the reverse.
        const dvec3 p = ray.o + hit.t * ray.d;
        EXPECT_NE(solid.contains(p - 1e-6 * ray.d), solid.contains(p + 1e-6 * ray.d));
    }
    EXPECT_GT(hits, 500);

    // A ball inside a bigger one: a ray from the centre leaves through the big one only.
    Solid nested;
    const std::uint32_t parts[] = {nested.addLeaf(Primitive::sphere(2.0), {}), nested.addLeaf(Primitive::sphere(0.5), {})};
    nested.finalize(nested.addOperation(Operation::Union, parts));
    csg::SurfaceHit hit;
    ASSERT_TRUE(nested.firstHit({0, 0, 0}, {1, 0, 0}, 0.0, 10.0, workspace, hit));
    EXPECT_NEAR(hit.t, 2.0, 1e-12);
}

TEST(CsgGrouping, OcclusionAgreesWithIntersectionOnRootUnionsAndDifferences) {
    // CsgShape::occluded takes the first crossing without its normal and uv; it must answer
    // what intersect() accepts, for rays from outside and inside and ends before and after
    // the first crossing.
    const std::vector<Ball> balls = randomBalls(200, 4.0, 0.9, 5);
    auto assembly = std::make_shared<Solid>();
    addParts(*assembly, balls, identityOrder(balls.size()), true);
    auto plate = std::make_shared<Solid>();
    std::vector<std::uint32_t> operands{plate->addLeaf(Primitive::box({4.0, 0.5, 4.0}), {})};
    for (const Ball& ball : randomBalls(60, 4.0, 0.4, 17)) {
        csg::Affine at;
        at.translation = {ball.centre.x, 0.0, ball.centre.z};
        operands.push_back(plate->addLeaf(Primitive::cylinder(ball.radius, 1.0), at));
    }
    plate->finalize(plate->addOperation(Operation::Difference, operands));
    for (const std::shared_ptr<Solid>& solid : {assembly, plate}) {
        csg::ParsedSolid parsed;
        parsed.solid = solid;
        parsed.materials = {nullptr};
        parsed.materialNames = {""};
        const csg::CsgShape shape(std::move(parsed));
        std::mt19937 random(23);
        std::uniform_real_distribution<float> length(0.5f, 8.0f);
        int occluded = 0, clear = 0;
        for (const ProbeRay& probe : randomRays(2000, 4.0, 19)) {
            const engine::Ray ray{glm::vec3(probe.o), glm::vec3(probe.d), 1e-4f, length(random), 0.0f};
            engine::ShapeHit hit;
            const bool hits = shape.intersect(ray, 0, hit);
            ASSERT_EQ(shape.occluded(ray, 0), hits);
            ++(hits ? occluded : clear);
        }
        EXPECT_GT(occluded, 200);
        EXPECT_GT(clear, 200);
    }
}

TEST(CsgGrouping, DistanceBoundOfAUnionOfBallsIsTheNearestBall) {
    // Skipping far operands must not change the value: for balls the bound is exact, so the
    // union's value is the smallest ball's wherever the point is.
    const std::vector<Ball> balls = randomBalls(500, 10.0, 0.6, 9);
    Solid solid;
    addParts(solid, balls, identityOrder(balls.size()), false);
    for (const ProbeRay& ray : randomRays(500, 12.0, 17)) {
        double nearest = csg::kInf;
        for (const Ball& ball : balls) nearest = std::min(nearest, glm::length(ray.o - ball.centre) - ball.radius);
        EXPECT_NEAR(solid.distanceBound(ray.o), nearest, 1e-12);
    }
}

TEST(CsgGrouping, TenThousandPartUnionLoadsAndRenders) {
    // Parts of one sphere each: the scene file's parsing, not the CSG, dominates the time.
    const std::vector<Ball> balls = randomBalls(10000, 40.0, 1.0, 21);
    std::string parts;
    for (const Ball& b : balls) {
        char part[160];
        std::snprintf(part, sizeof part, R"(%s{"type": "sphere", "radius": %.5f, "translate": [%.5f, %.5f, %.5f]})",
                      parts.empty() ? "" : ",", b.radius, b.centre.x, b.centre.y, b.centre.z);
        parts += part;
    }
    const auto scene = engine_test::loadSceneText(R"({
      "version": 1,
      "render": {"width": 48, "height": 48, "spp": 1, "integrator": "normals"},
      "geometries": {"parts": {"type": "csg", "solid": {"op": "union", "operands": [)" + parts + R"(]}}},
      "cameras": [{"name": "main", "type": "orthographic", "from": [0, 0, 60], "to": [0, 0, 0], "height": 44}],
      "nodes": [{"name": "parts", "geometry": "parts"}]
    })", "csg_ten_thousand_parts");
    const engine::RenderResult result = engine_test::renderScene(*scene, scene->settings, {}, true);
    // 10,000 balls of radius 0.5 to 1 in a 40-unit cube cover most lines of sight through it.
    EXPECT_GT(engine_test::channelMean(result.mask, 0), 0.5);
    EXPECT_LT(engine_test::channelMean(result.mask, 0), 1.0);  // the corners of the view see past the cube
}

}  // namespace

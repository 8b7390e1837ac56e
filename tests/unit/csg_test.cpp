// CSG solids (plugins/csg): each primitive's spans against its analytic solution, the polynomial
// solver, spans against point classification on random rays, the hard cases (coincident and
// coplanar faces, tangent and grazing rays, rays starting on or inside a surface, tiny and huge
// scales, a 1000-node tree), normals and materials of cut faces, mass properties against exact
// values, tessellation, located errors for bad input, and rendering (a glass CSG lens).

#include "render_support.h"

#include <csg/csg_shape.h>
#include <csg/mass.h>
#include <csg/parse.h>
#include <csg/polynomial.h>
#include <csg/solid.h>
#include <csg/tessellate.h>

#include <engine/document.h>
#include <engine/image.h>
#include <engine/properties.h>
#include <engine/registry.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace {

using csg::Boundary;
using csg::Classification;
using csg::Operation;
using csg::Primitive;
using csg::Solid;
using csg::Span;
using glm::dvec3;


// A solid from the JSON of a "csg" geometry, read with inline materials only.
csg::ParsedSolid parse(std::string_view json) {
    static engine::Registry registry = [] {
        engine::Registry r;
        engine::registerBuiltinTypes(r);
        return r;
    }();
    engine::BasicHostServices services(registry);
    const engine::Properties properties(engine::parseJson(json, "test.json"), "geometry", {});
    csg::ParsedSolid parsed = csg::readSolid(properties, services);
    properties.checkAllUsed();
    return parsed;
}

// The diagnostic a bad solid produces.
engine::Diagnostic parseError(std::string_view json) {
    try {
        parse(json);
    } catch (const engine::SceneError& e) {
        EXPECT_EQ(e.diagnostics().size(), 1u) << e.what();
        return e.diagnostics().front();
    }
    ADD_FAILURE() << "no SceneError for " << json;
    return {};
}

Solid single(const Primitive& p, const csg::Affine& m = {}) {
    Solid s;
    s.finalize(s.addLeaf(p, m));
    return s;
}

std::vector<Span> spansOf(const Solid& s, dvec3 o, dvec3 d, double tMin = -1e30, double tMax = 1e30) {
    csg::Workspace ws;
    const auto spans = s.spans(o, d, tMin, tMax, ws);
    return {spans.begin(), spans.end()};
}

void expectSpans(const std::vector<Span>& spans, std::initializer_list<std::pair<double, double>> expected,
                 double eps = 1e-9) {
    ASSERT_EQ(spans.size(), expected.size());
    std::size_t i = 0;
    for (const auto& [a, b] : expected) {
        EXPECT_NEAR(spans[i].enter.t, a, eps) << "span " << i;
        EXPECT_NEAR(spans[i].exit.t, b, eps) << "span " << i;
        ++i;
    }
}

// ---- primitives ----------------------------------------------------------------------------

TEST(CsgPrimitives, SpansMatchAnalyticSolutions) {
    // Sphere r = 2, a ray at height 1 along x from x = -5: |x| <= sqrt(3).
    expectSpans(spansOf(single(Primitive::sphere(2)), {-5, 1, 0}, {1, 0, 0}), {{5 - std::sqrt(3.0), 5 + std::sqrt(3.0)}});
    // Unnormalized direction: t halves.
    expectSpans(spansOf(single(Primitive::sphere(2)), {-5, 1, 0}, {2, 0, 0}),
                {{(5 - std::sqrt(3.0)) / 2, (5 + std::sqrt(3.0)) / 2}});
    // Box 2 x 4 x 6 along a diagonal-free axis ray.
    expectSpans(spansOf(single(Primitive::box({2, 4, 6})), {0.5, -10, 2.9}, {0, 1, 0}), {{8, 12}});
    // Cylinder r = 1, h = 2 (|y| <= 1): along z at x = 0.6 -> |z| <= 0.8; along y -> the caps.
    expectSpans(spansOf(single(Primitive::cylinder(1, 2)), {0.6, 0.3, -3}, {0, 0, 1}), {{2.2, 3.8}});
    expectSpans(spansOf(single(Primitive::cylinder(1, 2)), {0.2, -4, 0.1}, {0, 1, 0}), {{3, 5}});
    // Cone from radius 1 at y = -1 to 0 at y = 1: at y = 0 the radius is 0.5.
    expectSpans(spansOf(single(Primitive::cone(1, 0, 2)), {-3, 0, 0}, {1, 0, 0}), {{2.5, 3.5}});
    // Truncated cone 1 -> 0.5: at y = 0.5 the radius is 0.625.
    expectSpans(spansOf(single(Primitive::cone(1, 0.5, 2)), {0, 0.5, -2}, {0, 0, 1}), {{2 - 0.625, 2.625}});
    // Torus R = 2, r = 0.5 along x through the centre: two spans.
    expectSpans(spansOf(single(Primitive::torus(2, 0.5)), {-4, 0, 0}, {1, 0, 0}), {{1.5, 2.5}, {5.5, 6.5}});
    // ... and at height 0.3 the tube's half-width is 0.4.
    expectSpans(spansOf(single(Primitive::torus(2, 0.5)), {-4, 0.3, 0}, {1, 0, 0}), {{1.6, 2.4}, {5.6, 6.4}});
    // Half-space y <= 0: one open end, which carries no surface.
    Span half[2];
    ASSERT_EQ(csg::primitiveSpans(Primitive::halfSpace(), {0, 3, 0}, {0, -1, 0}, half), 1);
    EXPECT_NEAR(half[0].enter.t, 3.0, 1e-12);
    EXPECT_TRUE(half[0].enter.isSurface());
    EXPECT_FALSE(half[0].exit.isSurface());
    EXPECT_TRUE(std::isinf(half[0].exit.t));
}

TEST(CsgPrimitives, ExactVolumes) {
    EXPECT_NEAR(Primitive::sphere(2).volume(), 32.0 / 3.0 * std::numbers::pi, 1e-12);
    EXPECT_NEAR(Primitive::cone(1, 0, 3).volume(), std::numbers::pi, 1e-12);
    EXPECT_NEAR(Primitive::torus(2, 0.5).volume(), 2 * std::numbers::pi * std::numbers::pi * 2 * 0.25, 1e-12);
}

TEST(CsgPolynomial, RootsOfQuarticsIncludingCloseAndDoubleRoots) {
    // (x-1)(x-2)(x-3)(x-4) = x^4 - 10x^3 + 35x^2 - 50x + 24.
    const double c[5] = {24, -50, 35, -10, 1};
    double roots[4];
    ASSERT_EQ(csg::polynomialRoots(c, 4, -10, 10, roots), 4);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], i + 1, 1e-12);
    ASSERT_EQ(csg::polynomialRoots(c, 4, 1.5, 3.5, roots), 2);
    // Two roots 1e-7 apart: (x - 1)(x - 1 - 1e-7)(x^2 + 1).
    const double e = 1e-7;
    const double d[5] = {1 + e, -(2 + e), 2 + e, -(2 + e), 1};
    // Near-double roots are ill-conditioned (an error of eps / |f'|, about 1e-9 here), but both
    // are found and kept apart.
    ASSERT_EQ(csg::polynomialRoots(d, 4, -5, 5, roots), 2);
    EXPECT_NEAR(roots[0], 1.0, 1e-8);
    EXPECT_NEAR(roots[1], 1.0 + e, 1e-8);
    EXPECT_LT(roots[0], roots[1]);
    // A double root (a tangent) is reported once if it is exact, and not at all if the
    // polynomial only comes close to zero; never NaN.
    const double t[3] = {1, -2, 1};  // (x - 1)^2
    ASSERT_EQ(csg::polynomialRoots(t, 2, -5, 5, roots), 1);
    EXPECT_EQ(roots[0], 1.0);
    const double miss[3] = {1 + 1e-9, -2, 1};
    EXPECT_EQ(csg::polynomialRoots(miss, 2, -5, 5, roots), 0);
}

// ---- trees ---------------------------------------------------------------------------------

// The notes' tree: a box intersected with a sphere, minus three orthogonal cylinders.
const char* kNotesTree = R"({"solid": {"op": "difference", "operands": [
    {"op": "intersection", "operands": [{"type": "box", "size": 2}, {"type": "sphere", "radius": 1.35}]},
    {"op": "union", "operands": [
      {"type": "cylinder", "radius": 0.55, "height": 3},
      {"type": "cylinder", "radius": 0.55, "height": 3, "rotate": [90, 0, 0]},
      {"type": "cylinder", "radius": 0.55, "height": 3, "rotate": [0, 0, 90]}]}]}})";

// Every primitive kind, with rotations and a non-uniform scale.
const char* kEveryKind = R"({"solid": {"op": "difference", "operands": [
    {"op": "union", "operands": [
      {"type": "box", "size": [2, 1, 1.5], "rotate": [10, 20, 30]},
      {"type": "torus", "major_radius": 1.2, "minor_radius": 0.3, "rotate": [80, 0, 10], "translate": [0.3, 0, 0]},
      {"type": "cone", "radius": 0.6, "top_radius": 0.2, "height": 1.5, "translate": [0, 0.8, 0], "scale": [1, 1.5, 0.7]}]},
    {"type": "sphere", "radius": 0.5, "translate": [0.9, 0.3, 0.4]},
    {"type": "halfspace", "normal": [1, 1, 0], "offset": 0.9},
    {"type": "cylinder", "radius": 0.2, "height": 4, "rotate": [0, 0, 90]}]}})";

TEST(CsgSolid, SpansAgreeWithPointClassificationOnRandomRays) {
    for (const char* json : {kNotesTree, kEveryKind}) {
        const auto parsed = parse(json);
        const Solid& solid = *parsed.solid;
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        csg::Workspace ws;
        int insideSamples = 0;
        for (int ray = 0; ray < 400; ++ray) {
            // From a sphere of radius 3 around the solid towards a point near its middle.
            const dvec3 o = 3.0 * glm::normalize(dvec3(u(rng), u(rng), u(rng)));
            const dvec3 d = glm::normalize(0.7 * dvec3(u(rng), u(rng), u(rng)) - o);
            const auto spans = solid.spans(o, d, 0.0, 10.0, ws);
            for (std::size_t i = 0; i < spans.size(); ++i) {
                EXPECT_LT(spans[i].enter.t, spans[i].exit.t);
                if (i > 0) {
                    EXPECT_LT(spans[i - 1].exit.t, spans[i].enter.t);
                }
            }
            for (int k = 0; k < 50; ++k) {
                const double t = 10.0 * (k + 0.5) / 50.0;
                bool inSpan = false;
                double nearest = 1e30;
                for (const Span& s : spans) {
                    inSpan |= t > s.enter.t && t < s.exit.t;
                    nearest = std::min({nearest, std::abs(t - s.enter.t), std::abs(t - s.exit.t)});
                }
                const dvec3 p = o + t * d;
                const Classification c = solid.classify(p, 1e-9);
                if (nearest > 1e-6) {
                    EXPECT_EQ(solid.contains(p), inSpan) << json << " ray " << ray << " t " << t;
                    EXPECT_EQ(c, inSpan ? Classification::Inside : Classification::Outside) << "ray " << ray;
                }
                insideSamples += inSpan;
            }
        }
        EXPECT_GT(insideSamples, 100);  // the rays do go through the solid
    }
}

TEST(CsgSolid, IdenticalBoxMinusBoxIsEmpty) {
    const auto parsed = parse(R"({"solid": {"op": "difference", "operands": [
        {"type": "box", "size": [1, 2, 3], "rotate": [10, 20, 30]}, {"type": "box", "size": [1, 2, 3], "rotate": [10, 20, 30]}]}})");
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    csg::Workspace ws;
    for (int i = 0; i < 2000; ++i) {
        const dvec3 o = 3.0 * dvec3(u(rng), u(rng), u(rng));
        const dvec3 d = dvec3(u(rng), u(rng), u(rng));
        csg::SurfaceHit hit;
        ASSERT_FALSE(parsed.solid->firstHit(o, d, 0.0, 100.0, ws, hit)) << i;
        ASSERT_FALSE(parsed.solid->contains(0.3 * o));
    }
}

TEST(CsgSolid, CoplanarPocketShowsItsFloorNotTheCoveringFace) {
    // A pocket whose top is flush with the block's top face: rays from above must see the
    // pocket's floor (the cutter's reversed bottom face), never a sliver of the top face.
    const auto parsed = parse(R"({"solid": {"op": "difference", "operands": [
        {"type": "box", "size": [2, 1, 2]},
        {"type": "box", "size": [1, 0.5, 1], "translate": [0, 0.25, 0]}]}})");
    csg::Workspace ws;
    for (int i = 0; i < 21; ++i)
        for (int j = 0; j < 21; ++j) {
            const dvec3 o(-0.45 + 0.9 * i / 20.0, 3.0, -0.45 + 0.9 * j / 20.0);
            csg::SurfaceHit hit;
            ASSERT_TRUE(parsed.solid->firstHit(o, {0, -1, 0}, 0.0, 10.0, ws, hit));
            EXPECT_NEAR(hit.t, 3.0, 1e-9);  // y = 0: the pocket floor
            EXPECT_EQ(hit.primitive, 1u);
            EXPECT_NEAR(hit.normal.y, 1.0, 1e-12);  // the cutter's bottom face, reversed
        }
    // Two boxes sharing a face: one span across the shared face, no internal boundary.
    const auto joined = parse(R"({"solid": {"op": "union", "operands": [
        {"type": "box", "size": 1, "translate": [0.5, 0, 0]}, {"type": "box", "size": 1, "translate": [-0.5, 0, 0]}]}})");
    expectSpans(spansOf(*joined.solid, {-3, 0.1, 0.2}, {1, 0, 0}), {{2, 4}});
}

TEST(CsgSolid, TangentAndGrazingRaysGiveNoNaNsAndStayConsistent) {
    const auto torus = parse(R"({"solid": {"type": "torus", "major_radius": 1, "minor_radius": 0.25}})");
    csg::Workspace ws;
    for (int i = 0; i <= 2000; ++i) {
        // Rays skimming the top of the tube, from just above to just below the tangent plane.
        const double y = 0.25 + 1e-3 * (1.0 - i / 1000.0);
        const dvec3 o(-3, y, 1e-4 * i);
        for (const Span& s : torus.solid->spans(o, {1, 0, 0}, 0.0, 10.0, ws)) {
            ASSERT_TRUE(std::isfinite(s.enter.t) && std::isfinite(s.exit.t));
            const dvec3 mid = o + 0.5 * (s.enter.t + s.exit.t) * dvec3(1, 0, 0);
            EXPECT_TRUE(torus.solid->contains(mid)) << "y = " << y;
            EXPECT_LE(y, 0.25 + 1e-12);
        }
        csg::SurfaceHit hit;
        if (torus.solid->firstHit(o, {1, 0, 0}, 0.0, 10.0, ws, hit)) {
            EXPECT_TRUE(std::isfinite(hit.normal.x) && std::isfinite(hit.normal.y) && std::isfinite(hit.normal.z));
            EXPECT_NEAR(glm::length(hit.normal), 1.0, 1e-9);
        }
    }
    // A ray along the tube's top tangent line and rays through the hole along the axis.
    EXPECT_TRUE(spansOf(*torus.solid, {-3, 0.25 + 1e-9, 0}, {1, 0, 0}).empty());
    EXPECT_TRUE(spansOf(*torus.solid, {0, -5, 0}, {0, 1, 0}).empty());
    // Far origins keep the hits exact (the quartic is set up at the ray's closest point).
    const auto far = spansOf(*torus.solid, {-1e6, 0, 0}, {1, 0, 0});
    ASSERT_EQ(far.size(), 2u);
    EXPECT_NEAR(far[0].enter.t, 1e6 - 1.25, 1e-6);
    EXPECT_NEAR(far[1].exit.t, 1e6 + 1.25, 1e-6);
    // Tangent to a sphere: a touching point at most, never NaN.
    for (const Span& s : spansOf(single(Primitive::sphere(1)), {-2, 1, 0}, {1, 0, 0}))
        EXPECT_TRUE(std::isfinite(s.enter.t) && std::isfinite(s.exit.t));
}

TEST(CsgSolid, RaysStartingOnOrInsideASurface) {
    const auto parsed = parse(kNotesTree);
    const Solid& solid = *parsed.solid;
    csg::Workspace ws;
    csg::SurfaceHit hit;
    // From inside the material of the block (between the bores' walls and the corner): the
    // first hit is where the ray leaves, with a normal along the ray.
    ASSERT_TRUE(solid.contains({0.8, 0.8, 0.0}));
    ASSERT_TRUE(solid.firstHit({0.8, 0.8, 0.0}, {1, 0, 0}, 0.0, 10.0, ws, hit));
    EXPECT_NEAR(hit.t, 0.2, 1e-9);
    EXPECT_GT(hit.normal.x, 0.99);
    // On the face x = 1 (float-rounded, as a renderer's hit point is), leaving: no self-hit.
    const dvec3 onFace(double(1.0f), 0.8, 0.1);
    EXPECT_FALSE(solid.firstHit(onFace, {1, 0.01, 0}, 0.0, 10.0, ws, hit));
    // On the face, entering: the next boundary is the far wall of the material (the bore).
    ASSERT_TRUE(solid.firstHit(onFace, {-1, 0, 0}, 0.0, 10.0, ws, hit));
    EXPECT_GT(hit.t, 1e-3);
    // Inside the bore along its axis: nothing to hit until the far end of the bore... which
    // is open, so nothing at all.
    EXPECT_FALSE(solid.firstHit({0, 0, 0}, {0, 1, 0}, 0.0, 10.0, ws, hit));
}

TEST(CsgSolid, CutFacesFaceIntoTheCutAndEntriesFaceTheRay) {
    const auto parsed = parse(kEveryKind);
    const Solid& solid = *parsed.solid;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    csg::Workspace ws;
    int flipped = 0;
    for (int i = 0; i < 3000; ++i) {
        const dvec3 o = 3.0 * dvec3(u(rng), u(rng), u(rng));
        const dvec3 d = glm::normalize(dvec3(u(rng), u(rng), u(rng)));
        for (const Span& s : solid.spans(o, d, 0.0, 10.0, ws)) {
            for (const Boundary* b : {&s.enter, &s.exit}) {
                if (!b->isSurface()) continue;
                const csg::SurfaceHit hit = solid.surfaceAt(*b, o, d);
                // Normals point out of the solid: against the ray where it enters.
                const double facing = glm::dot(hit.normal, d);
                if (b == &s.enter) {
                    EXPECT_LE(facing, 1e-9);
                } else {
                    EXPECT_GE(facing, -1e-9);
                }
                // A small step along the normal leaves the solid, one against it enters.
                const dvec3 p = o + b->t * d;
                if (std::abs(facing) > 0.2) {
                    EXPECT_FALSE(solid.contains(p + 1e-6 * hit.normal));
                    EXPECT_TRUE(solid.contains(p - 1e-6 * hit.normal));
                }
                flipped += b->flipped;
            }
        }
    }
    EXPECT_GT(flipped, 50);  // cut faces were seen
}

TEST(CsgSolid, TinyAndHugeScalesBehaveAlike) {
    const auto unit = parse(kEveryKind);
    for (const double scale : {1e-4, 1e4}) {
        const std::string json = std::string(R"({"solid": {"op": "union", "scale": )") + std::to_string(scale) +
                                 R"(, "operands": [{"use": "part"}]}, "solids": {"part": )" +
                                 std::string(kEveryKind).substr(10, std::string(kEveryKind).size() - 11) + "}}";
        const auto scaled = parse(json);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        csg::Workspace ws;
        for (int i = 0; i < 300; ++i) {
            const dvec3 o = 3.0 * dvec3(u(rng), u(rng), u(rng));
            const dvec3 d = glm::normalize(dvec3(u(rng), u(rng), u(rng)));
            csg::SurfaceHit a, b;
            const bool hitA = unit.solid->firstHit(o, d, 0.0, 10.0, ws, a);
            const bool hitB = scaled.solid->firstHit(scale * o, d, 0.0, 10.0 * scale, ws, b);
            ASSERT_EQ(hitA, hitB) << "scale " << scale << " ray " << i;
            if (!hitA) continue;
            EXPECT_NEAR(b.t / scale, a.t, 1e-9);
            EXPECT_NEAR(glm::dot(a.normal, b.normal), 1.0, 1e-9);
        }
    }
}

TEST(CsgSolid, ThousandNodeTreesNeitherOverflowNorAllocatePerRay) {
    // A chain 1000 operations deep (the worst case for recursion) and a balanced union of 1000
    // spheres, traced with one workspace.
    Solid chain;
    std::uint32_t node = chain.addLeaf(Primitive::box({100, 1, 1}), {});
    for (int i = 0; i < 1000; ++i) {
        csg::Affine m;
        m.translation = {-49.95 + 0.1 * i, 0.0, 0.0};
        const std::uint32_t cutter = chain.addLeaf(Primitive::sphere(0.03), m);
        node = chain.addOperation(Operation::Difference, node, cutter);
    }
    chain.finalize(node);
    EXPECT_EQ(chain.depth(), 1001u);
    csg::Workspace ws;
    ws.reserve(chain);
    const auto along = chain.spans({-60, 0, 0}, {1, 0, 0}, 0.0, 200.0, ws);
    EXPECT_EQ(along.size(), 1001u);  // the bar cut into pieces by every sphere
    EXPECT_FALSE(chain.contains({-49.95, 0, 0}));
    EXPECT_TRUE(chain.contains({-49.9, 0, 0}));
    EXPECT_NEAR(chain.distanceBound({-49.95, 0, 0}), 0.03, 1e-9);  // the bound sees the sphere around it

    const auto parsed = [] {
        std::string json = R"({"solid": {"op": "union", "operands": [)";
        for (int i = 0; i < 1000; ++i)
            json += std::string(i ? "," : "") + R"({"type": "sphere", "radius": 0.4, "translate": [)" +
                    std::to_string(i % 10) + "," + std::to_string((i / 10) % 10) + "," + std::to_string(i / 100) + "]}";
        return parse(json + "]}}");
    }();
    EXPECT_EQ(parsed.solid->nodeCount(), 1999u);
    EXPECT_LE(parsed.solid->depth(), 12u);  // balanced
    ws.reserve(*parsed.solid);
    const Span* storage = parsed.solid->spans({0, 0, -5}, {0, 0, 1}, 0.0, 100.0, ws).data();
    const auto diagonal = parsed.solid->spans({-1, -1, -1}, glm::normalize(dvec3(1, 1, 1)), 0.0, 100.0, ws);
    EXPECT_EQ(diagonal.data(), storage);  // the same memory: nothing was allocated for the ray
    EXPECT_EQ(diagonal.size(), 10u);
}

TEST(CsgSolid, ClassificationHasABoundaryBand) {
    const auto parsed = parse(R"({"solid": {"type": "sphere", "radius": 2, "translate": [1, 0, 0], "scale": 0.5}})");
    const Solid& s = *parsed.solid;  // radius 1 around (1, 0, 0)
    EXPECT_EQ(s.classify({1, 0, 0}, 1e-3), Classification::Inside);
    EXPECT_EQ(s.classify({2.0005, 0, 0}, 1e-3), Classification::Boundary);
    EXPECT_EQ(s.classify({1, 0.9995, 0}, 1e-3), Classification::Boundary);
    EXPECT_EQ(s.classify({3, 0, 0}, 1e-3), Classification::Outside);
    EXPECT_NEAR(s.distanceBound({3, 0, 0}), 1.0, 1e-12);
}

TEST(CsgSolid, BoundsAreTightForIntersectionsDifferencesAndRotations) {
    // A sphere rotated and scaled: bounds of the ellipsoid, not of its rotated box.
    const auto rotated = parse(R"({"solid": {"type": "sphere", "radius": 1, "rotate": [0, 0, 45], "scale": [2, 1, 1]}})");
    const double e = std::sqrt(2.5);  // |row| of R * diag(2, 1, 1) for a 45 degree turn
    EXPECT_NEAR(rotated.solid->bounds().upper.x, e, 1e-9);
    EXPECT_NEAR(rotated.solid->bounds().upper.y, e, 1e-9);
    EXPECT_NEAR(rotated.solid->bounds().upper.z, 1.0, 1e-9);
    // An intersection is bounded by the overlap, a difference by what it cuts, a half-space
    // clips the box.
    const auto cut = parse(R"({"solid": {"op": "difference", "operands": [
        {"op": "intersection", "operands": [{"type": "box", "size": 4}, {"type": "sphere", "radius": 1, "translate": [1.5, 0, 0]}]},
        {"type": "cylinder", "radius": 0.1, "height": 100},
        {"type": "halfspace", "normal": [0, -1, 0], "offset": 0}]}})");
    const csg::Box& b = cut.solid->bounds();
    EXPECT_NEAR(b.lower.x, 0.5, 1e-9);
    EXPECT_NEAR(b.upper.x, 2.0, 1e-9);
    EXPECT_NEAR(b.lower.y, -1.0, 1e-9);
    EXPECT_NEAR(b.upper.y, 0.0, 1e-9);  // the half-space y >= 0 was removed
}

// ---- mass properties -----------------------------------------------------------------------

void expectMass(const char* json, double volume, dvec3 centroid, glm::dmat3 inertia, const char* what) {
    const auto parsed = parse(json);
    const csg::MassProperties m = csg::massProperties(*parsed.solid, 256);
    EXPECT_NEAR(m.volume, volume, 0.005 * volume) << what;
    EXPECT_LE(std::abs(m.volume - volume), m.volumeError + 1e-3 * volume) << what << ": error estimate too small";
    const double size = std::cbrt(volume);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.centroid[i], centroid[i], 0.005 * size) << what;
    double largest = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(inertia[c][r]));
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(m.inertia[c][r], inertia[c][r], 0.005 * largest) << what << " " << c << r;
}

glm::dmat3 diagonal(double x, double y, double z) { return glm::dmat3(x, 0, 0, 0, y, 0, 0, 0, z); }

TEST(CsgMass, PrimitivesMatchExactValues) {
    {
        const double r = 0.8, v = 4.0 / 3.0 * std::numbers::pi * r * r * r, i = 0.4 * v * r * r;
        expectMass(R"({"solid": {"type": "sphere", "radius": 0.8, "translate": [1, 2, 3]}})", v, {1, 2, 3},
                   diagonal(i, i, i), "sphere");
    }
    {
        const double v = 2 * 3 * 4;
        expectMass(R"({"solid": {"type": "box", "size": [2, 3, 4]}})", v, {0, 0, 0},
                   diagonal(v / 12 * (9 + 16), v / 12 * (4 + 16), v / 12 * (4 + 9)), "box");
    }
    {
        const double r = 0.5, h = 2, v = std::numbers::pi * r * r * h;
        const double side = v * (3 * r * r + h * h) / 12;
        expectMass(R"({"solid": {"type": "cylinder", "radius": 0.5, "height": 2}})", v, {0, 0, 0},
                   diagonal(side, v * r * r / 2, side), "cylinder");
    }
    {
        // A cone of radius 1 at y = -1 to an apex at y = 1: centroid h/4 above the base.
        const double r = 1, h = 2, v = std::numbers::pi * r * r * h / 3;
        const double side = v * (3.0 * r * r / 20 + 3.0 * h * h / 80);
        expectMass(R"({"solid": {"type": "cone", "radius": 1, "height": 2}})", v, {0, -1 + h / 4, 0},
                   diagonal(side, 0.3 * v * r * r, side), "cone");
    }
    {
        const double R = 1, r = 0.3, v = 2 * std::numbers::pi * std::numbers::pi * R * r * r;
        const double axial = v * (R * R + 0.75 * r * r), side = v * (0.5 * R * R + 0.625 * r * r);
        expectMass(R"({"solid": {"type": "torus", "major_radius": 1, "minor_radius": 0.3}})", v, {0, 0, 0},
                   diagonal(side, axial, side), "torus");
    }
    {
        // A box rotated 90 degrees about z swaps its x and y extents.
        const double v = 2 * 3 * 4;
        expectMass(R"({"solid": {"type": "box", "size": [2, 3, 4], "rotate": [0, 0, 90]}})", v, {0, 0, 0},
                   diagonal(v / 12 * (4 + 16), v / 12 * (9 + 16), v / 12 * (4 + 9)), "rotated box");
    }
}

TEST(CsgMass, SimpleBooleansMatchExactValues) {
    {
        // Two unit spheres 1 apart: each lens cap has height 0.5.
        const double cap = std::numbers::pi * 0.25 * (3 - 0.5) / 3;  // pi h^2 (3r - h) / 3
        const double lens = 2 * cap, sphere = 4.0 / 3.0 * std::numbers::pi;
        const char* unionJson = R"({"solid": {"op": "union", "operands": [
            {"type": "sphere", "radius": 1, "translate": [-0.5, 0, 0]}, {"type": "sphere", "radius": 1, "translate": [0.5, 0, 0]}]}})";
        const auto parsed = parse(unionJson);
        const csg::MassProperties m = csg::massProperties(*parsed.solid, 256);
        EXPECT_NEAR(m.volume, 2 * sphere - lens, 0.005 * (2 * sphere - lens));
        EXPECT_NEAR(m.centroid.x, 0.0, 1e-6);
        const auto overlap = parse(R"({"solid": {"op": "intersection", "operands": [
            {"type": "sphere", "radius": 1, "translate": [-0.5, 0, 0]}, {"type": "sphere", "radius": 1, "translate": [0.5, 0, 0]}]}})");
        EXPECT_NEAR(csg::massProperties(*overlap.solid, 256).volume, lens, 0.005 * lens);
    }
    {
        // A 2 x 2 x 1 plate minus a through-hole of radius 0.5 along y.
        const double v = 4 - std::numbers::pi * 0.25;
        const double holeMass = std::numbers::pi * 0.25, boxMass = 4.0;
        const double ixx = boxMass / 12 * (1 + 4) - holeMass * (3 * 0.25 + 1) / 12;
        const double iyy = boxMass / 12 * (4 + 4) - holeMass * 0.25 / 2;
        expectMass(R"({"solid": {"op": "difference", "operands": [
            {"type": "box", "size": [2, 1, 2]}, {"type": "cylinder", "radius": 0.5, "height": 3}]}})",
                   v, {0, 0, 0}, diagonal(ixx, iyy, ixx), "plate with a hole");
    }
}

// ---- tessellation --------------------------------------------------------------------------

TEST(CsgTessellation, VerticesLieOnTheBoundaryAndTheMeshEnclosesTheVolume) {
    for (const char* json : {kNotesTree, kEveryKind}) {
        const auto parsed = parse(json);
        const Solid& s = *parsed.solid;
        const double tolerance = 2.5e-4 * s.bounds().diagonal();
        const engine::TriangleMesh mesh = csg::tessellate(s, tolerance);
        ASSERT_GT(mesh.triangleCount(), 1000u);
        engine::validateMesh(mesh, "tessellation");
        for (std::size_t i = 0; i < mesh.positions.size(); i += 7)
            ASSERT_LT(std::abs(s.distanceBound(dvec3(mesh.positions[i]))), 1e-4 * s.bounds().diagonal()) << i;
        // Divergence theorem: outward-wound triangles enclose the solid's volume, less what the
        // chords cut off (about 0.3% at this tolerance).
        double volume = 0.0;
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
            const dvec3 a(mesh.positions[mesh.indices[3 * t]]), b(mesh.positions[mesh.indices[3 * t + 1]]),
                c(mesh.positions[mesh.indices[3 * t + 2]]);
            volume += glm::dot(a, glm::cross(b, c)) / 6.0;
        }
        const double exact = csg::massProperties(s, 256).volume;
        EXPECT_NEAR(volume, exact, 0.006 * exact) << json;
    }
    // Nothing to draw for an empty solid.
    const auto empty = parse(R"({"solid": {"op": "difference", "operands": [{"type": "box"}, {"type": "box"}]}})");
    EXPECT_EQ(csg::tessellate(*empty.solid, 1e-3).triangleCount(), 0u);
}

// ---- scene input ---------------------------------------------------------------------------

TEST(CsgInput, BadInputNamesTheKey) {
    auto expectError = [](std::string_view json, const std::string& keyPath, const std::string& words) {
        const engine::Diagnostic d = parseError(json);
        EXPECT_EQ(d.keyPath, keyPath) << d.toString();
        EXPECT_NE(d.message.find(words), std::string::npos) << d.toString();
        EXPECT_GT(d.loc.line, 0) << d.toString();
    };
    expectError(R"({"solid": {"type": "sphere", "radius": 0}})", "geometry.solid.radius", "> 0");
    expectError(R"({"solid": {"op": "union", "operands": [{"type": "box", "size": [1, -2, 1]}]}})",
                "geometry.solid.operands[0].size[1]", "> 0");
    expectError(R"({"solid": {"type": "cylinder", "height": 0}})", "geometry.solid.height", "> 0");
    expectError(R"({"solid": {"type": "cone", "radius": 0, "top_radius": 0}})", "geometry.solid.radius", "radius > 0");
    expectError(R"({"solid": {"type": "torus", "major_radius": 1, "minor_radius": 1.5}})",
                "geometry.solid.minor_radius", "less than");
    expectError(R"({"solid": {"op": "union", "operands": []}})", "geometry.solid.operands", "at least one operand");
    expectError(R"({"solid": {"op": "difference", "operands": [{"type": "box"}]}})", "geometry.solid.operands",
                "at least one cutter");
    expectError(R"({"solid": {"op": "xor", "operands": [{"type": "box"}]}})", "geometry.solid.op", "union");
    expectError(R"({"solid": {"type": "pyramid"}})", "geometry.solid.type", "sphere");
    expectError(R"({"solid": {"radius": 1}})", "geometry.solid", "exactly one of");
    expectError(R"({"solid": {"use": "a"}, "solids": {"a": {"op": "union", "operands": [{"use": "b"}]}, "b": {"use": "a"}}})",
                "geometry.solids.b.use", "uses itself (a -> b -> a)");
    expectError(R"({"solid": {"use": "nothing"}, "solids": {"a": {"type": "box"}}})", "geometry.solid.use",
                "unknown solid \"nothing\"");
    expectError(R"({"solid": {"type": "halfspace"}})", "geometry.solid", "unbounded");
    expectError(R"({"solid": {"type": "box", "scale": [1, 0, 1]}})", "geometry.solid.scale", "zero");
    expectError(R"({"solid": {"type": "box", "material": "steel"}})", "geometry.solid.material", "named materials");
    // Unknown keys inside the tree, also in solids nobody uses, are reported.
    try {
        parse(R"({"solid": {"type": "box"}, "solids": {"spare": {"type": "sphere", "radus": 1}}})");
        ADD_FAILURE() << "unused key not reported";
    } catch (const engine::SceneError& e) {
        EXPECT_EQ(e.diagnostics().front().keyPath, "geometry.solids.spare.radus") << e.what();
    }
}

// ---- through the plugin and the renderer ---------------------------------------------------

const char* kMaterialScene = R"({
  "version": 1,
  "render": {"width": 48, "height": 48, "spp": 1, "integrator": "path"},
  "materials": {"red": {"type": "diffuse", "albedo": [0.8, 0, 0]}, "green": {"type": "diffuse", "albedo": [0, 0.8, 0]}},
  "geometries": {"part": {"type": "csg", "solid": {"op": "difference", "operands": [
      {"type": "box", "size": 2, "material": "red"},
      {"type": "cylinder", "radius": 0.5, "height": 3, "rotate": [90, 0, 0], "material": {"type": "diffuse", "albedo": [0, 0, 0.8]}},
      {"type": "box", "size": 2, "translate": [0, 1.5, 0], "material": "green"}]}}},
  "cameras": [{"name": "main", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0], "fov": 30}],
  "nodes": [{"name": "part", "geometry": "part"}]
})";

TEST(CsgPlugin, EachFaceKeepsItsPrimitivesMaterial) {
    const auto scene = engine_test::loadSceneText(kMaterialScene, "csg_materials");
    ASSERT_EQ(scene->geometries.size(), 1u);
    const auto shape = scene->geometries[0]->evaluate(0.0);
    ASSERT_EQ(shape->materials.size(), 3u);
    EXPECT_EQ(shape->materialNames[0], "red");
    EXPECT_EQ(shape->materialNames[2], "green");
    engine::ShapeHit hit;
    // The front face of the block: red (slot 0).
    ASSERT_TRUE(shape->intersect({{0.8, -0.8, 5}, {0, 0, -1}}, 0, hit));
    EXPECT_NEAR(hit.t, 4.0, 1e-5);
    EXPECT_EQ(hit.materialSlot, 0u);
    // The bore's wall, seen at a slant: the cutter's material, facing into the bore.
    ASSERT_TRUE(shape->intersect({{0, -0.1f, 5}, glm::normalize(glm::vec3(0.1f, 0, -1))}, 0, hit));
    EXPECT_EQ(hit.materialSlot, 1u);
    EXPECT_LT(hit.geometricNormal.x, -0.95f);
    // The top, cut flat by the second box at y = 0.5: green, facing up.
    ASSERT_TRUE(shape->intersect({{0.7, 5, 0.7}, {0, -1, 0}}, 0, hit));
    EXPECT_NEAR(hit.t, 4.5, 1e-5);
    EXPECT_EQ(hit.materialSlot, 2u);
    EXPECT_GT(hit.geometricNormal.y, 0.99f);
    EXPECT_FALSE(shape->occluded({{0, 0, 5}, {0, 0, -1}}, 0));  // straight down the bore
    EXPECT_TRUE(shape->occluded({{0.8, 0, 5}, {0, 0, -1}}, 0));
}

TEST(CsgPlugin, GlassLensRefractsInAndOut) {
    // A biconvex lens (the intersection of two spheres) of glass in front of a bright wall: a
    // lens whose normals were wrong on either face would trap or reflect the light, but a
    // correct one passes nearly all of it (about 8% Fresnel loss).
    const auto scene = engine_test::loadSceneText(R"({
      "version": 1,
      "render": {"width": 32, "height": 32, "spp": 16, "max_depth": 12, "integrator": "path"},
      "materials": {"glass": {"type": "dielectric", "ior": 1.5}},
      "geometries": {
        "lens": {"type": "csg", "solid": {"op": "intersection", "material": "glass", "operands": [
          {"type": "sphere", "radius": 2, "translate": [0, 0, -1.7]}, {"type": "sphere", "radius": 2, "translate": [0, 0, 1.7]}]}}},
      "cameras": [{"name": "main", "type": "orthographic", "from": [0, 0, 5], "to": [0, 0, 0], "height": 0.6}],
      "environment": {"type": "constant", "radiance": 1},
      "nodes": [{"name": "lens", "geometry": "lens"}]
    })", "csg_lens");
    const engine::RenderResult result = engine_test::renderScene(*scene, scene->settings, {}, true);
    EXPECT_GT(engine_test::channelMean(result.mask, 0), 0.99);  // the lens covers the view
    const double mean = engine_test::channelMean(result.color, 1);
    EXPECT_GT(mean, 0.85);
    EXPECT_LT(mean, 1.01);

    // One ray by hand: in through the front face, out through the back (a ray that starts
    // inside the solid), and converging behind the lens at about its focal length (the
    // lensmaker's equation gives f = 2.1).
    const auto shape = scene->geometries[0]->evaluate(0.0);
    const glm::vec3 d1(0, 0, -1);
    engine::ShapeHit entry, exit;
    ASSERT_TRUE(shape->intersect({{0, 0.2f, 5}, d1}, 0, entry));
    const glm::vec3 n1 = glm::normalize(entry.geometricNormal);
    EXPECT_LT(glm::dot(n1, d1), 0.0f);
    const glm::vec3 p1 = glm::vec3(0, 0.2f, 5) + entry.t * d1;
    const glm::vec3 d2 = glm::refract(d1, n1, 1.0f / 1.5f);
    ASSERT_TRUE(shape->intersect({p1 - 1e-4f * n1, d2}, 0, exit));
    const glm::vec3 n2 = glm::normalize(exit.geometricNormal);
    EXPECT_GT(glm::dot(n2, d2), 0.0f);  // leaving: the outward normal points along the ray
    const glm::vec3 p2 = p1 - 1e-4f * n1 + exit.t * d2;
    const glm::vec3 d3 = glm::refract(d2, -n2, 1.5f);
    ASSERT_LT(d3.y, 0.0f);  // bent towards the axis
    const float focus = p2.z + (-p2.y / d3.y) * d3.z;
    EXPECT_NEAR(focus, -0.3f - 1.89f, 0.1f);  // the back focal length f (1 - (n - 1) d / (n R)) = 1.89
}

}  // namespace

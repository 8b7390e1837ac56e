// CSG trees to B-reps: exact polyhedral booleans (CGAL corefinement), curved solids through
// level sets with their measured deviation, volumes against the CSG mass properties, and the
// hybrid solid's staleness tracking.

#include <solid/csg_brep.h>

#include <csg/mass.h>
#include <csg/solid.h>

#include <engine/error.h>

#include "violations_text.h"

#include <gtest/gtest.h>

#include <cmath>

#include <memory>
#include <string>

namespace {

using csg::Affine;
using csg::Primitive;
using csg::Solid;

Affine at(const glm::dvec3& t) { return Affine{glm::dmat3(1.0), t}; }

using solid_test::describe;

std::string errorOf(const Solid& s, solid::CsgBrepOptions options = {}) {
    try {
        solid::csgToBrep(s, options);
    } catch (const engine::Error& e) {
        return e.what();
    }
    return "";
}

TEST(CsgBrep, NotesBlockWithSteppedHoleIsExact) {
    // A 4 x 4 x 2 block minus a 2 x 2 pocket one deep minus a 1 x 1 hole through the rest.
    Solid s;
    const auto block = s.addLeaf(Primitive::box({4, 4, 2}), at({2, 2, 1}), 0);
    const auto pocket = s.addLeaf(Primitive::box({2, 2, 2}), at({2, 2, 2}), 1);
    const auto hole = s.addLeaf(Primitive::box({1, 1, 4}), at({2, 2, 0}), 2);
    s.finalize(s.addOperation(csg::Operation::Difference, s.addOperation(csg::Operation::Difference, block, pocket), hole));
    ASSERT_TRUE(solid::polyhedral(s));
    const solid::CsgBrep result = solid::csgToBrep(s);
    EXPECT_EQ(result.method, solid::BrepMethod::Exact);
    const solid::BrepReport r = solid::validate(result.brep);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.V, 24u);
    EXPECT_EQ(r.counts.E, 36u);
    EXPECT_EQ(r.counts.F, 15u);
    EXPECT_EQ(r.counts.H, 3u);
    EXPECT_EQ(r.counts.B, 1u);
    EXPECT_EQ(r.counts.P, 1u);
    EXPECT_NEAR(solid::volume(result.brep), 27.0, 1e-9);
    EXPECT_LT(result.deviation.max, 1e-9);
    // Cut faces carry the cutter's material: 4 pocket walls and the ledge... the ledge is the
    // pocket's floor (slot 1); the hole's 4 walls are slot 2; the rest is the block's.
    std::size_t bySlot[3] = {0, 0, 0};
    for (const solid::Brep::Face& f : result.brep.faces()) ++bySlot[f.material];
    EXPECT_EQ(bySlot[0], 6u);
    EXPECT_EQ(bySlot[1], 5u);
    EXPECT_EQ(bySlot[2], 4u);
}

TEST(CsgBrep, BoxCutInTwoIsTwoBodies) {
    Solid s;
    const auto bar = s.addLeaf(Primitive::box({2, 1, 1}), at({0, 0, 0}));
    const auto slab = s.addLeaf(Primitive::box({0.2, 2, 2}), at({0, 0, 0}));
    s.finalize(s.addOperation(csg::Operation::Difference, bar, slab));
    const solid::CsgBrep result = solid::csgToBrep(s);
    const solid::BrepReport r = solid::validate(result.brep);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 2u);
    EXPECT_EQ(r.counts.bodies, 2u);
    EXPECT_EQ(r.counts.F, 12u);
    EXPECT_NEAR(solid::volume(result.brep), 1.8, 1e-9);
    // The CSG mass properties integrate on a grid of rays: within 0.5% at N = 512 (the grid
    // does not resolve the slab's faces exactly).
    const csg::MassProperties mass = csg::massProperties(s, 512);
    EXPECT_NEAR(solid::volume(result.brep), mass.volume, 0.005 * mass.volume);
    // The slab's faces run along the integration rays, and at N = 128 and N / 2 the slab's
    // strip holds the same fraction of columns (1.8125 both times): the estimate must still
    // cover the actual error, at every resolution.
    for (const int n : {64, 128, 256, 512}) {
        const csg::MassProperties m = csg::massProperties(s, n);
        EXPECT_GT(m.volumeError, 0.0) << "N = " << n;
        EXPECT_LE(std::abs(m.volume - 1.8), m.volumeError) << "N = " << n << ": volume " << m.volume;
    }
}

TEST(CsgBrep, RotatedBoxesAndHalfSpaceStayPlanar) {
    Solid s;
    const glm::dquat tilt = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)));
    const auto a = s.addLeaf(Primitive::box({1, 1, 1}), Affine::trs({0, 0, 0}, tilt, {1, 1, 1}));
    const auto b = s.addLeaf(Primitive::box({1, 1, 1}), Affine::trs({0.4, 0.3, 0.2}, glm::dquat(1, 0, 0, 0), {1, 1, 1}));
    const auto cut = s.addLeaf(Primitive::halfSpace(), Affine::trs({0, 0.45, 0}, glm::dquat(1, 0, 0, 0), {1, 1, 1}));
    s.finalize(s.addOperation(csg::Operation::Intersection, s.addOperation(csg::Operation::Union, a, b), cut));
    const solid::CsgBrep result = solid::csgToBrep(s);
    const solid::BrepReport r = solid::validate(result.brep);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 1u);
    const csg::MassProperties mass = csg::massProperties(s, 256);
    EXPECT_NEAR(solid::volume(result.brep), mass.volume, mass.volumeError + 2e-3 * mass.volume);
}

TEST(CsgBrep, BadBooleans) {
    // Two boxes sharing only an edge: not a manifold solid.
    Solid edge;
    const auto a = edge.addLeaf(Primitive::box({1, 1, 1}), at({0, 0, 0}));
    const auto b = edge.addLeaf(Primitive::box({1, 1, 1}), at({1, 1, 0}));
    edge.finalize(edge.addOperation(csg::Operation::Union, a, b));
    EXPECT_NE(errorOf(edge).find("not a manifold"), std::string::npos) << errorOf(edge);

    // A box minus itself: empty.
    Solid none;
    const auto c = none.addLeaf(Primitive::box({1, 1, 1}), at({0, 0, 0}));
    const auto d = none.addLeaf(Primitive::box({1, 1, 1}), at({0, 0, 0}));
    none.finalize(none.addOperation(csg::Operation::Difference, c, d));
    EXPECT_NE(errorOf(none).find("empty"), std::string::npos) << errorOf(none);

    // Curved primitives have no exact polyhedral B-rep.
    Solid ball;
    ball.finalize(ball.addLeaf(Primitive::sphere(1.0), at({0, 0, 0})));
    solid::CsgBrepOptions exact;
    exact.method = solid::BrepMethod::Exact;
    EXPECT_NE(errorOf(ball, exact).find("curved"), std::string::npos);
}

TEST(CsgBrep, NotesTreeThroughALevelSet) {
    // The notes' tree: a box intersected with a sphere, minus three orthogonal cylinders.
    Solid s;
    const auto box = s.addLeaf(Primitive::box({2, 2, 2}), at({0, 0, 0}), 0);
    const auto ball = s.addLeaf(Primitive::sphere(1.35), at({0, 0, 0}), 1);
    const glm::dquat toX = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1));
    const glm::dquat toZ = glm::angleAxis(glm::radians(90.0), glm::dvec3(1, 0, 0));
    const auto cy = s.addLeaf(Primitive::cylinder(0.55, 3), at({0, 0, 0}), 2);
    const auto cx = s.addLeaf(Primitive::cylinder(0.55, 3), Affine::trs({0, 0, 0}, toX, {1, 1, 1}), 2);
    const auto cz = s.addLeaf(Primitive::cylinder(0.55, 3), Affine::trs({0, 0, 0}, toZ, {1, 1, 1}), 2);
    const auto cutters = s.addOperation(csg::Operation::Union, s.addOperation(csg::Operation::Union, cx, cy), cz);
    s.finalize(s.addOperation(csg::Operation::Difference, s.addOperation(csg::Operation::Intersection, box, ball), cutters));
    solid::CsgBrepOptions options;
    options.resolution = 48;
    const solid::CsgBrep result = solid::csgToBrep(s, options);
    EXPECT_EQ(result.method, solid::BrepMethod::LevelSet);
    const solid::BrepReport r = solid::validate(result.brep);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 1u);
    // Three orthogonal through holes meeting in the middle: genus 5 (a cube frame).
    EXPECT_EQ(r.counts.P, 5u);
    EXPECT_GT(result.deviation.samples, 1000u);
    EXPECT_LT(result.deviation.mean, 0.1 * result.voxelSize);
    EXPECT_LT(result.deviation.max, result.voxelSize);
    const csg::MassProperties mass = csg::massProperties(s, 256);
    EXPECT_NEAR(solid::volume(result.brep), mass.volume, 0.02 * mass.volume);
    // The cylinders' material shows on the bores.
    bool boreMaterial = false;
    for (const solid::Brep::Face& f : result.brep.faces()) boreMaterial = boreMaterial || f.material == 2;
    EXPECT_TRUE(boreMaterial);
}

TEST(CsgBrep, CavityAndTorusThroughLevelSets) {
    Solid hollow;
    const auto outer = hollow.addLeaf(Primitive::sphere(1.0), at({0, 0, 0}));
    const auto inner = hollow.addLeaf(Primitive::sphere(0.5), at({0.1, 0, 0}));
    hollow.finalize(hollow.addOperation(csg::Operation::Difference, outer, inner));
    solid::CsgBrepOptions options;
    options.tolerance = 0.05;
    const solid::CsgBrep shells = solid::csgToBrep(hollow, options);
    EXPECT_DOUBLE_EQ(shells.voxelSize, 0.05);
    const solid::BrepReport r = solid::validate(shells.brep);
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 2u);
    EXPECT_EQ(r.counts.bodies, 1u);
    EXPECT_EQ(r.counts.cavities, 1u);
    EXPECT_LT(shells.deviation.max, 0.1 * shells.voxelSize);

    Solid ring;
    ring.finalize(ring.addLeaf(Primitive::torus(1.0, 0.3), at({0, 0, 0})));
    const solid::BrepReport t = solid::validate(solid::csgToBrep(ring, options).brep);
    EXPECT_TRUE(t.valid()) << describe(t);
    EXPECT_EQ(t.counts.P, 1u);
}

TEST(HybridSolid, DerivedFormsFollowTheTree) {
    auto makeBox = [](double size) {
        auto s = std::make_shared<Solid>();
        s->finalize(s->addLeaf(Primitive::box({size, size, size}), at({0, 0, 0})));
        return std::shared_ptr<const Solid>(s);
    };
    solid::CsgBrepOptions options;
    options.resolution = 16;
    solid::HybridSolid hybrid(makeBox(1.0), options);
    EXPECT_TRUE(hybrid.brepStale());
    EXPECT_TRUE(hybrid.levelSetStale());
    EXPECT_NEAR(solid::volume(hybrid.brep().brep), 1.0, 1e-12);
    EXPECT_NEAR(solid::volume(hybrid.brep().brep), 1.0, 1e-12);  // reused
    EXPECT_EQ(hybrid.brepBuilds(), 1u);
    EXPECT_EQ(hybrid.levelSetBuilds(), 0u);  // built only when asked for
    EXPECT_LT(hybrid.levelSet().valueAt({0, 0, 0}), 0.0);
    EXPECT_EQ(hybrid.levelSetBuilds(), 1u);

    hybrid.setTree(makeBox(2.0));  // an edit: both derived forms are stale
    EXPECT_TRUE(hybrid.brepStale());
    EXPECT_TRUE(hybrid.levelSetStale());
    EXPECT_NEAR(solid::volume(hybrid.brep().brep), 8.0, 1e-12);
    EXPECT_EQ(hybrid.brepBuilds(), 2u);
    EXPECT_FALSE(hybrid.brepStale());
    EXPECT_TRUE(hybrid.levelSetStale());
    EXPECT_THROW(hybrid.setTree(nullptr), engine::Error);
}

}  // namespace

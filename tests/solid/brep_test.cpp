// The B-rep: building it face by face and from triangles, its Euler–Poincaré counts, and each
// validity check catching the fault it is for.

#include <solid/brep.h>

#include "test_shapes.h"

#include <engine/document.h>
#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/properties.h>

#include "render_support.h"

#include "violations_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace {

using solid::Brep;
using solid::BrepReport;
using solid_test::Mesh;

Brep fromMesh(const Mesh& mesh) { return Brep::fromTriangles(mesh.points, mesh.indices); }

// The notes' square pyramid: a square base and four triangles meeting at the apex.
Brep pyramid(bool withBase = true) {
    Brep b;
    const std::uint32_t v0 = b.addVertex({-1, -1, 0}), v1 = b.addVertex({1, -1, 0}), v2 = b.addVertex({1, 1, 0}),
                        v3 = b.addVertex({-1, 1, 0}), apex = b.addVertex({0, 0, 1});
    if (withBase) b.addFace({{v0, v3, v2, v1}});
    b.addFace({{v0, v1, apex}});
    b.addFace({{v1, v2, apex}});
    b.addFace({{v2, v3, apex}});
    b.addFace({{v3, v0, apex}});
    return b;
}

// The notes' block with a square through hole, stepped: a 4 x 4 x 2 block, a 2 x 2 hole from
// the top down to a ledge at half height, and a 1 x 1 hole from the ledge through the bottom.
Brep steppedHoleBlock() {
    Brep b;
    auto square = [&](double lo, double hi, double z) {
        return std::vector<std::uint32_t>{b.addVertex({lo, lo, z}), b.addVertex({hi, lo, z}), b.addVertex({hi, hi, z}),
                                          b.addVertex({lo, hi, z})};
    };
    const auto outerBottom = square(0, 4, 0), outerTop = square(0, 4, 2);
    const auto bigTop = square(1, 3, 2), bigLedge = square(1, 3, 1);
    const auto smallLedge = square(1.5, 2.5, 1), smallBottom = square(1.5, 2.5, 0);
    auto reversed = [](std::vector<std::uint32_t> loop) {
        std::reverse(loop.begin(), loop.end());
        return loop;
    };
    // Horizontal faces: outer loop counter-clockwise about the outward normal, hole clockwise.
    b.addFace({reversed(outerBottom), smallBottom});  // normal -z
    b.addFace({outerTop, reversed(bigTop)});          // normal +z
    b.addFace({bigLedge, reversed(smallLedge)});      // the ledge, facing up
    // Walls between a top and a bottom square: outer walls face out, hole walls face in.
    auto walls = [&](const std::vector<std::uint32_t>& top, const std::vector<std::uint32_t>& bottom, bool outward) {
        for (int i = 0; i < 4; ++i) {
            const int j = (i + 1) % 4;
            if (outward)
                b.addFace({{bottom[i], bottom[j], top[j], top[i]}});
            else
                b.addFace({{top[i], top[j], bottom[j], bottom[i]}});
        }
    };
    walls(outerTop, outerBottom, true);
    walls(bigTop, bigLedge, false);
    walls(smallLedge, smallBottom, false);
    return b;
}

// The surface beneath a B-rep as a mesh, to rebuild the B-rep from triangles.
Mesh surfaceOf(const Brep& brep) {
    Mesh mesh;
    mesh.points.assign(brep.surfacePoints().begin(), brep.surfacePoints().end());
    for (const Brep::Triangle& t : brep.triangles()) mesh.indices.insert(mesh.indices.end(), {t.point[0], t.point[1], t.point[2]});
    return mesh;
}

using solid_test::describe;

void expectCounts(const BrepReport& r, std::size_t V, std::size_t E, std::size_t F, std::size_t H, std::size_t B,
                  std::size_t P) {
    EXPECT_EQ(r.counts.V, V);
    EXPECT_EQ(r.counts.E, E);
    EXPECT_EQ(r.counts.F, F);
    EXPECT_EQ(r.counts.H, H);
    EXPECT_EQ(r.counts.B, B);
    EXPECT_TRUE(r.counts.genusDefined);
    EXPECT_EQ(r.counts.P, P);
}

TEST(Brep, NotesPyramid) {
    Brep b = pyramid();
    b.triangulate();
    const BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    expectCounts(r, 5, 8, 5, 0, 1, 0);
    EXPECT_EQ(r.counts.eulerLeft(), 2);
    EXPECT_NEAR(solid::volume(b), 4.0 / 3.0, 1e-12);
    // The half-edge structure: every edge's two coedges are each other's twins, opposite.
    for (const Brep::Edge& e : b.edges()) {
        const Brep::Coedge& c = b.coedges()[e.coedge];
        const Brep::Coedge& twin = b.coedges()[c.radialNext];
        EXPECT_EQ(twin.radialNext, e.coedge);
        EXPECT_NE(c.reversed, twin.reversed);
    }
}

TEST(Brep, NotesBlockWithSteppedThroughHole) {
    Brep b = steppedHoleBlock();
    b.triangulate();
    const BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    expectCounts(r, 24, 36, 15, 3, 1, 1);
    EXPECT_EQ(r.counts.eulerLeft(), 0);
    EXPECT_NEAR(solid::volume(b), 4 * 4 * 2 - 2 * 2 * 1 - 1 * 1 * 1, 1e-12);

    // Its triangles merge back into the same faces, loops and holes.
    const Brep merged = fromMesh(surfaceOf(b));
    const BrepReport m = solid::validate(merged);
    EXPECT_TRUE(m.valid()) << describe(m);
    expectCounts(m, 24, 36, 15, 3, 1, 1);
}

TEST(Brep, TrianglesOfACubeMergeIntoSixSquares) {
    // 4 x 4 quads per side: points inside faces and along edges are not B-rep vertices.
    const Brep b = fromMesh(solid_test::box({0, 0, 0}, {1, 2, 3}, 4));
    const BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    expectCounts(r, 8, 12, 6, 0, 1, 0);
    for (const Brep::Face& f : b.faces()) EXPECT_EQ(b.loopVertices(f.loops[0]).size(), 4u);
    EXPECT_NEAR(solid::volume(b), 6.0, 1e-12);
}

TEST(Brep, TorusHasOnePassage) {
    const Brep b = fromMesh(solid_test::torus(2.0, 0.5, 24, 12));
    const BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    // Each planar grid quad is one face.
    expectCounts(r, 24 * 12, 2 * 24 * 12, 24 * 12, 0, 1, 1);
}

TEST(Brep, TwoDisjointSpheresAreTwoBodies) {
    Mesh mesh = solid_test::sphere({0, 0, 0}, 1.0, 16, 8);
    mesh.append(solid_test::sphere({3, 0, 0}, 1.0, 16, 8));
    const BrepReport r = solid::validate(fromMesh(mesh));
    EXPECT_TRUE(r.valid()) << describe(r);
    EXPECT_EQ(r.counts.B, 2u);
    EXPECT_EQ(r.counts.bodies, 2u);
    EXPECT_EQ(r.counts.P, 0u);
    EXPECT_EQ(r.counts.eulerLeft(), 4);
}

TEST(Brep, SphereWithCavityIsTwoShellsOfOneBody) {
    const Mesh outer = solid_test::sphere({0, 0, 0}, 2.0, 24, 12);
    Mesh inner = solid_test::sphere({0.2, 0, 0}, 1.0, 16, 8);
    inner.flip();  // the cavity's wall faces into the cavity
    Mesh mesh = outer;
    mesh.append(inner);
    const Brep b = fromMesh(mesh);
    const BrepReport r = solid::validate(b);
    EXPECT_TRUE(r.valid()) << describe(r);
    // B counts shells: the law holds per shell, V - E + F - H = 2 for each sphere.
    EXPECT_EQ(r.counts.B, 2u);
    EXPECT_EQ(r.counts.bodies, 1u);
    EXPECT_EQ(r.counts.cavities, 1u);
    EXPECT_EQ(r.counts.P, 0u);
    EXPECT_EQ(r.counts.eulerLeft(), 4);
    // The divergence theorem subtracts the cavity.
    EXPECT_NEAR(solid::volume(b), solid::volume(fromMesh(outer)) + solid::volume(fromMesh(inner)), 1e-12);
    EXPECT_LT(solid::volume(fromMesh(inner)), 0.0);
}

TEST(Brep, TwoSeparateBoxesAreTwoBodies) {
    Mesh mesh = solid_test::box({0, 0, 0}, {1, 1, 1});
    mesh.append(solid_test::box({0, 0, 2}, {1, 1, 3}));
    const BrepReport r = solid::validate(fromMesh(mesh));
    EXPECT_TRUE(r.valid()) << describe(r);
    expectCounts(r, 16, 24, 12, 0, 2, 0);
}

// ---- broken B-reps: each caught by its check ------------------------------------------

bool namesEdge(const std::vector<const solid::Violation*>& vs, std::uint32_t edge) {
    for (const solid::Violation* v : vs)
        if (std::find(v->edges.begin(), v->edges.end(), edge) != v->edges.end()) return true;
    return false;
}

TEST(BrepValidity, MissingFaceLeavesTheSkinOpen) {
    Brep b = pyramid(false);
    b.triangulate();
    const BrepReport r = solid::validate(b);
    EXPECT_FALSE(r.valid());
    const auto open = r.of("closed-skin");
    ASSERT_EQ(open.size(), 1u) << describe(r);
    // The four edges around the missing base, in one run.
    EXPECT_EQ(open[0]->edges.size(), 4u);
    EXPECT_EQ(r.of("edge-two-faces").size(), 4u);
    EXPECT_EQ(r.of("euler-poincare").size(), 1u);
    EXPECT_TRUE(r.of("face-intersection").empty());
    EXPECT_TRUE(r.of("orientation").empty());
}

TEST(BrepValidity, DanglingEdge) {
    Brep b = pyramid();
    const std::uint32_t tip = b.addVertex({0, 0, 3});
    const std::uint32_t dangling = b.addEdge(4, tip);  // from the apex into space
    b.triangulate();
    const BrepReport r = solid::validate(b);
    const auto edgeFaces = r.of("edge-two-faces");
    ASSERT_EQ(edgeFaces.size(), 1u) << describe(r);
    EXPECT_TRUE(namesEdge(edgeFaces, dangling));
    EXPECT_NE(edgeFaces[0]->message.find("dangling"), std::string::npos);
    const auto lonely = r.of("vertex-three-edges");
    ASSERT_EQ(lonely.size(), 1u);
    EXPECT_EQ(lonely[0]->vertices, std::vector<std::uint32_t>{tip});
    EXPECT_TRUE(r.of("closed-skin").empty());
}

TEST(BrepValidity, EdgeWithNoVertexAtAnEnd) {
    Brep b = pyramid();
    const std::uint32_t broken = b.addEdge(0, solid::kNone);
    const BrepReport r = solid::validate(b);
    const auto missing = r.of("edge-vertices");
    ASSERT_EQ(missing.size(), 1u);
    EXPECT_TRUE(namesEdge(missing, broken));
}

TEST(BrepValidity, EdgeWithThreeFaces) {
    Brep b = pyramid();
    // A fin hanging from the base edge v0-v1.
    const std::uint32_t fin = b.addVertex({0, -2, -1});
    b.addFace({{1, 0, fin}});
    b.triangulate();
    const BrepReport r = solid::validate(b);
    const auto three = r.of("edge-two-faces");
    ASSERT_FALSE(three.empty()) << describe(r);
    bool found = false;
    for (const solid::Violation* v : three)
        if (v->faces.size() == 3) {
            found = true;
            const Brep::Edge& e = b.edges()[v->edges[0]];
            EXPECT_EQ(std::min(e.vertex[0], e.vertex[1]), 0u);
            EXPECT_EQ(std::max(e.vertex[0], e.vertex[1]), 1u);
        }
    EXPECT_TRUE(found) << describe(r);
}

TEST(BrepValidity, SelfIntersectingLoop) {
    Brep b = pyramid(false);
    // The base as a bow tie: v0 v2 v3 v1 crosses itself.
    const std::uint32_t base = b.addFace({{0, 2, 3, 1}});
    const BrepReport r = solid::validate(b);
    const auto crossing = r.of("loop-simple");
    ASSERT_EQ(crossing.size(), 1u) << describe(r);
    EXPECT_EQ(crossing[0]->faces, std::vector<std::uint32_t>{base});
    EXPECT_NE(crossing[0]->message.find("crosses itself"), std::string::npos);
}

TEST(BrepValidity, HoleOutsideItsFace) {
    Brep b;
    auto square = [&](double x0, double x1) {
        return std::vector<std::uint32_t>{b.addVertex({x0, 0, 0}), b.addVertex({x0, 0, 1}), b.addVertex({x1, 0, 1}),
                                          b.addVertex({x1, 0, 0})};
    };
    const auto outer = square(0, 1);
    auto hole = square(2, 3);
    std::reverse(hole.begin(), hole.end());
    b.addFace({outer, hole});
    const BrepReport report = solid::validate(b);
    const auto r = report.of("loop-simple");
    ASSERT_EQ(r.size(), 1u);
    EXPECT_NE(r[0]->message.find("outside"), std::string::npos);
}

TEST(BrepValidity, InterpenetratingBoxesIntersect) {
    Mesh mesh = solid_test::box({0, 0, 0}, {2, 2, 2});
    mesh.append(solid_test::box({1, 1, 1}, {3, 3, 3}));
    const BrepReport r = solid::validate(fromMesh(mesh));
    // Each of the first box's faces x = 2, y = 2, z = 2 cuts two faces of the second
    // (x = 2 cuts y = 1 and z = 1).
    EXPECT_EQ(r.of("face-intersection").size(), 6u) << describe(r);
    EXPECT_TRUE(r.of("closed-skin").empty());
    EXPECT_TRUE(r.of("edge-two-faces").empty());
}

TEST(BrepValidity, FlippedFaceBreaksOrientation) {
    Mesh flipped = solid_test::box({0, 0, 0}, {1, 1, 1});
    std::swap(flipped.indices[1], flipped.indices[2]);  // the first two triangles of the bottom
    std::swap(flipped.indices[4], flipped.indices[5]);
    const BrepReport r = solid::validate(fromMesh(flipped));
    EXPECT_EQ(r.of("orientation").size(), 4u) << describe(r);
}

TEST(BrepValidity, NonPlanarFace) {
    Brep b;
    const std::uint32_t v0 = b.addVertex({0, 0, 0}), v1 = b.addVertex({1, 0, 0}), v2 = b.addVertex({1, 1, 0.2}),
                        v3 = b.addVertex({0, 1, 0});
    b.addFace({{v0, v1, v2, v3}});
    const BrepReport report = solid::validate(b);
    const auto r = report.of("face-planar");
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0]->faces, std::vector<std::uint32_t>{0});
}

TEST(BrepValidity, TwoEdgeLoopIsNotClosed) {
    Brep b = pyramid();
    b.addFace({{0, 1}});
    const BrepReport report = solid::validate(b);
    const auto r = report.of("loop-closed");
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0]->faces, std::vector<std::uint32_t>{5});
}

TEST(Brep, BadInputIsAnError) {
    Brep b;
    b.addVertex({0, 0, 0});
    EXPECT_THROW(b.addFace({{0, 1, 2}}), engine::Error);
    const std::vector<glm::dvec3> points{{0, 0, 0}, {1, 0, 0}};
    const std::vector<std::uint32_t> indices{0, 1, 2};
    EXPECT_THROW(Brep::fromTriangles(points, indices), engine::Error);
    const std::vector<std::uint32_t> partial{0, 1};
    EXPECT_THROW(Brep::fromTriangles(points, partial), engine::Error);
    // No triangles: an empty B-rep, valid and with nothing in it.
    const BrepReport r = solid::validate(Brep::fromTriangles(points, {}));
    EXPECT_EQ(r.counts.F, 0u);
}

TEST(Brep, ObjAndPlyExports) {
    const std::filesystem::path dir = std::filesystem::path(SOLID_TEST_OUTPUT) / "brep_export";
    std::filesystem::create_directories(dir);
    const Brep b = steppedHoleBlock();
    solid::writeObj(b, dir / "block.obj");
    solid::writePly(b, dir / "block.ply");
    std::ifstream obj(dir / "block.obj");
    std::size_t points = 0, triangles = 0, groups = 0;
    for (std::string line; std::getline(obj, line);) {
        points += line.rfind("v ", 0) == 0;
        triangles += line.rfind("f ", 0) == 0;
        groups += line.rfind("g ", 0) == 0;
    }
    EXPECT_EQ(points, 24u);
    EXPECT_EQ(groups, 15u);
    // A quad is two triangles, a square annulus eight.
    EXPECT_EQ(triangles, 12u * 2 + 3u * 8);
    std::ifstream ply(dir / "block.ply");
    std::string header((std::istreambuf_iterator<char>(ply)), std::istreambuf_iterator<char>());
    EXPECT_NE(header.find("element vertex 24\n"), std::string::npos);
    EXPECT_NE(header.find("element face 48\n"), std::string::npos);
    EXPECT_THROW(solid::writeObj(b, dir / "no-such-dir" / "x.obj"), engine::Error);
}

// Binary STL out, then back in through the mesh plugin: the same closed surface.
TEST(Brep, StlExportIsWatertightWithOutwardNormalsAndReadsBack) {
    const std::filesystem::path dir = std::filesystem::path(SOLID_TEST_OUTPUT) / "brep_export";
    std::filesystem::create_directories(dir);
    const Brep b = steppedHoleBlock();
    const std::filesystem::path path = dir / "block.stl";
    solid::writeStl(b, path);

    std::ifstream file(path, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    ASSERT_EQ(data.size(), 84u + 48u * 50u);
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);  // little-endian, as this machine
    ASSERT_EQ(count, 48u);
    double signedVolume = 0.0;
    std::vector<glm::vec3> corners;  // distinct, as written
    for (std::uint32_t t = 0; t < count; ++t) {
        float f[12];
        std::memcpy(f, data.data() + 84 + 50 * t, sizeof f);
        const glm::dvec3 n(f[0], f[1], f[2]), p0(f[3], f[4], f[5]), p1(f[6], f[7], f[8]), p2(f[9], f[10], f[11]);
        const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0);
        EXPECT_NEAR(glm::length(n), 1.0, 1e-6) << "triangle " << t;
        EXPECT_NEAR(glm::dot(n, glm::normalize(cross)), 1.0, 1e-6) << "the normal agrees with the winding, triangle " << t;
        signedVolume += glm::dot(p0, cross) / 6.0;
        for (const glm::dvec3& p : {p0, p1, p2})
            if (std::find(corners.begin(), corners.end(), glm::vec3(p)) == corners.end()) corners.push_back(glm::vec3(p));
    }
    EXPECT_EQ(corners.size(), 24u) << "each B-rep point written the same way in every triangle";
    EXPECT_NEAR(signedVolume, solid::volume(b), 1e-9) << "outward: the enclosed volume is positive";

    engine::BasicHostServices services(engine_test::fullRegistry());
    const engine::Properties properties(engine::parseJson(R"({"type": "mesh", "file": ")" + path.string() + R"("})", "t.json"),
                                        "geometry", dir);
    const auto geometry = std::dynamic_pointer_cast<engine::Geometry>(
        engine_test::fullRegistry().create(engine::Category::Geometry, properties, services));
    ASSERT_NE(geometry, nullptr);
    const engine::TriangleMesh* mesh = geometry->evaluate(0.0)->triangles();
    ASSERT_NE(mesh, nullptr);
    ASSERT_EQ(mesh->triangleCount(), 48u);
    ASSERT_EQ(mesh->positions.size(), corners.size()) << "every shared corner welded";
    for (const glm::vec3& p : mesh->positions)
        EXPECT_NE(std::find(corners.begin(), corners.end(), p), corners.end()) << "a welded vertex is a written corner";
    // The read-back mesh is a closed solid again.
    const std::vector<glm::dvec3> points(mesh->positions.begin(), mesh->positions.end());
    const BrepReport report = solid::validate(Brep::fromTriangles(points, mesh->indices));
    EXPECT_TRUE(report.valid()) << (report.violations.empty() ? "" : report.violations.front().message);
    EXPECT_NEAR(solid::volume(Brep::fromTriangles(points, mesh->indices)), solid::volume(b), 1e-5);
}

}  // namespace

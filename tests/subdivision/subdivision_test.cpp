// The subdivision library (plugins/libs/subdivision) against what is known of Catmull-Clark
// surfaces independently of OpenSubdiv: on a regular grid the limit surface is the uniform bicubic
// B-spline of the cage, a vertex's limit position follows from its one-ring, infinitely sharp
// creases between sharp corners are straight, and stencils reproduce affine maps.

#include <subdivision/subdivision.h>

#include <engine/error.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

using subdivision::Cage;
using subdivision::Subdivider;

// The cube [-1, 1]^3 as six quads, counter-clockwise from outside. Vertex i has x = bit 0,
// y = bit 1, z = bit 2 (0: -1, 1: +1).
Cage cubeCage() {
    Cage cage;
    for (int i = 0; i < 8; ++i) cage.positions.emplace_back(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f);
    const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& face : faces) {
        cage.faceSizes.push_back(4);
        cage.faceVertices.insert(cage.faceVertices.end(), face, face + 4);
    }
    return cage;
}

// An n x n grid of quads in x and y (vertex (i, j) at x = i, y = j) with random heights.
Cage gridCage(int n, unsigned seed) {
    Cage cage;
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> height(-1.0f, 1.0f);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) cage.positions.emplace_back(float(i), float(j), height(random));
    const auto index = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            cage.faceSizes.push_back(4);
            cage.faceVertices.insert(cage.faceVertices.end(), {index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
        }
    return cage;
}

// The centred uniform cubic B-spline basis function (support [-2, 2]).
double cubicBSpline(double t) {
    t = std::abs(t);
    if (t >= 2.0) return 0.0;
    if (t >= 1.0) return (2.0 - t) * (2.0 - t) * (2.0 - t) / 6.0;
    return (4.0 - 6.0 * t * t + 3.0 * t * t * t) / 6.0;
}

// The height of the grid cage's bicubic B-spline surface at (u, v), in double precision.
double bsplineHeight(const Cage& grid, int n, double u, double v) {
    double z = 0.0;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            z += cubicBSpline(u - i) * cubicBSpline(v - j) * double(grid.positions[std::size_t(j * (n + 1) + i)].z);
    return z;
}

// The refined quads of a subdivider without uvs (whose output vertices are its refined vertices),
// from its triangle pairs (q0, q1, q2), (q0, q2, q3).
std::vector<std::array<std::uint32_t, 4>> refinedQuads(const engine::TriangleMesh& mesh) {
    std::vector<std::array<std::uint32_t, 4>> quads;
    for (std::size_t t = 0; t < mesh.indices.size(); t += 6)
        quads.push_back({mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2], mesh.indices[t + 5]});
    return quads;
}

// The Catmull-Clark limit position of an interior vertex of an all-quad mesh from its one-ring
// (Halstead, Kass and DeRose 1993): (n^2 v + 4 sum(edge neighbours) + sum(face-opposite vertices))
// / (n (n + 5)), n the valence.
glm::dvec3 limitPosition(const std::vector<glm::vec3>& positions, const std::vector<std::array<std::uint32_t, 4>>& quads,
                         std::uint32_t vertex) {
    glm::dvec3 edges(0.0), opposite(0.0);
    int valence = 0;
    for (const auto& quad : quads) {
        for (int k = 0; k < 4; ++k) {
            if (quad[std::size_t(k)] != vertex) continue;
            ++valence;
            edges += glm::dvec3(positions[quad[std::size_t((k + 1) % 4)]]);  // each edge once: the next corner of each face
            opposite += glm::dvec3(positions[quad[std::size_t((k + 2) % 4)]]);
        }
    }
    const double n = valence;
    return (n * n * glm::dvec3(positions[vertex]) + 4.0 * edges + opposite) / (n * (n + 5.0));
}

std::uint32_t nearestVertex(const std::vector<glm::vec3>& positions, std::size_t count, glm::vec3 target) {
    std::uint32_t best = 0;
    for (std::size_t v = 1; v < count; ++v)
        if (glm::length(positions[v] - target) < glm::length(positions[best] - target)) best = std::uint32_t(v);
    return best;
}

std::string errorOf(const Cage& cage, int level, subdivision::Surface surface = subdivision::Surface::Refined) {
    try {
        Subdivider subdivider(cage, level, surface);
    } catch (const engine::Error& e) {
        return e.what();
    }
    return "";
}

TEST(Subdivision, RefinedCountsAreThoseOfCatmullClark) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    Cage mixed = cubeCage();
    // A triangle and a pentagon beside quads: an n-gon gives n quads.
    mixed.positions.emplace_back(0.0f, 0.0f, 2.0f);
    for (int level = 1; level <= 3; ++level) {
        const Subdivider cube(cubeCage(), level);
        const std::size_t quads = 6u * 4u << (2 * (level - 1));
        EXPECT_EQ(cube.mesh().triangleCount(), 2 * quads);
        EXPECT_EQ(subdivision::refinedTriangleCount(cubeCage(), level), 2 * quads);
        // Euler: a closed quad mesh of genus 0 has V = F + 2 vertices.
        EXPECT_EQ(cube.refinedVertexCount(), quads + 2);
    }
    Cage polygons;
    polygons.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0.5f, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 2, 0}};
    polygons.faceSizes = {5, 3};
    polygons.faceVertices = {0, 1, 2, 3, 4, 4, 3, 5};
    const Subdivider refined(polygons, 2);
    EXPECT_EQ(refined.mesh().triangleCount(), 2u * 8u * 4u);
    EXPECT_EQ(subdivision::refinedTriangleCount(polygons, 2), 2u * 8u * 4u);
}

// On a regular grid, Catmull-Clark is knot insertion into the uniform bicubic B-spline: the
// refined vertices are its control points at spacing 2^-level, so their limit positions (the
// (1 4 1)/6 tensor mask) lie on the cage's B-spline, and the refined vertices themselves approach it.
TEST(Subdivision, RegularGridIsTheBicubicBSpline) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const int n = 8;
    const Cage grid = gridCage(n, 7);
    double previousError = 1e9;
    for (int level = 2; level <= 5; ++level) {
        const Subdivider subdivider(grid, level);
        const engine::TriangleMesh& mesh = subdivider.mesh();
        const int steps = 1 << level;
        // Refined vertices by their grid position; x and y are linear in the parameters, which
        // Catmull-Clark reproduces, so interior vertices sit exactly on the finer grid.
        std::map<std::pair<int, int>, std::uint32_t> at;
        for (std::uint32_t v = 0; v < subdivider.refinedVertexCount(); ++v) {
            const glm::vec3 p = mesh.positions[v] * float(steps);
            const int i = int(std::lround(p.x)), j = int(std::lround(p.y));
            if (std::abs(p.x - float(i)) < 1e-3f && std::abs(p.y - float(j)) < 1e-3f) at[{i, j}] = v;
        }
        double worstMask = 0.0, worstVertex = 0.0;
        int checked = 0;
        // Away from the boundary, whose rules are not the B-spline's.
        for (int j = 3 * steps; j <= (n - 3) * steps; ++j)
            for (int i = 3 * steps; i <= (n - 3) * steps; ++i) {
                const double u = double(i) / steps, v = double(j) / steps;
                const double exact = bsplineHeight(grid, n, u, v);
                double masked = 0.0;
                for (int dj = -1; dj <= 1; ++dj)
                    for (int di = -1; di <= 1; ++di) {
                        const auto it = at.find({i + di, j + dj});
                        ASSERT_NE(it, at.end()) << "no refined vertex at grid position " << i + di << ", " << j + dj;
                        masked += (di == 0 ? 4.0 : 1.0) * (dj == 0 ? 4.0 : 1.0) / 36.0 * double(mesh.positions[it->second].z);
                    }
                worstMask = std::max(worstMask, std::abs(masked - exact));
                worstVertex = std::max(worstVertex, std::abs(double(mesh.positions[at.at({i, j})].z) - exact));
                ++checked;
            }
        EXPECT_GT(checked, 0);
        EXPECT_LT(worstMask, 1e-6) << "level " << level;  // float sums: about 1e-7
        // The control points approach the surface as O(h^2): a quarter per level.
        EXPECT_LT(worstVertex, 0.3 * previousError + 1e-5) << "level " << level;
        previousError = worstVertex;
    }
    EXPECT_LT(previousError, 1e-3);  // 4.4e-4 at level 5 (seed 7)
}

// The derivative of cubicBSpline.
double cubicBSplineDerivative(double t) {
    const double sign = t < 0.0 ? -1.0 : 1.0;
    t = std::abs(t);
    if (t >= 2.0) return 0.0;
    if (t >= 1.0) return -sign * (2.0 - t) * (2.0 - t) / 2.0;
    return sign * (-12.0 * t + 9.0 * t * t) / 6.0;
}

// Surface::Limit puts the refined vertices on the limit surface itself: on the regular grid the
// cage's bicubic B-spline, with its normal (from the basis derivatives, computed in the test).
TEST(Subdivision, LimitSurfaceIsTheBicubicBSplineWithItsNormals) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const int n = 8;
    const Cage grid = gridCage(n, 11);
    for (int level = 1; level <= 3; ++level) {
        const Subdivider subdivider(grid, level, subdivision::Surface::Limit);
        const engine::TriangleMesh& mesh = subdivider.mesh();
        int checked = 0;
        for (std::size_t v = 0; v < subdivider.refinedVertexCount(); ++v) {
            const glm::vec3 p = mesh.positions[v];
            if (p.x < 3.0f || p.x > n - 3.0f || p.y < 3.0f || p.y > n - 3.0f) continue;
            double z = 0.0, dzdu = 0.0, dzdv = 0.0;
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i <= n; ++i) {
                    const double h = grid.positions[std::size_t(j * (n + 1) + i)].z;
                    z += cubicBSpline(p.x - i) * cubicBSpline(p.y - j) * h;
                    dzdu += cubicBSplineDerivative(p.x - i) * cubicBSpline(p.y - j) * h;
                    dzdv += cubicBSpline(p.x - i) * cubicBSplineDerivative(p.y - j) * h;
                }
            ASSERT_NEAR(p.z, z, 1e-5) << "level " << level << ", vertex " << v;
            // x and y are the parameters, so the surface's normal is (-dz/du, -dz/dv, 1), normalised.
            const glm::dvec3 normal = glm::normalize(glm::dvec3(-dzdu, -dzdv, 1.0));
            ASSERT_LT(glm::length(glm::dvec3(mesh.normals[v]) - normal), 1e-4) << "level " << level << ", vertex " << v;
            ++checked;
        }
        EXPECT_GT(checked, 4 << (2 * level));
    }
}

// The limit position of a vertex is the same from its one-ring at every level; for the cube's
// valence-3 corners the formula on the cage gives (1/2, 1/2, 1/2) times the corner's signs.
TEST(Subdivision, CubeConvergesToTheCornersLimitInsideTheCube) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const Cage cube = cubeCage();
    std::vector<std::array<std::uint32_t, 4>> cageQuads;
    for (std::size_t f = 0; f < 6; ++f)
        cageQuads.push_back({cube.faceVertices[4 * f], cube.faceVertices[4 * f + 1], cube.faceVertices[4 * f + 2], cube.faceVertices[4 * f + 3]});
    const glm::dvec3 cornerLimit = limitPosition(cube.positions, cageQuads, 7);
    EXPECT_NEAR(cornerLimit.x, 0.5, 1e-12);
    double previousDistance = 1e9;
    for (int level = 1; level <= 5; ++level) {
        const Subdivider subdivider(cube, level);
        const engine::TriangleMesh& mesh = subdivider.mesh();
        const auto quads = refinedQuads(mesh);
        const std::uint32_t corner = nearestVertex(mesh.positions, subdivider.refinedVertexCount(), glm::vec3(1.0f));
        const glm::dvec3 limit = limitPosition(mesh.positions, quads, corner);
        EXPECT_LT(glm::length(limit - cornerLimit), 1e-6) << "level " << level;
        const double distance = glm::length(glm::dvec3(mesh.positions[corner]) - cornerLimit);
        EXPECT_LT(distance, previousDistance) << "level " << level;
        previousDistance = distance;
        // The limit surface has the corner at its limit, and normals on the side of the refined
        // quads' normals.
        const Subdivider onLimit(cube, level, subdivision::Surface::Limit);
        EXPECT_LT(glm::length(glm::dvec3(onLimit.mesh().positions[corner]) - cornerLimit), 1e-6) << "level " << level;
        for (std::size_t v = 0; v < subdivider.refinedVertexCount(); ++v)
            ASSERT_GT(glm::dot(onLimit.mesh().normals[v], mesh.normals[v]), 0.9f) << "vertex " << v << " at level " << level;
        // The convex hull property: the surface stays in the cage's hull, and each refined vertex
        // is no nearer the centre than the face centres' limit (computed from their ring).
        const std::uint32_t faceCentre = nearestVertex(mesh.positions, subdivider.refinedVertexCount(), glm::vec3(0, 0, 1));
        const double faceCentreLimit = limitPosition(mesh.positions, quads, faceCentre).z;
        for (std::size_t v = 0; v < subdivider.refinedVertexCount(); ++v) {
            const glm::vec3 p = mesh.positions[v];
            ASSERT_LE(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}), 1.0f + 1e-6f);
            ASSERT_GE(glm::length(glm::dvec3(p)), faceCentreLimit - 1e-2) << "vertex " << v << " at level " << level;
        }
    }
}

// The top face's four edges creased infinitely sharp and its corners sharp: each edge is a crease
// curve between two interpolated corners, that is the straight edge itself, so 4 * 2^level refined
// vertices lie on the top square's outline; semi-sharp creases lie between that and smooth.
TEST(Subdivision, SharpCreasesKeepTheirVerticesOnTheCagesEdges) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const auto onTopOutline = [](glm::vec3 p) {
        const float e = 1e-5f;
        return std::abs(p.z - 1.0f) < e && ((std::abs(std::abs(p.x) - 1.0f) < e && std::abs(p.y) <= 1.0f + e) ||
                                            (std::abs(std::abs(p.y) - 1.0f) < e && std::abs(p.x) <= 1.0f + e));
    };
    const auto creased = [](float sharpness) {
        Cage cage = cubeCage();
        for (const auto& [a, b] : {std::pair{4u, 5u}, {5u, 7u}, {7u, 6u}, {6u, 4u}}) cage.creases.push_back({a, b, sharpness});
        for (std::uint32_t v : {4u, 5u, 6u, 7u}) cage.corners.push_back({v, subdivision::kInfinitelySharp});
        return cage;
    };
    const int level = 3;
    const Subdivider sharp(creased(subdivision::kInfinitelySharp), level);
    int onOutline = 0;
    for (std::size_t v = 0; v < sharp.refinedVertexCount(); ++v) onOutline += onTopOutline(sharp.mesh().positions[v]);
    EXPECT_EQ(onOutline, 4 << level);

    // The midpoint of the top edge y = -1 (from (-1, -1, 1) to (1, -1, 1)) pulls further into the
    // cube the smoother the crease.
    double previous = -1.0;
    for (float sharpness : {subdivision::kInfinitelySharp, 2.0f, 1.0f, 0.0f}) {
        const Subdivider subdivider(creased(sharpness), level);
        const std::uint32_t mid = nearestVertex(subdivider.mesh().positions, subdivider.refinedVertexCount(), glm::vec3(0, -1, 1));
        const double inward = glm::length(glm::dvec3(subdivider.mesh().positions[mid]) - glm::dvec3(0, -1, 1));
        EXPECT_GT(inward, previous) << "sharpness " << sharpness;
        previous = inward;
    }
    EXPECT_GT(previous, 0.05);
}

// Stencil weights sum to one and are fixed: evaluate() of a rigidly moved cage is the moved rest
// mesh, normals included; a twisted cage gives something else (the evaluation reads its input).
TEST(Subdivision, EvaluateMovesTheCageThroughTheStencils) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const Cage cage = gridCage(6, 3);
    const Subdivider subdivider(cage, 3);
    const glm::mat4 motion = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(3, -2, 1)), 0.7f, glm::normalize(glm::vec3(1, 2, 3)));
    std::vector<glm::vec3> moved;
    for (const glm::vec3& p : cage.positions) moved.push_back(glm::vec3(motion * glm::vec4(p, 1.0f)));
    engine::TriangleMesh frame = subdivider.mesh();
    subdivider.evaluate(moved, frame);
    const engine::TriangleMesh& rest = subdivider.mesh();
    for (std::size_t v = 0; v < rest.positions.size(); ++v) {
        ASSERT_LT(glm::length(frame.positions[v] - glm::vec3(motion * glm::vec4(rest.positions[v], 1.0f))), 1e-4f) << v;
        ASSERT_LT(glm::length(frame.normals[v] - glm::mat3(motion) * rest.normals[v]), 1e-3f) << v;
    }
    EXPECT_EQ(frame.indices, rest.indices);
    for (glm::vec3& p : moved) p = glm::vec3(p.x, p.y + 0.1f * p.x * p.x, p.z);
    subdivider.evaluate(moved, frame);
    EXPECT_GT(glm::length(frame.positions[0] - glm::vec3(motion * glm::vec4(rest.positions[0], 1.0f))), 1e-3f);

    std::vector<glm::vec3> tooFew(subdivider.inputSize() - 1);
    EXPECT_THROW(subdivider.evaluate(tooFew, frame), engine::Error);
}

// uvs are face-varying: linear uvs on a grid stay linear inside it (the refined uv is the refined
// vertex's x, y over the grid size), and a seam splits a vertex into copies at the same place.
TEST(Subdivision, UvsAreFaceVaryingWithSeams) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const int n = 6;
    Cage grid = gridCage(n, 5);
    for (const glm::vec3& p : grid.positions) grid.uvs.emplace_back(p.x / n, p.y / n);
    grid.faceUvs = grid.faceVertices;
    const Subdivider smooth(grid, 2);
    EXPECT_EQ(smooth.mesh().positions.size(), smooth.refinedVertexCount());
    for (std::size_t v = 0; v < smooth.refinedVertexCount(); ++v) {
        const glm::vec3 p = smooth.mesh().positions[v];
        if (p.x < 1.5f || p.x > n - 1.5f || p.y < 1.5f || p.y > n - 1.5f) continue;
        ASSERT_LT(glm::length(smooth.mesh().uvs[v] - glm::vec2(p.x, p.y) / float(n)), 1e-5f) << v;
    }

    // Each face its own uvs (a seam along every cage edge).
    Cage seams = grid;
    seams.uvs.clear();
    for (std::size_t k = 0; k < seams.faceVertices.size(); ++k) {
        seams.uvs.emplace_back(float(k % 4 == 1 || k % 4 == 2), float(k % 4 >= 2));
        seams.faceUvs[k] = std::uint32_t(k);
    }
    const Subdivider split(seams, 2);
    const engine::TriangleMesh& mesh = split.mesh();
    EXPECT_GT(mesh.positions.size(), split.refinedVertexCount());
    EXPECT_EQ(mesh.uvs.size(), mesh.positions.size());
    // Same surface as without uvs: every output vertex is at a refined vertex of the smooth one.
    for (const glm::vec3& p : mesh.positions)
        ASSERT_LT(glm::length(smooth.mesh().positions[nearestVertex(smooth.mesh().positions, smooth.refinedVertexCount(), p)] - p), 1e-5f);
    for (const glm::vec2& uv : mesh.uvs) ASSERT_TRUE(uv.x >= -1e-6f && uv.x <= 1 + 1e-6f && uv.y >= -1e-6f && uv.y <= 1 + 1e-6f);
}

// A triangle mesh split at its seams (a cube of 12 triangles, each face its own 4 vertices) is
// one closed cage of 8 vertices, and the surface is the same as the welded mesh's.
TEST(Subdivision, TriangleMeshesAreWeldedIntoOneCage) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    const Cage cube = cubeCage();
    engine::TriangleMesh split;
    for (std::size_t f = 0; f < 6; ++f) {
        const auto base = std::uint32_t(split.positions.size());
        for (int k = 0; k < 4; ++k) split.positions.push_back(cube.positions[cube.faceVertices[4 * f + std::size_t(k)]]);
        split.indices.insert(split.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        split.faceMaterials.insert(split.faceMaterials.end(), 2, std::uint32_t(f % 2));
    }
    const Cage welded = subdivision::cageFromTriangles(split);
    EXPECT_EQ(welded.positions.size(), 8u);
    EXPECT_EQ(welded.faceCount(), 12u);
    const Subdivider subdivider(welded, 2);
    EXPECT_LE(subdivider.inputSize(), split.positions.size());
    // Closed: every edge of the refined triangles is shared by exactly two of them.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    const engine::TriangleMesh& mesh = subdivider.mesh();
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.indices[t + std::size_t(k)], b = mesh.indices[t + std::size_t((k + 1) % 3)];
            ++edges[{std::min(a, b), std::max(a, b)}];
        }
    for (const auto& [edge, count] : edges) ASSERT_EQ(count, 2);
    EXPECT_EQ(mesh.faceMaterials.size(), mesh.triangleCount());
    EXPECT_EQ(std::set<std::uint32_t>(mesh.faceMaterials.begin(), mesh.faceMaterials.end()), (std::set<std::uint32_t>{0, 1}));
    // The split mesh's own positions move the welded cage.
    std::vector<glm::vec3> scaled = split.positions;
    for (glm::vec3& p : scaled) p *= 2.0f;
    engine::TriangleMesh frame = mesh;
    subdivider.evaluate(scaled, frame);
    EXPECT_LT(glm::length(frame.positions[5] - 2.0f * mesh.positions[5]), 1e-5f);
}

// Topology OpenSubdiv takes but a careful modeller avoids: an edge of three faces, a face wound
// against its neighbours, a vertex no face uses, two fans sharing one vertex. Each refines to
// finite positions and normals (OpenSubdiv tags such parts non-manifold and keeps them sharp).
TEST(Subdivision, NonManifoldCagesRefineToFiniteMeshes) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    std::vector<Cage> cages;
    Cage fin;  // three quads on the edge 0-1
    fin.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 0}, {0, -1, 0}, {1, 0, 1}, {0, 0, 1}};
    fin.faceSizes = {4, 4, 4};
    fin.faceVertices = {0, 1, 2, 3, 1, 0, 5, 4, 0, 1, 6, 7};
    cages.push_back(fin);
    Cage flipped = gridCage(3, 2);  // the middle quad wound the other way
    std::reverse(flipped.faceVertices.begin() + 16, flipped.faceVertices.begin() + 20);
    cages.push_back(flipped);
    Cage isolated = cubeCage();
    isolated.positions.emplace_back(5.0f, 5.0f, 5.0f);
    cages.push_back(isolated);
    Cage bowtie;  // two triangles touching at vertex 0 only
    bowtie.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
    bowtie.faceSizes = {3, 3};
    bowtie.faceVertices = {0, 1, 2, 0, 3, 4};
    cages.push_back(bowtie);
    for (std::size_t c = 0; c < cages.size(); ++c) {
        const Subdivider subdivider(cages[c], 2);
        const engine::TriangleMesh& mesh = subdivider.mesh();
        EXPECT_EQ(mesh.triangleCount(), subdivision::refinedTriangleCount(cages[c], 2)) << "cage " << c;
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            ASSERT_TRUE(std::isfinite(mesh.positions[v].x) && std::isfinite(mesh.positions[v].y) && std::isfinite(mesh.positions[v].z))
                << "cage " << c << ", vertex " << v;
            ASSERT_NEAR(glm::length(mesh.normals[v]), 1.0f, 1e-4f) << "cage " << c << ", vertex " << v;
        }
        for (std::uint32_t index : mesh.indices) ASSERT_LT(index, mesh.positions.size());
    }
}

TEST(Subdivision, BadCagesAndLevelsAreErrors) {
    if (!subdivision::kAvailable) GTEST_SKIP() << "built without OpenSubdiv";
    EXPECT_NE(errorOf(cubeCage(), 0).find("level 0 is not in [1, 6]"), std::string::npos);
    EXPECT_NE(errorOf(cubeCage(), 7).find("level 7"), std::string::npos);
    Cage cage = cubeCage();
    cage.faceVertices[3] = 8;
    EXPECT_NE(errorOf(cage, 1).find("face 0 refers to vertex 8 of 8"), std::string::npos);
    cage = cubeCage();
    cage.faceVertices[1] = 0;
    EXPECT_NE(errorOf(cage, 1).find("face 0 has vertex 0 twice"), std::string::npos);
    cage = cubeCage();
    cage.faceSizes[0] = 2;
    EXPECT_NE(errorOf(cage, 1).find("face 0 has 2 vertices"), std::string::npos);
    cage = cubeCage();
    cage.creases.push_back({0, 7, 1.0f});  // a diagonal of the cube, not an edge
    EXPECT_NE(errorOf(cage, 1).find("crease 0 (vertices 0 and 7) is not an edge"), std::string::npos);
    cage = cubeCage();
    cage.creases.push_back({0, 1, -1.0f});
    EXPECT_NE(errorOf(cage, 1).find("sharpness"), std::string::npos);
    cage = cubeCage();
    cage.positions[2].y = NAN;
    EXPECT_NE(errorOf(cage, 1).find("vertex 2 is not finite"), std::string::npos);
    cage = cubeCage();
    cage.faceUvs = {0, 1};
    EXPECT_NE(errorOf(cage, 1).find("2 uv indices for 24 face corners"), std::string::npos);
    // Past the triangle limit: refused before refining (the cube's 24 corners at level 6 are 49152
    // triangles, within it; a grid of 64^2 quads at level 6 is 2^25, past it).
    EXPECT_EQ(errorOf(cubeCage(), 6), "");
    const Cage big = gridCage(64, 1);
    EXPECT_GT(subdivision::refinedTriangleCount(big, 6), subdivision::kMaxRefinedTriangles);
    EXPECT_NE(errorOf(big, 6).find("more than the"), std::string::npos);
    // At level 4, 2^21 triangles: within the refined surface's budget, past the limit surface's.
    EXPECT_EQ(subdivision::refinedTriangleCount(big, 4), std::size_t(1) << 21);
    EXPECT_NE(errorOf(big, 4, subdivision::Surface::Limit).find("2097152 triangles, more than the 1048576 allowed"), std::string::npos);
}

}  // namespace

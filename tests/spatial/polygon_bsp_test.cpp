// The polygon BSP tree (plugins/libs/spatial): its back-to-front order is the painter's order
// along every ray from the eye, where sorting by distance is not, and its pieces cover the
// input exactly.

#include <spatial/polygon_bsp.h>

#include <engine/error.h>

#include <gtest/gtest.h>

#include <random>

namespace {

// Large random triangles in the unit cube: many cross each other, so no order of whole
// triangles is right from every eye.
std::vector<spatial::BspPolygon> crossingTriangles(int count, std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<spatial::BspPolygon> polygons;
    for (int i = 0; i < count; ++i) {
        spatial::BspPolygon polygon{{}, std::uint32_t(i)};
        for (int v = 0; v < 3; ++v) polygon.vertices.push_back({unit(random), unit(random), unit(random)});
        polygons.push_back(polygon);
    }
    return polygons;
}

// The distance along the ray to a convex polygon (a fan of triangles), or -1 for a miss.
float hitDistance(const spatial::BspPolygon& polygon, const glm::vec3& origin, const glm::vec3& direction) {
    for (std::size_t i = 1; i + 1 < polygon.vertices.size(); ++i) {
        const glm::vec3 a = polygon.vertices[0], e1 = polygon.vertices[i] - a, e2 = polygon.vertices[i + 1] - a;
        const glm::vec3 h = glm::cross(direction, e2);
        const float det = glm::dot(e1, h);
        if (std::abs(det) < 1e-12f) continue;
        const glm::vec3 s = origin - a;
        const float u = glm::dot(s, h) / det;
        const glm::vec3 q = glm::cross(s, e1);
        const float v = glm::dot(direction, q) / det;
        if (u < 0.0f || v < 0.0f || u + v > 1.0f) continue;
        const float t = glm::dot(e2, q) / det;
        if (t > 0.0f) return t;
    }
    return -1.0f;
}

// Pairs of pieces that a ray from the eye meets in one order and `order` draws the other way
// round (the nearer drawn first), over random rays; hits closer together than `gap` are
// not judged (they meet where pieces cross).
int paintersOrderViolations(const std::vector<spatial::BspPolygon>& pieces, const std::vector<std::uint32_t>& order,
                            const glm::vec3& eye, std::mt19937& random, int rays) {
    std::vector<std::size_t> drawnAt(pieces.size());
    for (std::size_t position = 0; position < order.size(); ++position) drawnAt[order[position]] = position;
    std::normal_distribution<float> normal;
    const float gap = 1e-3f;
    int violations = 0;
    for (int ray = 0; ray < rays; ++ray) {
        const glm::vec3 target = glm::vec3(0.5f) + 0.3f * glm::vec3(normal(random), normal(random), normal(random));
        const glm::vec3 direction = glm::normalize(target - eye);
        std::vector<std::pair<float, std::size_t>> hits;  // (distance, drawn at)
        for (std::size_t i = 0; i < pieces.size(); ++i) {
            const float t = hitDistance(pieces[i], eye, direction);
            if (t > 0.0f) hits.push_back({t, drawnAt[i]});
        }
        std::sort(hits.begin(), hits.end());
        for (std::size_t i = 0; i < hits.size(); ++i)
            for (std::size_t j = i + 1; j < hits.size(); ++j)
                if (hits[j].first - hits[i].first > gap && hits[i].second < hits[j].second) ++violations;
    }
    return violations;
}

float area(const spatial::BspPolygon& polygon) {
    glm::vec3 sum(0.0f);
    for (std::size_t i = 1; i + 1 < polygon.vertices.size(); ++i)
        sum += glm::cross(polygon.vertices[i] - polygon.vertices[0], polygon.vertices[i + 1] - polygon.vertices[0]);
    return 0.5f * glm::length(sum);
}

TEST(PolygonBsp, BackToFrontIsThePaintersOrderFromAnyEye) {
    const std::vector<spatial::BspPolygon> triangles = crossingTriangles(40, 3);
    spatial::PolygonBsp bsp;
    bsp.build(triangles);
    EXPECT_GT(bsp.fragments().size(), triangles.size());  // crossing triangles had to be split
    std::mt19937 random(5);
    std::uniform_real_distribution<float> coordinate(-2.0f, 3.0f);
    for (int eyeIndex = 0; eyeIndex < 12; ++eyeIndex) {
        // Outside the cube and, for the last few, inside it among the triangles.
        const glm::vec3 eye = eyeIndex < 8 ? glm::vec3(coordinate(random), coordinate(random), coordinate(random)) * 2.0f
                                           : glm::vec3(0.5f) + 0.2f * glm::vec3(coordinate(random), coordinate(random), coordinate(random));
        const std::vector<std::uint32_t> order = bsp.backToFront(eye);
        ASSERT_EQ(order.size(), bsp.fragments().size());
        std::vector<std::uint32_t> sorted = order;
        std::sort(sorted.begin(), sorted.end());
        for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);  // every piece once
        EXPECT_EQ(paintersOrderViolations(bsp.fragments(), order, eye, random, 400), 0) << "eye " << eyeIndex;
    }
}

TEST(PolygonBsp, SortingByDistanceIsNotThePaintersOrder) {
    // What the check above would catch: the same pieces sorted far to near by their centroids'
    // distance, the usual approximation, break the painter's order where pieces cross.
    const std::vector<spatial::BspPolygon> triangles = crossingTriangles(40, 3);
    const glm::vec3 eye(3.0f, 2.5f, -2.0f);
    std::vector<std::uint32_t> order(triangles.size());
    const auto centroidDistance = [&](std::uint32_t i) {
        const auto& v = triangles[i].vertices;
        return glm::length((v[0] + v[1] + v[2]) / 3.0f - eye);
    };
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return centroidDistance(a) > centroidDistance(b); });
    std::mt19937 random(5);
    EXPECT_GT(paintersOrderViolations(triangles, order, eye, random, 400), 0);
}

TEST(PolygonBsp, PiecesCoverEachPolygonExactly) {
    const std::vector<spatial::BspPolygon> triangles = crossingTriangles(40, 9);
    spatial::PolygonBsp bsp;
    bsp.build(triangles);
    std::vector<double> pieceArea(triangles.size(), 0.0);
    for (const spatial::BspPolygon& piece : bsp.fragments()) {
        ASSERT_LT(piece.id, triangles.size());
        pieceArea[piece.id] += area(piece);
    }
    for (std::size_t i = 0; i < triangles.size(); ++i) EXPECT_NEAR(pieceArea[i], area(triangles[i]), 1e-5 + 1e-4 * area(triangles[i])) << "triangle " << i;
}

TEST(PolygonBsp, ParallelPlanesOneLevelEachAndCoplanarPieces) {
    // Ten thousand parallel squares make a tree one level per plane: the build and the
    // traversal must not recurse that deep. Two squares share each plane.
    std::vector<spatial::BspPolygon> squares;
    for (int i = 0; i < 10000; ++i)
        for (const float x : {0.0f, 2.0f}) {
            const float z = float((i * 7919) % 10000);  // out of order
            squares.push_back({{{x, 0, z}, {x + 1, 0, z}, {x + 1, 1, z}, {x, 1, z}}, std::uint32_t(squares.size())});
        }
    spatial::PolygonBsp bsp;
    bsp.build(squares);
    ASSERT_EQ(bsp.fragments().size(), squares.size());
    const std::vector<std::uint32_t> order = bsp.backToFront(glm::vec3(0.5f, 0.5f, -10.0f));
    for (std::size_t i = 1; i < order.size(); ++i)
        ASSERT_GE(bsp.fragments()[order[i - 1]].vertices[0].z, bsp.fragments()[order[i]].vertices[0].z) << "at " << i;
}

TEST(PolygonBsp, BadPolygonsAndParametersAreErrors) {
    const auto message = [](const std::vector<spatial::BspPolygon>& polygons, const spatial::PolygonBspParameters& parameters = {}) {
        try {
            spatial::PolygonBsp().build(polygons, parameters);
        } catch (const engine::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const spatial::BspPolygon good{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 0};
    EXPECT_NE(message({good, {{{0, 0, 0}, {1, 0, 0}}, 1}}).find("polygon 1 has 2 vertices"), std::string::npos);
    EXPECT_NE(message({{{{0, 0, 0}, {1, 0, 0}, {0, std::nanf(""), 0}}, 0}}).find("polygon 0 has a vertex that is not finite"), std::string::npos);
    EXPECT_NE(message({good}, {0, 8.0f, 1e-5f}).find("candidates must be at least 1"), std::string::npos);
    EXPECT_NE(message({good}, {16, -1.0f, 1e-5f}).find("splitWeight"), std::string::npos);
    EXPECT_NE(message({good}, {16, 8.0f, 0.5f}).find("planeTolerance"), std::string::npos);
    // Zero area: left out, not an error.
    spatial::PolygonBsp bsp;
    bsp.build(std::vector<spatial::BspPolygon>{good, {{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, 1}});
    EXPECT_EQ(bsp.fragments().size(), 1u);
}

}  // namespace

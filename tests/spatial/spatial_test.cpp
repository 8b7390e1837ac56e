// The spatial library's octree and quadtree (plugins/libs/spatial) against brute force on random
// points and boxes: every query gives exactly the items a scan of all of them gives, in the same
// order.

#include <spatial/region_tree.h>

#include <engine/error.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace {

// Points in a flattened cloud with clusters and exact duplicates, which push cells to the
// depth limit.
std::vector<glm::vec3> randomPoints(int count, std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<glm::vec3> points;
    for (int i = 0; i < count; ++i) {
        if (i % 10 == 9) {
            points.push_back(points[std::size_t(i / 2)]);  // a duplicate
            continue;
        }
        const float x = unit(random), y = unit(random), z = unit(random);
        points.push_back(i % 3 ? glm::vec3(10.0f * x, 2.0f * y, 10.0f * z) : glm::vec3(5.0f + 0.01f * x, 1.0f + 0.01f * y, 5.0f + 0.01f * z));
    }
    return points;
}

// Boxes of many sizes, a few flat or large.
std::vector<engine::Bounds3> randomBoxes(int count, std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<engine::Bounds3> boxes;
    for (int i = 0; i < count; ++i) {
        const glm::vec3 lower(10.0f * unit(random), 10.0f * unit(random), 10.0f * unit(random));
        glm::vec3 size = glm::vec3(unit(random), unit(random), unit(random)) * (i % 17 == 0 ? 5.0f : 0.3f);
        if (i % 5 == 0) size.y = 0.0f;
        boxes.push_back({lower, lower + size});
    }
    return boxes;
}

std::vector<engine::Bounds3> pointBoxes(const std::vector<glm::vec3>& points) {
    std::vector<engine::Bounds3> boxes;
    for (const glm::vec3& p : points) boxes.push_back({p, p});
    return boxes;
}

glm::vec3 randomQueryPoint(std::mt19937& random) {
    std::uniform_real_distribution<float> coordinate(-1.0f, 11.0f);
    return {coordinate(random), coordinate(random) * 0.3f, coordinate(random)};
}

template <class Box, class Vector>
std::vector<std::uint32_t> bruteWithinRadius(const std::vector<Box>& boxes, const Vector& c, float r) {
    std::vector<std::uint32_t> found;
    for (std::uint32_t i = 0; i < boxes.size(); ++i)
        if (spatial::squaredDistance(c, boxes[i]) <= r * r) found.push_back(i);
    return found;
}

template <class Box>
std::vector<std::uint32_t> bruteOverlapping(const std::vector<Box>& boxes, const Box& box) {
    std::vector<std::uint32_t> found;
    for (std::uint32_t i = 0; i < boxes.size(); ++i)
        if (spatial::overlaps(boxes[i], box)) found.push_back(i);
    return found;
}

// The k nearest by (distance, index), as a full sort of every item gives them.
template <class Box, class Vector>
std::vector<std::uint32_t> bruteNearest(const std::vector<Box>& boxes, const Vector& p, std::size_t k) {
    std::vector<std::uint32_t> order(boxes.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        const float da = spatial::squaredDistance(p, boxes[a]), db = spatial::squaredDistance(p, boxes[b]);
        return da != db ? da < db : a < b;
    });
    order.resize(std::min(k, order.size()));
    return order;
}

std::vector<std::uint32_t> indices(const std::vector<spatial::Neighbour>& neighbours) {
    std::vector<std::uint32_t> result;
    for (const spatial::Neighbour& n : neighbours) result.push_back(n.index);
    return result;
}

// The quadtree's data: the 3D sets seen along z (the boxes' flat ones stay flat).
glm::vec2 alongZ(const glm::vec3& p) { return {p.x, p.y}; }
std::vector<glm::vec2> alongZ(const std::vector<glm::vec3>& points) {
    std::vector<glm::vec2> result;
    for (const glm::vec3& p : points) result.push_back(alongZ(p));
    return result;
}
std::vector<spatial::Bounds2> alongZ(const std::vector<engine::Bounds3>& boxes) {
    std::vector<spatial::Bounds2> result;
    for (const engine::Bounds3& b : boxes) result.push_back({alongZ(b.lower), alongZ(b.upper)});
    return result;
}

template <int D>
typename spatial::RegionTree<D>::Vector queryPoint(std::mt19937& random) {
    if constexpr (D == 3) return randomQueryPoint(random);
    else return alongZ(randomQueryPoint(random));
}

// Every query over one item set, against brute force.
template <int D>
void expectQueriesMatchBruteForce(const spatial::RegionTree<D>& tree, const std::vector<typename spatial::RegionTree<D>::Box>& boxes,
                                  std::uint32_t seed) {
    using Vector = typename spatial::RegionTree<D>::Vector;
    using Box = typename spatial::RegionTree<D>::Box;
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::size_t found = 0;
    for (int q = 0; q < 80; ++q) {
        const Vector p = q % 4 == 0 ? boxes[std::size_t(q) % boxes.size()].lower : queryPoint<D>(random);
        const float radius = 0.05f + 1.5f * unit(random);
        const std::vector<std::uint32_t> expected = bruteWithinRadius(boxes, p, radius);
        EXPECT_EQ(tree.withinRadius(p, radius), expected) << "radius query " << q;
        found += expected.size();
        const std::vector<std::uint32_t> nearest = bruteNearest(boxes, p, 40);
        for (const std::size_t k : {std::size_t(1), std::size_t(7), std::size_t(40)})
            EXPECT_EQ(indices(tree.nearest(p, k)), std::vector<std::uint32_t>(nearest.begin(), nearest.begin() + k))
                << "k = " << k << ", query " << q;
        Vector size;
        for (int axis = 0; axis < D; ++axis) size[axis] = 1.2f * unit(random);
        const Box box{p, p + size};
        EXPECT_EQ(tree.overlapping(box), bruteOverlapping(boxes, box)) << "box query " << q;
        EXPECT_EQ(tree.containing(p), bruteOverlapping(boxes, Box{p, p})) << "point query " << q;
    }
    EXPECT_GT(found, 80u) << "the radius queries should find something";
}

TEST(SpatialOctree, PointQueriesMatchBruteForce) {
    const std::vector<glm::vec3> points = randomPoints(3000, 1);
    spatial::Octree tree;
    tree.build(points);
    EXPECT_EQ(tree.size(), points.size());
    EXPECT_GT(tree.depth(), 3);
    EXPECT_LE(tree.depth(), spatial::RegionTreeParameters{}.maxDepth);
    expectQueriesMatchBruteForce(tree, pointBoxes(points), 2);
}

TEST(SpatialOctree, BoxQueriesMatchBruteForce) {
    const std::vector<engine::Bounds3> boxes = randomBoxes(2000, 3);
    spatial::Octree tree;
    tree.build(boxes, {.leafSize = 2, .maxDepth = 10});
    expectQueriesMatchBruteForce(tree, boxes, 4);
}

// Frustums of cameras looking into the data from around it: the tree lists exactly the items
// the same conservative box test accepts when run on every item.
TEST(SpatialOctree, FrustumQueriesMatchBruteForce) {
    const std::vector<engine::Bounds3> boxes = randomBoxes(2000, 11);
    spatial::Octree tree;
    tree.build(boxes);
    std::mt19937 random(12);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::size_t inside = 0;
    for (int q = 0; q < 40; ++q) {
        const glm::vec3 eye(-5.0f + 20.0f * unit(random), 2.0f + 6.0f * unit(random), -5.0f + 20.0f * unit(random));
        const glm::vec3 target(10.0f * unit(random), 1.0f, 10.0f * unit(random));
        const glm::mat4 clipFromWorld = glm::perspective(glm::radians(20.0f + 50.0f * unit(random)), 1.5f, 0.1f, 8.0f + 10.0f * unit(random)) *
                                        glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f));
        std::vector<std::uint32_t> expected;
        for (std::uint32_t i = 0; i < boxes.size(); ++i)
            if (!engine::outsideClipVolume(boxes[i], clipFromWorld)) expected.push_back(i);
        EXPECT_EQ(tree.inFrustum(clipFromWorld), expected) << "frustum " << q;
        inside += expected.size();
    }
    // The frustums must see some of the items and miss others for the check to mean anything.
    EXPECT_GT(inside, 40u * 20u);
    EXPECT_LT(inside, 40u * boxes.size() / 2);
}

TEST(SpatialOctree, NearestGivesDistancesInOrderAndAllItemsWhenKIsLarge) {
    const std::vector<glm::vec3> points = randomPoints(200, 5);
    spatial::Octree tree;
    tree.build(points, {.leafSize = 1, .maxDepth = 24});
    const std::vector<spatial::Neighbour> all = tree.nearest({5.0f, 1.0f, 5.0f}, 1000);
    ASSERT_EQ(all.size(), points.size());
    for (std::size_t i = 1; i < all.size(); ++i) EXPECT_LE(all[i - 1].squaredDistance, all[i].squaredDistance);
    EXPECT_TRUE(tree.nearest({0.0f, 0.0f, 0.0f}, 0).empty());
}

TEST(SpatialOctree, MemoryIsLinearInTheItems) {
    // Items are never copied into several cells: the tree holds each box once, one index per
    // item and a few nodes per leaf of leafSize items, whatever the clustering.
    const std::vector<glm::vec3> points = randomPoints(20000, 6);
    spatial::Octree tree;
    tree.build(points);
    EXPECT_LT(tree.memoryBytes(), points.size() * 64);
}

TEST(SpatialQuadtree, PointQueriesMatchBruteForce) {
    const std::vector<glm::vec2> points = alongZ(randomPoints(3000, 21));
    spatial::Quadtree tree;
    tree.build(points);
    EXPECT_GT(tree.depth(), 3);
    expectQueriesMatchBruteForce(tree, alongZ(pointBoxes(randomPoints(3000, 21))), 22);
}

TEST(SpatialQuadtree, BoxQueriesMatchBruteForce) {
    const std::vector<spatial::Bounds2> boxes = alongZ(randomBoxes(2000, 23));
    spatial::Quadtree tree;
    tree.build(boxes, {.leafSize = 2, .maxDepth = 10});
    expectQueriesMatchBruteForce(tree, boxes, 24);
}

TEST(SpatialOctree, BadParametersAndEmptyBoxesAreErrors) {
    spatial::Octree tree;
    const std::vector<glm::vec3> points = randomPoints(10, 7);
    EXPECT_THROW(tree.build(points, {.leafSize = 0, .maxDepth = 4}), engine::Error);
    EXPECT_THROW(tree.build(points, {.leafSize = 4, .maxDepth = 25}), engine::Error);
    const std::vector<engine::Bounds3> withEmpty = {engine::Bounds3{}};
    EXPECT_THROW(tree.build(withEmpty), engine::Error);
    tree.build(std::vector<glm::vec3>{});
    EXPECT_TRUE(tree.withinRadius({0.0f, 0.0f, 0.0f}, 1.0f).empty());
    EXPECT_TRUE(tree.nearest({0.0f, 0.0f, 0.0f}, 3).empty());
}

}  // namespace

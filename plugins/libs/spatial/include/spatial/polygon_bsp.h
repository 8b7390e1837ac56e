#pragma once

// A polygon BSP tree (Fuchs, Kedem and Naylor 1980; docs/acceleration.md, "Polygon BSP
// tree"): convex polygons split by each other's planes until every node's plane has all of
// one subtree's pieces in front and the other's behind. Traversed from an eye point, far
// subtree first, it lists the pieces back to front, which is the order in which transparent
// surfaces must be composited, from any viewpoint and without re-sorting, even where
// polygons cross each other (sorting by distance gets those wrong).

#include <engine/math.h>

#include <cstdint>
#include <span>
#include <vector>

namespace spatial {

// A convex planar polygon; `id` is the caller's (a triangle or material index) and survives
// splitting.
struct BspPolygon {
    std::vector<glm::vec3> vertices;
    std::uint32_t id = 0;
};

struct PolygonBspParameters {
    // Splitter choice: of up to this many polygons (evenly spaced in the input), the plane
    // with the least cost splits * splitWeight + |front - back| is taken.
    int candidates = 16;
    float splitWeight = 8.0f;
    // Vertices within this distance of a plane (relative to the input's size) are on it.
    float planeTolerance = 1e-5f;
};

class PolygonBsp {
public:
    // Throws engine::Error for a polygon with fewer than three vertices or non-finite ones,
    // and for parameters out of range. Polygons of zero area are left out.
    void build(std::span<const BspPolygon> polygons, const PolygonBspParameters& parameters = {});

    // The pieces the input was cut into: each convex, with its polygon's id.
    const std::vector<BspPolygon>& fragments() const { return fragments_; }
    std::size_t nodeCount() const { return nodes_.size(); }

    // Indices into fragments(), back to front as seen from `eye`. Pieces in a plane through
    // the eye are listed too (they are seen edge on).
    std::vector<std::uint32_t> backToFront(const glm::vec3& eye) const;

private:
    struct Node {
        glm::vec3 normal;
        float offset = 0.0f;            // the plane is dot(normal, x) = offset
        std::uint32_t firstFragment = 0;  // the pieces in the plane
        std::uint32_t fragmentCount = 0;
        std::int32_t front = -1, back = -1;  // child nodes, -1 for none
    };

    void buildNode(std::vector<BspPolygon> polygons, const PolygonBspParameters& parameters, float tolerance);

    std::vector<BspPolygon> fragments_;
    std::vector<Node> nodes_;
};

}  // namespace spatial

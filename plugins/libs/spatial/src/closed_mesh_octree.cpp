#include <spatial/closed_mesh_octree.h>

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace spatial {

namespace {

// The sign of the volume of the tetrahedron (a, b, c, d): positive when d lies below the
// plane of a, b, c as seen with a, b, c anticlockwise. Zero when |det| is within a bound
// proportional to the permanent (the same products with absolute values), where rounding
// could have flipped the sign; Shewchuk's filter for orient3d is 7.8e-16 times the permanent
// for exact inputs, and the differences of float coordinates are exact in double.
int orientation(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
    const glm::dvec3 ad = a - d, bd = b - d, cd = c - d;
    const double det = ad.x * (bd.y * cd.z - bd.z * cd.y) + ad.y * (bd.z * cd.x - bd.x * cd.z) + ad.z * (bd.x * cd.y - bd.y * cd.x);
    const glm::dvec3 pa = glm::abs(ad), pb = glm::abs(bd), pc = glm::abs(cd);
    const double permanent = pa.x * (pb.y * pc.z + pb.z * pc.y) + pa.y * (pb.z * pc.x + pb.x * pc.z) + pa.z * (pb.x * pc.y + pb.y * pc.x);
    const double bound = 1e-14 * permanent;
    return det > bound ? 1 : det < -bound ? -1 : 0;
}

// A point of `cell` for attempt `k`: its centre first, then points of the R3 low-discrepancy
// sequence (Roberts 2018) in the middle half of each axis, away from the cell's faces.
glm::dvec3 pointInCell(const engine::Bounds3& cell, int k) {
    const glm::dvec3 lower(cell.lower), extent = glm::dvec3(cell.upper) - lower;
    if (k == 0) return lower + 0.5 * extent;
    const glm::dvec3 step(0.8191725133961645, 0.6710436067037893, 0.5497004779019703);
    const glm::dvec3 r = glm::fract(glm::dvec3(0.5) + double(k) * step);
    return lower + extent * (0.25 + 0.5 * r);
}

constexpr int kAttempts = 32;

std::string vertexName(std::uint32_t v) { return "vertex " + std::to_string(v); }

}  // namespace

void ClosedMeshOctree::build(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                             const ClosedMeshOctreeParameters& parameters) {
    if (parameters.leafTriangles < 1) throw engine::Error("spatial::ClosedMeshOctree: leafTriangles must be at least 1");
    if (parameters.maxDepth < 0 || parameters.maxDepth > ClosedMeshOctreeParameters::kMaxDepthLimit)
        throw engine::Error("spatial::ClosedMeshOctree: maxDepth must be in [0, " + std::to_string(ClosedMeshOctreeParameters::kMaxDepthLimit) + "]");
    if (indices.size() % 3 != 0) throw engine::Error("spatial::ClosedMeshOctree: the index count is not a multiple of 3");
    if (indices.size() / 3 >= (std::size_t(1) << 32)) throw engine::Error("spatial::ClosedMeshOctree: more than 2^32 - 1 triangles");
    for (std::size_t i = 0; i < positions.size(); ++i)
        if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) || !std::isfinite(positions[i].z))
            throw engine::Error("spatial::ClosedMeshOctree: " + vertexName(std::uint32_t(i)) + " is not finite");
    for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= positions.size())
            throw engine::Error("spatial::ClosedMeshOctree: triangle " + std::to_string(i / 3) + " names " + vertexName(indices[i]) + " of " +
                                std::to_string(positions.size()));

    // Parity is defined everywhere only if every edge has an even number of triangles.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(indices.size());
    for (std::size_t t = 0; t < indices.size(); t += 3)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t u = indices[t + std::size_t(e)], v = indices[t + std::size_t((e + 1) % 3)];
            edges.emplace_back(std::min(u, v), std::max(u, v));
        }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if ((j - i) % 2 != 0)
            throw engine::Error("spatial::ClosedMeshOctree: the mesh is not closed: the edge from " + vertexName(edges[i].first) + " to " +
                                vertexName(edges[i].second) + " has " + std::to_string(j - i) + " triangle" + (j - i > 1 ? "s" : "") +
                                " (every edge needs an even number)");
        i = j;
    }

    // A triangle of zero area crosses no segment in its interior; without it no predicate
    // can be undecided forever.
    triangles_.clear();
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        const Triangle triangle{glm::dvec3(positions[indices[t]]), glm::dvec3(positions[indices[t + 1]]), glm::dvec3(positions[indices[t + 2]])};
        if (glm::cross(triangle.b - triangle.a, triangle.c - triangle.a) != glm::dvec3(0.0)) triangles_.push_back(triangle);
    }
    nodes_.clear();
    leafTriangles_.clear();
    depth_ = 0;

    engine::Bounds3 root;
    for (const glm::vec3& p : positions) root.extend(p);
    if (positions.empty()) root = {glm::vec3(0.0f), glm::vec3(0.0f)};
    // A cube with a margin, so that cells stay cubes and the surface does not touch the root's
    // faces.
    const glm::vec3 extent = root.extent();
    const float side = std::max({extent.x, extent.y, extent.z, 1e-6f}) * 1.02f;
    root.lower = root.center() - glm::vec3(0.5f * side);
    root.upper = root.lower + glm::vec3(side);
    nodes_.push_back({root});

    std::vector<std::uint32_t> all(triangles_.size());
    for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    // Outside the root cube, hence outside the surface; off the axes' planes through the mesh.
    const glm::dvec3 outside = glm::dvec3(root.lower) - double(side) * glm::dvec3(0.37, 0.61, 0.23);
    placeReference(nodes_[0], outside, false, all);
    buildNode(0, std::move(all), 0, parameters);
}

ClosedMeshOctree::Crossings ClosedMeshOctree::crossings(const glm::dvec3& from, const glm::dvec3& to,
                                                        std::span<const std::uint32_t> triangles) const {
    if (from == to) return Crossings::Even;
    bool odd = false;
    for (const std::uint32_t index : triangles) {
        const Triangle& t = triangles_[index];
        const int sideFrom = orientation(t.a, t.b, t.c, from), sideTo = orientation(t.a, t.b, t.c, to);
        if (sideFrom != 0 && sideFrom == sideTo) continue;  // both ends on one side of the plane
        // The line's side of each edge: mixed signs put the line beside the triangle.
        const int e0 = orientation(from, to, t.a, t.b), e1 = orientation(from, to, t.b, t.c), e2 = orientation(from, to, t.c, t.a);
        if (std::max({e0, e1, e2}) > 0 && std::min({e0, e1, e2}) < 0) continue;
        // An end on the plane, or the line through an edge or a vertex: not decidable here.
        if (sideFrom == 0 || sideTo == 0 || e0 == 0 || e1 == 0 || e2 == 0) return Crossings::Ambiguous;
        odd = !odd;
    }
    return odd ? Crossings::Odd : Crossings::Even;
}

void ClosedMeshOctree::placeReference(Node& node, const glm::dvec3& from, bool fromInside, std::span<const std::uint32_t> triangles) const {
    for (int k = 0; k < kAttempts; ++k) {
        const glm::dvec3 candidate = pointInCell(node.cell, k);
        // Queries start from the reference: it must lie off every plane it will be tested against.
        const bool offPlanes = std::all_of(triangles.begin(), triangles.end(), [&](std::uint32_t index) {
            const Triangle& t = triangles_[index];
            return orientation(t.a, t.b, t.c, candidate) != 0;
        });
        if (!offPlanes) continue;
        const Crossings c = crossings(from, candidate, triangles);
        if (c == Crossings::Ambiguous) continue;
        node.reference = candidate;
        node.referenceInside = fromInside != (c == Crossings::Odd);
        return;
    }
    // Only a cell smaller than the predicates' resolution, packed with planes, gets here.
    throw engine::Error("spatial::ClosedMeshOctree: no reference point found in a cell of side " + std::to_string(node.cell.extent().x));
}

void ClosedMeshOctree::buildNode(std::uint32_t node, std::vector<std::uint32_t> triangles, int depth,
                                 const ClosedMeshOctreeParameters& parameters) {
    depth_ = std::max(depth_, depth);
    if (triangles.size() <= std::size_t(parameters.leafTriangles) || depth >= parameters.maxDepth) {
        nodes_[node].firstTriangle = std::uint32_t(leafTriangles_.size());
        nodes_[node].triangleCount = std::uint32_t(triangles.size());
        leafTriangles_.insert(leafTriangles_.end(), triangles.begin(), triangles.end());
        return;
    }
    const std::uint32_t first = std::uint32_t(nodes_.size());
    nodes_[node].firstChild = first;
    const engine::Bounds3 cell = nodes_[node].cell;
    const glm::vec3 centre = cell.center();
    for (int octant = 0; octant < 8; ++octant) {
        Node child;
        for (int axis = 0; axis < 3; ++axis) {
            const bool upper = (octant >> axis) & 1;
            child.cell.lower[axis] = upper ? centre[axis] : cell.lower[axis];
            child.cell.upper[axis] = upper ? cell.upper[axis] : centre[axis];
        }
        // Both references lie in this cell, so only this cell's triangles can cross between them.
        placeReference(child, nodes_[node].reference, nodes_[node].referenceInside, triangles);
        nodes_.push_back(child);
    }
    for (int octant = 0; octant < 8; ++octant) {
        const std::uint32_t childIndex = first + std::uint32_t(octant);
        const engine::Bounds3 childCell = nodes_[childIndex].cell;
        // The triangles whose boxes touch the closed cell: a superset of those that meet it.
        std::vector<std::uint32_t> touching;
        for (const std::uint32_t index : triangles) {
            const Triangle& t = triangles_[index];
            const glm::dvec3 lower = glm::min(glm::min(t.a, t.b), t.c), upper = glm::max(glm::max(t.a, t.b), t.c);
            if (glm::all(glm::lessThanEqual(lower, glm::dvec3(childCell.upper))) && glm::all(glm::lessThanEqual(glm::dvec3(childCell.lower), upper)))
                touching.push_back(index);
        }
        buildNode(childIndex, std::move(touching), depth + 1, parameters);
    }
}

bool ClosedMeshOctree::contains(const glm::vec3& point) const {
    if (nodes_.empty() || !std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) return false;
    const engine::Bounds3& root = nodes_[0].cell;
    if (glm::any(glm::lessThan(point, root.lower)) || glm::any(glm::greaterThan(point, root.upper))) return false;
    std::uint32_t index = 0;
    while (nodes_[index].firstChild != 0) {
        const glm::vec3 centre = nodes_[index].cell.center();
        int octant = 0;
        for (int axis = 0; axis < 3; ++axis)
            if (point[axis] >= centre[axis]) octant |= 1 << axis;
        index = nodes_[index].firstChild + std::uint32_t(octant);
    }
    const Node& leaf = nodes_[index];
    if (leaf.triangleCount == 0) return leaf.referenceInside;
    const std::span<const std::uint32_t> triangles(leafTriangles_.data() + leaf.firstTriangle, leaf.triangleCount);
    const glm::dvec3 p(point);
    const Crossings direct = crossings(p, leaf.reference, triangles);
    if (direct != Crossings::Ambiguous) return leaf.referenceInside != (direct == Crossings::Odd);
    // Around through another point of the cell, which keeps the path inside it.
    for (int k = 1; k < kAttempts; ++k) {
        const glm::dvec3 via = pointInCell(leaf.cell, k);
        const Crossings first = crossings(p, via, triangles);
        if (first == Crossings::Ambiguous) continue;
        const Crossings second = crossings(via, leaf.reference, triangles);
        if (second == Crossings::Ambiguous) continue;
        return leaf.referenceInside != ((first == Crossings::Odd) != (second == Crossings::Odd));
    }
    return true;  // every path from the point starts on a triangle: the point is on the surface
}

std::size_t ClosedMeshOctree::memoryBytes() const {
    return triangles_.capacity() * sizeof(Triangle) + nodes_.capacity() * sizeof(Node) + leafTriangles_.capacity() * sizeof(std::uint32_t);
}

}  // namespace spatial

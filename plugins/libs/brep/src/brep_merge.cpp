// A B-rep from a triangle mesh: coplanar neighbours merge into polygonal faces whose loops
// (outer boundary and holes) are the boundaries of the merged regions.

#include <solid/brep.h>

#include <engine/error.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <string>
#include <unordered_map>

namespace solid {

namespace {

struct PointKey {
    double x, y, z;
    bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointKeyHash {
    std::size_t operator()(const PointKey& k) const {
        std::uint64_t bits[3];
        std::memcpy(&bits[0], &k.x, 8);
        std::memcpy(&bits[1], &k.y, 8);
        std::memcpy(&bits[2], &k.z, 8);
        std::uint64_t h = 1469598103934665603ull;
        for (std::uint64_t b : bits) h = (h ^ b) * 1099511628211ull;
        return std::size_t(h ^ (h >> 29));
    }
};

std::uint64_t pairKey(std::uint32_t a, std::uint32_t b) {
    const std::uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    return (std::uint64_t(lo) << 32) | hi;
}

// Half-edge h = 3 t + i of triangle t runs from corner i to corner i + 1.
inline std::uint32_t nextInTriangle(std::uint32_t h) { return h - h % 3 + (h % 3 + 1) % 3; }

}  // namespace

Brep Brep::fromTriangles(std::span<const glm::dvec3> points, std::span<const std::uint32_t> indices,
                         std::span<const std::uint32_t> materials, const MergeOptions& options) {
    if (indices.size() % 3 != 0)
        throw engine::Error("B-rep from triangles: " + std::to_string(indices.size()) +
                            " indices is not a whole number of triangles");
    const std::size_t inputTriangles = indices.size() / 3;
    if (!materials.empty() && materials.size() != inputTriangles)
        throw engine::Error("B-rep from triangles: " + std::to_string(materials.size()) + " material slots for " +
                            std::to_string(inputTriangles) + " triangles");
    for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= points.size())
            throw engine::Error("B-rep from triangles: triangle " + std::to_string(i / 3) + " names point " +
                                std::to_string(indices[i]) + " of " + std::to_string(points.size()));

    Brep brep;
    // Weld points with identical coordinates (-0 and +0 are one point).
    std::vector<std::uint32_t> welded(points.size());
    {
        std::unordered_map<PointKey, std::uint32_t, PointKeyHash> seen;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const glm::dvec3& p = points[i];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw engine::Error("B-rep from triangles: point " + std::to_string(i) + " is not finite");
            const PointKey key{p.x + 0.0, p.y + 0.0, p.z + 0.0};
            const auto [it, inserted] = seen.emplace(key, std::uint32_t(brep.surfacePoints_.size()));
            if (inserted) brep.surfacePoints_.push_back(p);
            welded[i] = it->second;
        }
    }
    const std::vector<glm::dvec3>& pts = brep.surfacePoints_;

    // Triangles with three distinct corners.
    std::vector<std::uint32_t> corner;  // 3 per triangle
    std::vector<std::uint32_t> material;
    for (std::size_t t = 0; t < inputTriangles; ++t) {
        const std::uint32_t a = welded[indices[3 * t]], b = welded[indices[3 * t + 1]], c = welded[indices[3 * t + 2]];
        if (a == b || b == c || a == c) continue;
        corner.insert(corner.end(), {a, b, c});
        material.push_back(materials.empty() ? 0u : materials[t]);
    }
    const std::size_t triangleCount = material.size();
    const std::size_t halfEdgeCount = corner.size();
    auto from = [&](std::uint32_t h) { return corner[h]; };
    auto to = [&](std::uint32_t h) { return corner[nextInTriangle(h)]; };

    // Mesh edges: half-edges grouped by their unordered pair of points. A half-edge has a
    // neighbour only across an edge that exactly two triangles use in opposite directions.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> byPair(halfEdgeCount);
    for (std::uint32_t h = 0; h < halfEdgeCount; ++h) byPair[h] = {pairKey(from(h), to(h)), h};
    std::sort(byPair.begin(), byPair.end());
    std::vector<std::uint32_t> meshEdge(halfEdgeCount);
    std::vector<std::uint32_t> neighbour(halfEdgeCount, kNone);
    std::vector<std::vector<std::uint32_t>> edgeHalfEdges;  // per mesh edge
    for (std::size_t i = 0; i < byPair.size();) {
        std::size_t j = i;
        std::vector<std::uint32_t> group;
        while (j < byPair.size() && byPair[j].first == byPair[i].first) group.push_back(byPair[j++].second);
        for (std::uint32_t h : group) meshEdge[h] = std::uint32_t(edgeHalfEdges.size());
        if (group.size() == 2 && from(group[0]) == to(group[1])) {
            neighbour[group[0]] = group[1];
            neighbour[group[1]] = group[0];
        }
        edgeHalfEdges.push_back(std::move(group));
        i = j;
    }

    // Regions of coplanar triangles, grown from each unassigned triangle in turn.
    glm::dvec3 lower(std::numeric_limits<double>::infinity()), upper(-std::numeric_limits<double>::infinity());
    for (const glm::dvec3& p : pts) {
        lower = glm::min(lower, p);
        upper = glm::max(upper, p);
    }
    const double diagonal = pts.empty() ? 0.0 : glm::length(upper - lower);
    const double planeTolerance = options.planeTolerance * diagonal;
    const double cosAngle = std::cos(options.angleTolerance);
    std::vector<glm::dvec3> areaNormal(triangleCount);  // cross product: twice the area
    // Flat triangles have (nearly) collinear corners, as meshers leave where two points almost
    // coincide: their own plane is meaningless, but they lie in the plane of the neighbour
    // across their long edge, so they join that neighbour's face instead of forming a face.
    std::vector<double> longestEdge(triangleCount);
    std::vector<char> flat(triangleCount);
    constexpr double kFlatness = 1e-6;  // height / longest edge below which a triangle is flat
    for (std::size_t t = 0; t < triangleCount; ++t) {
        const glm::dvec3 &a = pts[corner[3 * t]], &b = pts[corner[3 * t + 1]], &c = pts[corner[3 * t + 2]];
        areaNormal[t] = glm::cross(b - a, c - a);
        longestEdge[t] = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
        flat[t] = glm::length(areaNormal[t]) <= kFlatness * longestEdge[t] * longestEdge[t];
    }
    std::vector<std::uint32_t> region(triangleCount, kNone);
    std::vector<std::vector<std::uint32_t>> regionTriangles;
    auto grow = [&](std::uint32_t seed) {
        const auto r = std::uint32_t(regionTriangles.size());
        regionTriangles.emplace_back();
        region[seed] = r;
        if (flat[seed]) {  // left over: no neighbour's plane holds it
            regionTriangles[r].push_back(seed);
            return;
        }
        const glm::dvec3 normal = glm::normalize(areaNormal[seed]);
        const double offset = glm::dot(normal, pts[corner[3 * seed]]);
        std::deque<std::uint32_t> queue{seed};
        while (!queue.empty()) {
            const std::uint32_t t = queue.front();
            queue.pop_front();
            regionTriangles[r].push_back(t);
            for (std::uint32_t i = 0; i < 3; ++i) {
                const std::uint32_t across = neighbour[3 * t + i];
                if (across == kNone) continue;
                const std::uint32_t u = across / 3;
                if (region[u] != kNone || material[u] != material[t]) continue;
                if (!flat[u] && glm::dot(areaNormal[u], normal) < cosAngle * glm::length(areaNormal[u])) continue;
                const double tolerance = planeTolerance + (flat[u] ? 2.0 * kFlatness * longestEdge[u] : 0.0);
                bool onPlane = true;
                for (int k = 0; k < 3; ++k)
                    onPlane = onPlane && std::abs(glm::dot(normal, pts[corner[3 * u + k]]) - offset) <= tolerance;
                if (!onPlane) continue;
                region[u] = r;
                queue.push_back(u);
            }
        }
    };
    // Seeds with a plane first, so that flat triangles are claimed by their neighbours.
    for (std::uint32_t seed = 0; seed < triangleCount; ++seed)
        if (region[seed] == kNone && !flat[seed]) grow(seed);
    for (std::uint32_t seed = 0; seed < triangleCount; ++seed)
        if (region[seed] == kNone) grow(seed);
    const std::size_t regionCount = regionTriangles.size();
    // Each region's plane: the area-weighted normal through the area-weighted centroid.
    std::vector<Plane> regionPlane(regionCount);
    for (std::uint32_t r = 0; r < regionCount; ++r) {
        glm::dvec3 normalSum(0.0), weightedPoint(0.0);
        double areaSum = 0.0;
        for (std::uint32_t t : regionTriangles[r]) {
            normalSum += areaNormal[t];
            const double area = glm::length(areaNormal[t]);
            areaSum += area;
            weightedPoint += area * (pts[corner[3 * t]] + pts[corner[3 * t + 1]] + pts[corner[3 * t + 2]]) / 3.0;
        }
        const double normalLength = glm::length(normalSum);
        if (normalLength > 0.0 && areaSum > 0.0) {
            regionPlane[r].normal = normalSum / normalLength;
            regionPlane[r].offset = glm::dot(regionPlane[r].normal, weightedPoint / areaSum);
        } else {
            regionPlane[r].normal = glm::dvec3(0.0);  // validate() reports the degenerate face
        }
    }

    // A half-edge is on a region's boundary unless its neighbour is in the same region.
    auto onBoundary = [&](std::uint32_t h) {
        return neighbour[h] == kNone || region[neighbour[h] / 3] != region[h / 3];
    };

    // Region loops: from a boundary half-edge ending at point p, the next boundary half-edge
    // of the region is found by turning about p through the region's own triangles (crossing
    // only interior edges, which are manifold), so regions that touch themselves at a point
    // are traced correctly without geometry.
    std::vector<std::vector<std::vector<std::uint32_t>>> regionLoops(regionCount);
    std::vector<char> traced(halfEdgeCount, 0);
    for (std::uint32_t start = 0; start < halfEdgeCount; ++start) {
        if (traced[start] || !onBoundary(start)) continue;
        std::vector<std::uint32_t> loop;
        std::uint32_t h = start;
        for (std::size_t guard = 0; guard <= halfEdgeCount; ++guard) {
            traced[h] = 1;
            loop.push_back(h);
            std::uint32_t next = nextInTriangle(h);
            for (std::size_t turns = 0; !onBoundary(next) && turns <= halfEdgeCount; ++turns)
                next = nextInTriangle(neighbour[next]);
            h = next;
            if (h == start || traced[h]) break;
        }
        regionLoops[region[start / 3]].push_back(std::move(loop));
    }

    // Feature edges: mesh edges on some region boundary. A point is a vertex of the B-rep
    // unless exactly two feature edges meet there, both separating the same regions, and
    // either in a straight line or between two faces that are not coplanar (two planes meet
    // in a line, so a bend there is rounding, as where a mesher left two points almost
    // coincident); then it is an inner point of one B-rep edge. Between coplanar faces (of
    // different materials) a bend is a true corner.
    std::vector<char> isFeature(edgeHalfEdges.size(), 0);
    for (std::uint32_t h = 0; h < halfEdgeCount; ++h)
        if (onBoundary(h)) isFeature[meshEdge[h]] = 1;
    auto regionsOf = [&](std::uint32_t e) {
        std::vector<std::uint32_t> rs;
        for (std::uint32_t h : edgeHalfEdges[e]) rs.push_back(region[h / 3]);
        std::sort(rs.begin(), rs.end());
        return rs;
    };
    auto otherEnd = [&](std::uint32_t e, std::uint32_t p) {
        const std::uint32_t h = edgeHalfEdges[e][0];
        return from(h) == p ? to(h) : from(h);
    };
    std::vector<std::vector<std::uint32_t>> pointFeatures(pts.size());
    for (std::uint32_t e = 0; e < edgeHalfEdges.size(); ++e) {
        if (!isFeature[e]) continue;
        const std::uint32_t h = edgeHalfEdges[e][0];
        pointFeatures[from(h)].push_back(e);
        pointFeatures[to(h)].push_back(e);
    }
    const double sinAngle = std::sin(options.angleTolerance);
    std::vector<std::uint32_t> pointVertex(pts.size(), kNone);
    std::vector<char> isCorner(pts.size(), 0);
    for (std::uint32_t p = 0; p < pts.size(); ++p) {
        const std::vector<std::uint32_t>& fs = pointFeatures[p];
        if (fs.empty()) continue;
        const std::vector<std::uint32_t> sides = fs.size() == 2 ? regionsOf(fs[0]) : std::vector<std::uint32_t>{};
        bool inner = fs.size() == 2 && sides == regionsOf(fs[1]);
        const bool betweenPlanes = inner && sides.size() == 2 &&
                                   glm::dot(regionPlane[sides[0]].normal, regionPlane[sides[1]].normal) < cosAngle;
        if (inner && !betweenPlanes) {
            const glm::dvec3 d0 = pts[otherEnd(fs[0], p)] - pts[p], d1 = pts[otherEnd(fs[1], p)] - pts[p];
            inner = glm::dot(d0, d1) < 0.0 &&
                    glm::length(glm::cross(d0, d1)) <= sinAngle * glm::length(d0) * glm::length(d1);
        }
        isCorner[p] = !inner;
    }

    // B-rep edges: chains of feature edges between corners. A closed chain without a corner
    // (possible only within the tolerance) gets one at its first point.
    std::vector<std::uint32_t> featureEdge(edgeHalfEdges.size(), kNone);
    std::vector<std::uint32_t> chainStartOf(edgeHalfEdges.size(), kNone);  // the end a chain enters it by
    auto vertexOf = [&](std::uint32_t p) {
        if (pointVertex[p] == kNone) pointVertex[p] = brep.addVertex(pts[p]);
        return pointVertex[p];
    };
    for (std::uint32_t e = 0; e < edgeHalfEdges.size(); ++e) {
        if (!isFeature[e] || featureEdge[e] != kNone) continue;
        // Walk backwards to a corner, then forwards collecting the chain.
        std::uint32_t p = from(edgeHalfEdges[e][0]);
        std::uint32_t current = e;
        for (std::size_t guard = 0; !isCorner[p] && guard <= edgeHalfEdges.size(); ++guard) {
            const std::vector<std::uint32_t>& fs = pointFeatures[p];
            const std::uint32_t previous = fs[0] == current ? fs[1] : fs[0];
            if (previous == e) break;  // closed chain
            current = previous;
            p = otherEnd(current, p);
        }
        isCorner[p] = 1;
        const std::uint32_t startPoint = p;
        std::vector<std::uint32_t> chain;
        for (std::size_t guard = 0; guard <= edgeHalfEdges.size(); ++guard) {
            chain.push_back(current);
            chainStartOf[current] = p;
            p = otherEnd(current, p);
            if (isCorner[p]) break;
            const std::vector<std::uint32_t>& fs = pointFeatures[p];
            current = fs[0] == current ? fs[1] : fs[0];
        }
        const std::uint32_t edge = brep.addEdge(vertexOf(startPoint), vertexOf(p));
        for (std::uint32_t c : chain) featureEdge[c] = edge;
    }

    // Faces, their loops and coedges.
    for (std::uint32_t r = 0; r < regionCount; ++r) {
        Face face;
        face.material = material[regionTriangles[r][0]];
        face.plane = regionPlane[r];
        // The outer loop encloses the largest area counter-clockwise about the normal.
        std::vector<std::vector<std::uint32_t>>& loops = regionLoops[r];
        auto signedArea = [&](const std::vector<std::uint32_t>& loop) {
            glm::dvec3 n(0.0);
            for (std::uint32_t h : loop) n += glm::cross(pts[from(h)], pts[to(h)]);
            return glm::dot(n, face.plane.normal);
        };
        std::stable_sort(loops.begin(), loops.end(),
                         [&](const auto& a, const auto& b) { return signedArea(a) > signedArea(b); });
        const auto faceIndex = std::uint32_t(brep.faces_.size());
        for (const std::vector<std::uint32_t>& meshLoop : loops) {
            // Start at a corner so that each coedge covers one whole chain.
            std::size_t begin = 0;
            while (begin < meshLoop.size() && !isCorner[from(meshLoop[begin])]) ++begin;
            if (begin == meshLoop.size()) continue;  // cannot happen: every chain has a corner
            const auto loopIndex = std::uint32_t(brep.loops_.size());
            brep.loops_.push_back({faceIndex, kNone});
            face.loops.push_back(loopIndex);
            const auto first = std::uint32_t(brep.coedges_.size());
            for (std::size_t k = 0; k < meshLoop.size(); ++k) {
                const std::uint32_t h = meshLoop[(begin + k) % meshLoop.size()];
                if (!isCorner[from(h)]) continue;
                Coedge coedge;
                coedge.edge = featureEdge[meshEdge[h]];
                // The chain runs from the edge's vertex[0]; h runs against it if it entered
                // its mesh edge from the other end.
                coedge.reversed = chainStartOf[meshEdge[h]] != from(h);
                coedge.loop = loopIndex;
                brep.coedges_.push_back(coedge);
            }
            const auto count = std::uint32_t(brep.coedges_.size()) - first;
            for (std::uint32_t k = 0; k < count; ++k) {
                brep.coedges_[first + k].next = first + (k + 1) % count;
                brep.coedges_[first + k].prev = first + (k + count - 1) % count;
                brep.linkRadial(first + k);
            }
            brep.loops_[loopIndex].coedge = first;
        }
        brep.faces_.push_back(std::move(face));
    }

    for (std::uint32_t t = 0; t < triangleCount; ++t) {
        Triangle triangle;
        for (int k = 0; k < 3; ++k) triangle.point[k] = corner[3 * t + k];
        triangle.face = region[t];
        brep.triangles_.push_back(triangle);
    }
    return brep;
}

}  // namespace solid

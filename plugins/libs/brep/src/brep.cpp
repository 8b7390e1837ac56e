// Building a B-rep face by face, and walking its topology.

#include <solid/brep.h>

#include <engine/error.h>

#include <string>

namespace solid {

namespace {

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    const std::uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    return (std::uint64_t(lo) << 32) | hi;
}

// The normal of a polygon by Newell's method: robust for non-convex and slightly non-planar
// polygons; its length is twice the polygon's area.
glm::dvec3 newellNormal(const std::vector<glm::dvec3>& points) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const glm::dvec3& a = points[i];
        const glm::dvec3& b = points[(i + 1) % points.size()];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return n;
}

}  // namespace

std::uint32_t Brep::addVertex(const glm::dvec3& position) {
    vertices_.push_back({position});
    return std::uint32_t(vertices_.size() - 1);
}

std::uint32_t Brep::addEdge(std::uint32_t from, std::uint32_t to) {
    Edge edge;
    edge.vertex[0] = from;
    edge.vertex[1] = to;
    edges_.push_back(edge);
    const auto index = std::uint32_t(edges_.size() - 1);
    if (from != kNone && to != kNone) edgeLookup_.emplace(edgeKey(from, to), index);
    return index;
}

std::uint32_t Brep::findOrAddEdge(std::uint32_t a, std::uint32_t b, bool& reversed) {
    const auto found = edgeLookup_.find(edgeKey(a, b));
    if (found != edgeLookup_.end()) {
        reversed = edges_[found->second].vertex[0] != a;
        return found->second;
    }
    reversed = false;
    return addEdge(a, b);
}

void Brep::linkRadial(std::uint32_t coedge) {
    Edge& edge = edges_[coedges_[coedge].edge];
    if (edge.coedge == kNone) {
        edge.coedge = coedge;
        coedges_[coedge].radialNext = coedge;
    } else {
        coedges_[coedge].radialNext = coedges_[edge.coedge].radialNext;
        coedges_[edge.coedge].radialNext = coedge;
    }
}

std::uint32_t Brep::addFace(const std::vector<std::vector<std::uint32_t>>& loops, std::uint32_t material) {
    for (std::size_t l = 0; l < loops.size(); ++l)
        for (std::uint32_t v : loops[l])
            if (v >= vertices_.size())
                throw engine::Error("B-rep face " + std::to_string(faces_.size()) + ", loop " + std::to_string(l) +
                                    ": vertex " + std::to_string(v) + " does not exist (there are " +
                                    std::to_string(vertices_.size()) + ")");
    const auto faceIndex = std::uint32_t(faces_.size());
    Face face;
    face.material = material;
    if (!loops.empty()) {
        std::vector<glm::dvec3> outer;
        for (std::uint32_t v : loops[0]) outer.push_back(vertices_[v].position);
        glm::dvec3 n = newellNormal(outer);
        // A loop that crosses itself can enclose no net area (a symmetric bow tie); its plane
        // is still the one its points span, so that validate() can look at it in that plane.
        if (glm::dot(n, n) == 0.0)
            for (std::size_t i = 1; i < outer.size(); ++i)
                for (std::size_t j = i + 1; j < outer.size(); ++j) {
                    const glm::dvec3 c = glm::cross(outer[i] - outer[0], outer[j] - outer[0]);
                    if (glm::dot(c, c) > glm::dot(n, n)) n = c;
                }
        const double length = glm::length(n);
        if (length > 0.0) {
            face.plane.normal = n / length;
            glm::dvec3 centroid(0.0);
            for (const glm::dvec3& p : outer) centroid += p;
            centroid /= double(outer.size());
            face.plane.offset = glm::dot(face.plane.normal, centroid);
        } else {
            face.plane.normal = glm::dvec3(0.0);  // degenerate outer loop: validate() reports it
        }
    }
    for (const std::vector<std::uint32_t>& vertexLoop : loops) {
        const auto loopIndex = std::uint32_t(loops_.size());
        loops_.push_back({faceIndex, kNone});
        face.loops.push_back(loopIndex);
        const auto first = std::uint32_t(coedges_.size());
        const std::size_t n = vertexLoop.size();
        for (std::size_t i = 0; i < n; ++i) {
            Coedge coedge;
            coedge.edge = findOrAddEdge(vertexLoop[i], vertexLoop[(i + 1) % n], coedge.reversed);
            coedge.loop = loopIndex;
            coedge.next = first + std::uint32_t((i + 1) % n);
            coedge.prev = first + std::uint32_t((i + n - 1) % n);
            coedges_.push_back(coedge);
            linkRadial(std::uint32_t(coedges_.size() - 1));
        }
        if (n > 0) loops_[loopIndex].coedge = first;
    }
    faces_.push_back(std::move(face));
    return faceIndex;
}

std::uint32_t Brep::coedgeStart(std::uint32_t coedge) const {
    const Coedge& c = coedges_[coedge];
    if (c.edge >= edges_.size()) return kNone;
    return edges_[c.edge].vertex[c.reversed ? 1 : 0];
}

std::uint32_t Brep::coedgeEnd(std::uint32_t coedge) const {
    const Coedge& c = coedges_[coedge];
    if (c.edge >= edges_.size()) return kNone;
    return edges_[c.edge].vertex[c.reversed ? 0 : 1];
}

std::vector<std::uint32_t> Brep::edgeFaces(std::uint32_t edge) const {
    std::vector<std::uint32_t> faces;
    const std::uint32_t first = edges_[edge].coedge;
    if (first == kNone) return faces;
    std::uint32_t c = first;
    // A broken radial cycle must not loop for ever: at most one step per coedge.
    for (std::size_t steps = 0; steps < coedges_.size(); ++steps) {
        const std::uint32_t loop = coedges_[c].loop;
        faces.push_back(loop < loops_.size() ? loops_[loop].face : kNone);
        c = coedges_[c].radialNext;
        if (c == first || c >= coedges_.size()) break;
    }
    return faces;
}

std::vector<std::uint32_t> Brep::loopCoedges(std::uint32_t loop) const {
    std::vector<std::uint32_t> result;
    const std::uint32_t first = loops_[loop].coedge;
    if (first == kNone) return result;
    std::uint32_t c = first;
    for (std::size_t steps = 0; steps < coedges_.size(); ++steps) {
        result.push_back(c);
        c = coedges_[c].next;
        if (c == first || c >= coedges_.size()) break;
    }
    return result;
}

std::vector<std::uint32_t> Brep::loopVertices(std::uint32_t loop) const {
    std::vector<std::uint32_t> result;
    for (std::uint32_t c : loopCoedges(loop)) result.push_back(coedgeStart(c));
    return result;
}

std::size_t Brep::innerLoopCount() const {
    std::size_t holes = 0;
    for (const Face& face : faces_)
        if (face.loops.size() > 1) holes += face.loops.size() - 1;
    return holes;
}

}  // namespace solid

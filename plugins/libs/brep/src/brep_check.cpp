// The validity checks of a B-rep, its Euler–Poincaré counts and its volume.

#include <solid/brep.h>

#include "brep_internal.h"
#include "plane_frame.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>

namespace solid {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;
using Point3 = Kernel::Point_3;

std::string list(const std::vector<std::uint32_t>& items, std::size_t max = 12) {
    std::string s;
    for (std::size_t i = 0; i < items.size() && i < max; ++i) s += (i ? ", " : "") + std::to_string(items[i]);
    if (items.size() > max) s += ", ... (" + std::to_string(items.size()) + " in all)";
    return s;
}

struct UnionFind {
    std::vector<std::uint32_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

// Collects violations, at most `cap` per check.
class Collector {
public:
    explicit Collector(std::size_t cap) : cap_(cap) {}
    void add(Violation v) {
        std::size_t& n = counts_[v.check];
        if (++n <= cap_) violations_.push_back(std::move(v));
    }
    std::vector<Violation> finish() {
        for (const auto& [check, n] : counts_) {
            if (n <= cap_) continue;
            for (auto it = violations_.rbegin(); it != violations_.rend(); ++it)
                if (it->check == check) {
                    it->message += " (and " + std::to_string(n - cap_) + " more " + check + " violations)";
                    break;
                }
        }
        return std::move(violations_);
    }

private:
    std::size_t cap_;
    std::map<std::string, std::size_t> counts_;
    std::vector<Violation> violations_;
};

// Shells (edge-connected groups of faces) and, per shell, the triangulated surface's Euler
// characteristic and closedness.
struct ShellInfo {
    std::vector<std::uint32_t> faceShell;  // per face
    std::size_t shellCount = 0;
    std::vector<long long> chi;
    std::vector<char> closed;
    std::vector<double> signedVolume;
};

ShellInfo analyseShells(const Brep& brep) {
    ShellInfo info;
    const auto faces = brep.faces();
    UnionFind sets(faces.size());
    for (std::uint32_t e = 0; e < brep.edges().size(); ++e) {
        const std::vector<std::uint32_t> fs = brep.edgeFaces(e);
        for (std::size_t i = 1; i < fs.size(); ++i)
            if (fs[0] < faces.size() && fs[i] < faces.size()) sets.unite(fs[0], fs[i]);
    }
    std::map<std::uint32_t, std::uint32_t> shellOfRoot;
    info.faceShell.resize(faces.size());
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const auto [it, inserted] = shellOfRoot.emplace(sets.find(f), std::uint32_t(shellOfRoot.size()));
        info.faceShell[f] = it->second;
    }
    info.shellCount = shellOfRoot.size();
    info.chi.assign(info.shellCount, 0);
    info.closed.assign(info.shellCount, 1);
    info.signedVolume.assign(info.shellCount, 0.0);

    // Per shell: distinct points, distinct edges (with the directions they are used in) and
    // triangles of the surface beneath.
    std::vector<std::size_t> faceTriangles(faces.size(), 0);
    std::vector<std::set<std::uint32_t>> shellPoints(info.shellCount);
    std::vector<std::map<std::pair<std::uint32_t, std::uint32_t>, int>> shellEdges(info.shellCount);
    const auto pts = brep.surfacePoints();
    for (const Brep::Triangle& t : brep.triangles()) {
        if (t.face >= faces.size()) continue;
        const std::uint32_t s = info.faceShell[t.face];
        ++faceTriangles[t.face];
        info.chi[s] += 1;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t.point[k], b = t.point[(k + 1) % 3];
            shellPoints[s].insert(a);
            // Each use adds 16, plus 1 or -1 by its direction: an edge of a closed,
            // consistently oriented surface (two opposite uses) sums to exactly 32.
            shellEdges[s][{std::min(a, b), std::max(a, b)}] += (a < b ? 1 : -1) + 16;
        }
        // Tetrahedra from a point near the solid rather than the origin: less cancellation.
        const glm::dvec3 p0 = pts[t.point[0]] - pts[0], p1 = pts[t.point[1]] - pts[0], p2 = pts[t.point[2]] - pts[0];
        info.signedVolume[s] += glm::dot(p0, glm::cross(p1, p2)) / 6.0;
    }
    for (std::size_t s = 0; s < info.shellCount; ++s) {
        info.chi[s] += (long long)shellPoints[s].size() - (long long)shellEdges[s].size();
        for (const auto& [edge, tally] : shellEdges[s])
            if (tally != 32) info.closed[s] = 0;
    }
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        if (faceTriangles[f] == 0) info.closed[info.faceShell[f]] = 0;
    return info;
}

BrepCounts countsFrom(const Brep& brep, const ShellInfo& shells) {
    BrepCounts counts;
    counts.V = brep.vertices().size();
    counts.E = brep.edges().size();
    counts.F = brep.faces().size();
    counts.H = brep.innerLoopCount();
    counts.B = shells.shellCount;
    counts.genusDefined = true;
    for (std::size_t s = 0; s < shells.shellCount; ++s) {
        const long long twiceGenus = 2 - shells.chi[s];
        if (!shells.closed[s] || twiceGenus < 0 || twiceGenus % 2 != 0) {
            counts.genusDefined = false;
        } else {
            counts.P += std::size_t(twiceGenus / 2);
        }
        if (shells.signedVolume[s] > 0.0) ++counts.bodies;
        if (shells.signedVolume[s] < 0.0) ++counts.cavities;
    }
    if (!counts.genusDefined) counts.P = 0;
    return counts;
}

std::string edgeName(const Brep& brep, std::uint32_t e) {
    const Brep::Edge& edge = brep.edges()[e];
    auto end = [](std::uint32_t v) { return v == kNone ? std::string("none") : std::to_string(v); };
    return "edge " + std::to_string(e) + " (vertices " + end(edge.vertex[0]) + "-" + end(edge.vertex[1]) + ")";
}

void checkEdges(const Brep& brep, Collector& out) {
    const auto edges = brep.edges();
    const std::size_t vertexCount = brep.vertices().size();
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
        const std::vector<std::uint32_t> fs = brep.edgeFaces(e);
        if (fs.size() != 2)
            out.add({"edge-two-faces",
                     edgeName(brep, e) + " adjoins " + std::to_string(fs.size()) + " face" + (fs.size() == 1 ? "" : "s") +
                         (fs.empty() ? " (a dangling edge)" : " (" + list(fs) + ")"),
                     {}, {e}, {}, fs});
        for (int end = 0; end < 2; ++end)
            if (edges[e].vertex[end] >= vertexCount)
                out.add({"edge-vertices", edgeName(brep, e) + " has no vertex at its " + (end ? "end" : "start"), {}, {e}, {}, {}});
        if (edges[e].vertex[0] == edges[e].vertex[1] && edges[e].vertex[0] < vertexCount)
            out.add({"edge-vertices", edgeName(brep, e) + " starts and ends at the same vertex", {edges[e].vertex[0]}, {e}, {}, {}});
    }
}

void checkVertices(const Brep& brep, Collector& out) {
    std::vector<std::set<std::uint32_t>> incident(brep.vertices().size());
    const auto edges = brep.edges();
    for (std::uint32_t e = 0; e < edges.size(); ++e)
        for (std::uint32_t v : edges[e].vertex)
            if (v < incident.size()) incident[v].insert(e);
    for (std::uint32_t v = 0; v < incident.size(); ++v)
        if (incident[v].size() < 3) {
            const std::vector<std::uint32_t> es(incident[v].begin(), incident[v].end());
            out.add({"vertex-three-edges",
                     "vertex " + std::to_string(v) + " has " + std::to_string(es.size()) + " edge" +
                         (es.size() == 1 ? "" : "s") + (es.empty() ? "" : " (" + list(es) + ")"),
                     {v}, es, {}, {}});
        }
}

void checkLoops(const Brep& brep, Collector& out) {
    const auto loops = brep.loops();
    const auto coedges = brep.coedges();
    const auto faces = brep.faces();
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        if (faces[f].loops.empty()) out.add({"loop-closed", "face " + std::to_string(f) + " has no loop", {}, {}, {}, {f}});
    for (std::uint32_t l = 0; l < loops.size(); ++l) {
        const std::string name = "loop " + std::to_string(l) + " of face " + std::to_string(loops[l].face);
        const std::vector<std::uint32_t> cs = brep.loopCoedges(l);
        if (cs.empty() || coedges[cs.back()].next != cs.front()) {
            out.add({"loop-closed", name + " is not a cycle of coedges", {}, {}, {l}, {loops[l].face}});
            continue;
        }
        if (cs.size() < 3) {
            out.add({"loop-closed", name + " has only " + std::to_string(cs.size()) + " edges", {}, {}, {l}, {loops[l].face}});
            continue;
        }
        for (std::size_t i = 0; i < cs.size(); ++i) {
            const std::uint32_t end = brep.coedgeEnd(cs[i]);
            const std::uint32_t nextStart = brep.coedgeStart(cs[(i + 1) % cs.size()]);
            if (end != nextStart || end == kNone) {
                out.add({"loop-closed",
                         name + ": the coedge along edge " + std::to_string(coedges[cs[i]].edge) +
                             " does not end where the next one starts",
                         {}, {coedges[cs[i]].edge, coedges[cs[(i + 1) % cs.size()]].edge}, {l}, {loops[l].face}});
                break;
            }
        }
    }
}

// Loops in their face's plane: self-crossings, loops of one face meeting, holes outside.
void checkLoopsSimple(const Brep& brep, Collector& out) {
    const auto faces = brep.faces();
    const auto vertices = brep.vertices();
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const Brep::Face& face = faces[f];
        if (glm::dot(face.plane.normal, face.plane.normal) == 0.0) continue;  // face-planar reports it
        const PlaneFrame frame(face.plane.normal);
        struct Segment {
            Point2 a, b;
            std::uint32_t loop, index, loopSize;
        };
        std::vector<Segment> segments;
        std::vector<std::vector<Point2>> polygons;
        bool complete = true;
        for (std::uint32_t loop : face.loops) {
            const std::vector<std::uint32_t> vs = brep.loopVertices(loop);
            std::vector<Point2> polygon;
            for (std::uint32_t v : vs) {
                if (v >= vertices.size()) {
                    complete = false;
                    break;
                }
                const glm::dvec2 q = frame.project(vertices[v].position);
                polygon.emplace_back(q.x, q.y);
            }
            if (!complete || polygon.size() < 3) {
                complete = false;
                break;
            }
            for (std::size_t i = 0; i < polygon.size(); ++i)
                segments.push_back({polygon[i], polygon[(i + 1) % polygon.size()], loop, std::uint32_t(i),
                                    std::uint32_t(polygon.size())});
            polygons.push_back(std::move(polygon));
        }
        if (!complete) continue;  // loop-closed or edge-vertices reports it

        // Sweep along u: only segments whose u-ranges overlap are tested exactly.
        std::vector<std::size_t> order(segments.size());
        std::iota(order.begin(), order.end(), std::size_t(0));
        auto minU = [&](std::size_t i) { return std::min(segments[i].a.x(), segments[i].b.x()); };
        auto maxU = [&](std::size_t i) { return std::max(segments[i].a.x(), segments[i].b.x()); };
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return minU(a) < minU(b); });
        std::set<std::pair<std::uint32_t, std::uint32_t>> reported;  // loop pairs (a loop with itself: crossing)
        for (std::size_t i = 0; i < order.size(); ++i) {
            for (std::size_t j = i + 1; j < order.size() && minU(order[j]) <= maxU(order[i]); ++j) {
                const Segment& s = segments[order[i]];
                const Segment& t = segments[order[j]];
                bool meet;
                const bool sameLoop = s.loop == t.loop;
                const bool adjacent = sameLoop && ((s.index + 1) % s.loopSize == t.index ||
                                                   (t.index + 1) % t.loopSize == s.index);
                if (adjacent) {
                    // Consecutive edges share a vertex; they meet elsewhere only if the loop
                    // folds back along itself.
                    const bool sFirst = (s.index + 1) % s.loopSize == t.index;
                    const Segment& first = sFirst ? s : t;
                    const Segment& second = sFirst ? t : s;
                    meet = s.loopSize > 2 && CGAL::collinear(first.a, first.b, second.b) &&
                           !CGAL::collinear_are_ordered_along_line(first.a, first.b, second.b);
                } else {
                    meet = CGAL::do_intersect(Kernel::Segment_2(s.a, s.b), Kernel::Segment_2(t.a, t.b));
                }
                if (!meet) continue;
                const std::pair<std::uint32_t, std::uint32_t> key{std::min(s.loop, t.loop), std::max(s.loop, t.loop)};
                if (!reported.insert(key).second) continue;
                if (sameLoop)
                    out.add({"loop-simple",
                             "loop " + std::to_string(s.loop) + " of face " + std::to_string(f) + " crosses itself",
                             {}, {}, {s.loop}, {f}});
                else
                    out.add({"loop-simple",
                             "loops " + std::to_string(key.first) + " and " + std::to_string(key.second) + " of face " +
                                 std::to_string(f) + " meet",
                             {}, {}, {key.first, key.second}, {f}});
            }
        }
        // The outer loop runs counter-clockwise about the normal, holes clockwise and inside it.
        auto area = [](const std::vector<Point2>& polygon) {
            double a = 0.0;
            for (std::size_t i = 0; i < polygon.size(); ++i) {
                const Point2& p = polygon[i];
                const Point2& q = polygon[(i + 1) % polygon.size()];
                a += p.x() * q.y() - q.x() * p.y();
            }
            return 0.5 * a;
        };
        // A loop that crosses itself has no meaningful direction: it is reported already.
        auto crosses = [&](std::uint32_t loop) { return reported.count({loop, loop}) != 0; };
        if (area(polygons[0]) <= 0.0 && !crosses(face.loops[0]))
            out.add({"loop-simple",
                     "the outer loop " + std::to_string(face.loops[0]) + " of face " + std::to_string(f) +
                         " runs clockwise about the face's normal",
                     {}, {}, {face.loops[0]}, {f}});
        for (std::size_t h = 1; h < polygons.size(); ++h) {
            const bool clockwise = area(polygons[h]) < 0.0;
            const auto side = CGAL::bounded_side_2(polygons[0].begin(), polygons[0].end(), polygons[h][0], Kernel());
            if ((!clockwise || side == CGAL::ON_UNBOUNDED_SIDE) && !crosses(face.loops[h]) && !crosses(face.loops[0]))
                out.add({"loop-simple",
                         "hole loop " + std::to_string(face.loops[h]) + " of face " + std::to_string(f) +
                             (clockwise ? " lies outside the outer loop" : " runs the same way as the outer loop"),
                         {}, {}, {face.loops[h]}, {f}});
        }
    }
}

void checkPlanar(const Brep& brep, double tolerance, Collector& out) {
    const auto faces = brep.faces();
    const auto vertices = brep.vertices();
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const Brep::Face& face = faces[f];
        if (glm::dot(face.plane.normal, face.plane.normal) == 0.0) {
            out.add({"face-planar", "face " + std::to_string(f) + " is degenerate: its outer loop encloses no area", {}, {}, {}, {f}});
            continue;
        }
        std::vector<std::uint32_t> off;
        double worst = 0.0;
        for (std::uint32_t loop : face.loops)
            for (std::uint32_t v : brep.loopVertices(loop)) {
                if (v >= vertices.size()) continue;
                const double d = std::abs(face.plane.distance(vertices[v].position));
                if (d > tolerance) {
                    off.push_back(v);
                    worst = std::max(worst, d);
                }
            }
        if (!off.empty())
            out.add({"face-planar",
                     "face " + std::to_string(f) + ": vertices " + list(off) + " lie off its plane (up to " +
                         std::to_string(worst) + ")",
                     off, {}, {}, {f}});
    }
}

// Triangle pairs of the surface beneath that meet other than at a shared edge or corner.
void checkFaceIntersections(const Brep& brep, Collector& out) {
    const auto pts = brep.surfacePoints();
    const auto tris = brep.triangles();
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;
    std::vector<Box> boxes;
    boxes.reserve(tris.size());
    std::vector<std::array<Point3, 3>> corners(tris.size());
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3& p = pts[tris[t].point[k]];
            corners[t][k] = Point3(p.x, p.y, p.z);
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const double lower[3] = {lo.x, lo.y, lo.z}, upper[3] = {hi.x, hi.y, hi.z};
        boxes.emplace_back(CGAL::Bbox_3(lower[0], lower[1], lower[2], upper[0], upper[1], upper[2]), t);
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> facePairs;
    auto test = [&](const Box& boxA, const Box& boxB) {
        const std::uint32_t a = boxA.info(), b = boxB.info();
        const Brep::Triangle &ta = tris[a], &tb = tris[b];
        // Corners of b that are corners of a.
        int shared = 0, sharedA[3], sharedB[3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (ta.point[i] == tb.point[j]) {
                    sharedA[shared] = i;
                    sharedB[shared] = j;
                    ++shared;
                }
        const auto& A = corners[a];
        const auto& B = corners[b];
        bool meet = false;
        if (shared == 0) {
            meet = CGAL::do_intersect(Kernel::Triangle_3(A[0], A[1], A[2]), Kernel::Triangle_3(B[0], B[1], B[2]));
        } else if (shared == 1) {
            // Sharing corner p, they meet elsewhere iff the edge opposite p in one crosses the other.
            const int i = sharedA[0], j = sharedB[0];
            meet = CGAL::do_intersect(Kernel::Segment_3(A[(i + 1) % 3], A[(i + 2) % 3]), Kernel::Triangle_3(B[0], B[1], B[2])) ||
                   CGAL::do_intersect(Kernel::Segment_3(B[(j + 1) % 3], B[(j + 2) % 3]), Kernel::Triangle_3(A[0], A[1], A[2]));
        } else if (shared == 2) {
            // Sharing edge pq, they overlap iff they are coplanar and fold onto the same side.
            const int r = 3 - sharedA[0] - sharedA[1], s = 3 - sharedB[0] - sharedB[1];
            const Point3 &p = A[sharedA[0]], &q = A[sharedA[1]];
            meet = CGAL::coplanar(p, q, A[r], B[s]) && CGAL::coplanar_orientation(p, q, A[r], B[s]) == CGAL::POSITIVE;
        } else {
            meet = true;  // the same three corners twice
        }
        if (meet) facePairs.insert({std::min(ta.face, tb.face), std::max(ta.face, tb.face)});
    };
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), test);
    for (const auto& [fa, fb] : facePairs)
        out.add({"face-intersection",
                 fa == fb ? "face " + std::to_string(fa) + " overlaps itself"
                          : "faces " + std::to_string(fa) + " and " + std::to_string(fb) +
                                " meet other than at a common edge or vertex",
                 {}, {}, {}, fa == fb ? std::vector<std::uint32_t>{fa} : std::vector<std::uint32_t>{fa, fb}});
}

// Open boundaries (edges used once), grouped into connected runs so that one missing face is
// one violation; and edges whose two uses run the same way.
void checkSkin(const Brep& brep, Collector& out) {
    const auto edges = brep.edges();
    const auto coedges = brep.coedges();
    std::vector<std::uint32_t> open;
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
        const std::uint32_t c = edges[e].coedge;
        if (c == kNone) continue;
        const std::uint32_t d = coedges[c].radialNext;
        if (d == c) {
            open.push_back(e);
        } else if (coedges[d].radialNext == c && coedges[c].reversed == coedges[d].reversed) {
            const std::vector<std::uint32_t> fs = brep.edgeFaces(e);
            out.add({"orientation",
                     "faces " + list(fs) + " both run " + edgeName(brep, e) +
                         " the same way: one of them faces the wrong way",
                     {}, {e}, {}, fs});
        }
    }
    UnionFind runs(brep.vertices().size());
    for (std::uint32_t e : open)
        if (edges[e].vertex[0] < brep.vertices().size() && edges[e].vertex[1] < brep.vertices().size())
            runs.unite(edges[e].vertex[0], edges[e].vertex[1]);
    std::map<std::uint32_t, std::vector<std::uint32_t>> byRun;
    for (std::uint32_t e : open) {
        const std::uint32_t v = edges[e].vertex[0] < brep.vertices().size() ? edges[e].vertex[0] : edges[e].vertex[1];
        byRun[v < brep.vertices().size() ? runs.find(v) : kNone].push_back(e);
    }
    for (const auto& [root, es] : byRun) {
        std::set<std::uint32_t> fs;
        for (std::uint32_t e : es)
            for (std::uint32_t f : brep.edgeFaces(e)) fs.insert(f);
        out.add({"closed-skin",
                 "the skin is open along edges " + list(es) + ", each used by one face only (a missing face?)",
                 {}, es, {}, std::vector<std::uint32_t>(fs.begin(), fs.end())});
    }
}

}  // namespace

std::vector<const Violation*> BrepReport::of(const std::string& check) const {
    std::vector<const Violation*> result;
    for (const Violation& v : violations)
        if (v.check == check) result.push_back(&v);
    return result;
}

BrepCounts countElements(const Brep& input) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    return countsFrom(brep, analyseShells(brep));
}

BrepReport validate(const Brep& input, const ValidateOptions& options) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    BrepReport report;
    const ShellInfo shells = analyseShells(brep);
    report.counts = countsFrom(brep, shells);

    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const Brep::Vertex& v : brep.vertices()) {
        lo = glm::min(lo, v.position);
        hi = glm::max(hi, v.position);
    }
    const double diagonal = brep.vertices().empty() ? 0.0 : glm::length(hi - lo);

    Collector out(options.maxViolationsPerCheck);
    checkEdges(brep, out);
    checkVertices(brep, out);
    checkLoops(brep, out);
    checkLoopsSimple(brep, out);
    checkPlanar(brep, options.planeTolerance * diagonal, out);
    checkFaceIntersections(brep, out);
    checkSkin(brep, out);

    const BrepCounts& c = report.counts;
    if (!c.genusDefined) {
        std::vector<std::uint32_t> openShells;
        for (std::uint32_t s = 0; s < shells.shellCount; ++s)
            if (!shells.closed[s] || shells.chi[s] > 2 || shells.chi[s] % 2 != 0) openShells.push_back(s);
        out.add({"euler-poincare",
                 "P is undefined: the triangulated surface of shell" + std::string(openShells.size() == 1 ? " " : "s ") +
                     list(openShells) + " is not a closed manifold",
                 {}, {}, {}, {}});
    } else if (c.eulerLeft() != c.eulerRight()) {
        out.add({"euler-poincare",
                 "V - E + F - H = " + std::to_string(c.V) + " - " + std::to_string(c.E) + " + " + std::to_string(c.F) +
                     " - " + std::to_string(c.H) + " = " + std::to_string(c.eulerLeft()) + " but 2(B - P) = 2(" +
                     std::to_string(c.B) + " - " + std::to_string(c.P) + ") = " + std::to_string(c.eulerRight()),
                 {}, {}, {}, {}});
    }
    report.violations = out.finish();
    return report;
}

double volume(const Brep& input) {
    Brep copy;
    const Brep& brep = triangulated(input, copy);
    const auto pts = brep.surfacePoints();
    double sum = 0.0;
    for (const Brep::Triangle& t : brep.triangles()) {
        const glm::dvec3 p0 = pts[t.point[0]] - pts[0], p1 = pts[t.point[1]] - pts[0], p2 = pts[t.point[2]] - pts[0];
        sum += glm::dot(p0, glm::cross(p1, p2));
    }
    return sum / 6.0;
}

}  // namespace solid

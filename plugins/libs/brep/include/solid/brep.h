#pragma once

// A boundary representation (B-rep): a solid described by the faces, edges and vertices of its
// boundary, with their connectivity, as docs/solid-modelling.md explains.
//
// Topology. Faces, loops, coedges, edges and vertices are nodes in arrays, linked by index:
//   - a Vertex is a point;
//   - an Edge joins two vertices (vertex[0] -> vertex[1] is its own direction);
//   - a Coedge is one use of an edge by a loop, in the loop's direction (a half-edge). The
//     coedges of one loop form a cycle (next / prev); the coedges of one edge form another
//     cycle (radialNext). In a valid solid every edge has exactly two coedges, running in
//     opposite directions, and each is the other's twin;
//   - a Loop is a closed, ordered cycle of coedges bounding a face. A face's first loop is its
//     outer boundary (counter-clockwise seen from outside the solid); further loops are holes
//     in the face (clockwise);
//   - a Face lies in a plane and carries a material slot.
// The structure can hold invalid solids (an edge with three faces, a dangling edge, an open
// skin): that is what validate() is for.
//
// The surface beneath. Beside its faces a B-rep keeps a triangulation of them: the triangles
// it was built from (fromTriangles), or a constrained triangulation of each face's loops
// (triangulate(), for B-reps built face by face). The genus of each shell is read from it, and
// volumes and mesh exports use it.
//
// This library (target `brep`) depends on GLM, the engine's error type and CGAL's predicates;
// it has no renderer dependency.

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace solid {

inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// The points x with dot(normal, x) == offset; normal is unit length.
struct Plane {
    glm::dvec3 normal{0.0, 0.0, 1.0};
    double offset = 0.0;
    double distance(const glm::dvec3& p) const { return glm::dot(normal, p) - offset; }
};

class Brep {
public:
    struct Vertex {
        glm::dvec3 position{0.0};
    };
    struct Edge {
        std::uint32_t vertex[2] = {kNone, kNone};
        std::uint32_t coedge = kNone;  // one of its coedges; kNone for an edge no face uses
    };
    struct Coedge {
        std::uint32_t edge = kNone;
        bool reversed = false;          // runs from edge.vertex[1] to edge.vertex[0]
        std::uint32_t loop = kNone;
        std::uint32_t next = kNone;     // the following coedge of the loop
        std::uint32_t prev = kNone;
        std::uint32_t radialNext = kNone;  // the next use of the same edge (itself if alone)
    };
    struct Loop {
        std::uint32_t face = kNone;
        std::uint32_t coedge = kNone;   // first coedge
    };
    struct Face {
        Plane plane;
        std::uint32_t material = 0;
        std::vector<std::uint32_t> loops;  // loops[0] is the outer loop, the rest are holes
    };
    // One triangle of the surface beneath, counter-clockwise seen from outside.
    struct Triangle {
        std::uint32_t point[3] = {kNone, kNone, kNone};  // indices into surfacePoints()
        std::uint32_t face = kNone;
    };

    // ---- building face by face ---------------------------------------------------------
    std::uint32_t addVertex(const glm::dvec3& position);
    // A face bounded by loops of vertex indices, each an implicit cycle (the last vertex joins
    // the first); loops[0] is the outer loop. Each consecutive pair uses the existing edge
    // between the two vertices if there is one, so faces that share an edge are connected.
    // The plane is fitted to the outer loop (Newell's method). Indices are checked: a loop
    // naming a vertex that does not exist throws engine::Error.
    std::uint32_t addFace(const std::vector<std::vector<std::uint32_t>>& loops, std::uint32_t material = 0);
    // An edge that no face uses yet (a wire edge); either end may be kNone (no vertex).
    std::uint32_t addEdge(std::uint32_t from, std::uint32_t to);
    // Builds the surface beneath from the faces: a constrained Delaunay triangulation of each
    // face's loops in its plane. A face whose loops cross themselves or each other, or have
    // fewer than three vertices, gets no triangles (validate() names it). Replaces any surface.
    void triangulate();

    // ---- building from triangles ------------------------------------------------------
    struct MergeOptions {
        // Adjacent triangles of the same material merge into one face when their normals
        // differ by at most angleTolerance (radians) and their corners lie within
        // planeTolerance of the face's plane, in units of the mesh's bounding-box diagonal.
        double angleTolerance = 1e-6;
        double planeTolerance = 1e-9;
    };
    // Welds points with identical coordinates, drops triangles with a repeated corner, then
    // merges coplanar neighbours (across edges that exactly two triangles share) into
    // polygonal faces, whose loops are the boundaries of the merged regions. A flat triangle
    // (corners collinear to 1e-6 of its longest edge, as meshers leave where two points almost
    // coincide) joins the face of a neighbour whose plane holds it. Points where
    // only two collinear face boundaries meet are not vertices of the B-rep. `materials` is
    // empty or one slot per triangle. Throws engine::Error for out-of-range indices or
    // non-finite points.
    static Brep fromTriangles(std::span<const glm::dvec3> points, std::span<const std::uint32_t> indices,
                              std::span<const std::uint32_t> materials, const MergeOptions& options);
    static Brep fromTriangles(std::span<const glm::dvec3> points, std::span<const std::uint32_t> indices,
                              std::span<const std::uint32_t> materials = {}) {
        return fromTriangles(points, indices, materials, MergeOptions{});
    }

    // ---- access ------------------------------------------------------------------------
    std::span<const Vertex> vertices() const { return vertices_; }
    std::span<const Edge> edges() const { return edges_; }
    std::span<const Coedge> coedges() const { return coedges_; }
    std::span<const Loop> loops() const { return loops_; }
    std::span<const Face> faces() const { return faces_; }
    std::span<const glm::dvec3> surfacePoints() const { return surfacePoints_; }
    std::span<const Triangle> triangles() const { return triangles_; }

    // The vertex a coedge starts / ends at (kNone if its edge lacks one).
    std::uint32_t coedgeStart(std::uint32_t coedge) const;
    std::uint32_t coedgeEnd(std::uint32_t coedge) const;
    // The faces that use an edge, once per use (a face appears twice if two of its loops'
    // coedges use the edge).
    std::vector<std::uint32_t> edgeFaces(std::uint32_t edge) const;
    // The coedges of a loop in order (stops after coedges().size() steps on a broken cycle).
    std::vector<std::uint32_t> loopCoedges(std::uint32_t loop) const;
    // The vertices of a loop in order: the start of each coedge.
    std::vector<std::uint32_t> loopVertices(std::uint32_t loop) const;
    std::size_t innerLoopCount() const;  // H

private:
    std::uint32_t findOrAddEdge(std::uint32_t a, std::uint32_t b, bool& reversed);
    void linkRadial(std::uint32_t coedge);

    std::vector<Vertex> vertices_;
    std::vector<Edge> edges_;
    std::vector<Coedge> coedges_;
    std::vector<Loop> loops_;
    std::vector<Face> faces_;
    std::vector<glm::dvec3> surfacePoints_;
    std::vector<Triangle> triangles_;
    // Edges by their (unordered) pair of vertices, so that faces added later find them.
    std::unordered_map<std::uint64_t, std::uint32_t> edgeLookup_;
};

// ---- analysis ---------------------------------------------------------------------------

// The counts of the Euler–Poincaré law V - E + F - H = 2(B - P).
struct BrepCounts {
    std::size_t V = 0, E = 0, F = 0;
    std::size_t H = 0;  // inner loops (holes in faces)
    // Shells: connected pieces of the skin (faces linked through shared edges). A solid with
    // an inner cavity has two shells; B counts shells, since the law holds per shell.
    std::size_t B = 0;
    // Passages: the sum over shells of the genus of the triangulated surface, (2 - chi) / 2
    // with chi = V - E + F of its triangles. Only defined when every shell's triangles form a
    // closed, edge-manifold surface (genusDefined).
    std::size_t P = 0;
    bool genusDefined = false;
    // Bodies and cavities: shells enclosing positive volume (outward-facing) and shells
    // enclosing negative volume (facing inwards, the walls of a cavity). A sphere with an
    // inner spherical cavity has B = 2, bodies = 1, cavities = 1.
    std::size_t bodies = 0, cavities = 0;

    long long eulerLeft() const { return (long long)V - (long long)E + (long long)F - (long long)H; }
    long long eulerRight() const { return 2 * ((long long)B - (long long)P); }
};

// One broken rule, with the elements that break it.
struct Violation {
    std::string check;    // one of the names in validate()'s comment
    std::string message;  // names the elements and what is wrong with them
    std::vector<std::uint32_t> vertices, edges, loops, faces;
};

struct BrepReport {
    BrepCounts counts;
    std::vector<Violation> violations;
    bool valid() const { return violations.empty(); }
    // The violations of one check (empty if it passed).
    std::vector<const Violation*> of(const std::string& check) const;
};

struct ValidateOptions {
    // Distance within which a vertex counts as on its face's plane, relative to the B-rep's
    // bounding-box diagonal.
    double planeTolerance = 1e-7;
    // Each check reports at most this many violations (the message of the last says so).
    std::size_t maxViolationsPerCheck = 20;
};

// Runs every check. The checks, by name:
//   edge-two-faces      every edge adjoins exactly two faces
//   edge-vertices       every edge has a vertex at each end, and they differ
//   vertex-three-edges  at least three edges meet at each vertex
//   loop-closed         each loop is a cycle of at least three coedges, each ending where the
//                       next starts
//   loop-simple         no loop crosses or touches itself, loops of one face do not meet, and
//                       holes lie inside the outer loop
//   face-planar         each face's vertices lie on its plane
//   face-intersection   faces meet only at common edges or vertices (tested on the surface
//                       beneath with exact predicates)
//   closed-skin         the faces form a closed skin: every edge use is matched by another
//   orientation         the two uses of each edge run in opposite directions (consistently
//                       oriented faces)
//   euler-poincare      V - E + F - H = 2(B - P); fails too when P is undefined
BrepReport validate(const Brep& brep, const ValidateOptions& options = {});

BrepCounts countElements(const Brep& brep);

// Volume enclosed by the surface beneath, by the divergence theorem (sum of the signed volumes
// of the tetrahedra spanned by the origin and each triangle): exact for the triangles, negative
// for inward-facing shells, so a cavity's volume is subtracted.
double volume(const Brep& brep);

// Writes the surface beneath: OBJ with one group per face (`g face<i>`) and `usemtl
// material<slot>`; PLY (ASCII) with face and material properties per triangle; binary STL
// (little-endian floats, each triangle with its outward unit normal; every surface point is
// rounded to float once, so a closed B-rep gives a watertight STL). Throws engine::Error if
// the file cannot be written.
void writeObj(const Brep& brep, const std::filesystem::path& path);
void writePly(const Brep& brep, const std::filesystem::path& path);
void writeStl(const Brep& brep, const std::filesystem::path& path);

}  // namespace solid

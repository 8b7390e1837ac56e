// The surface beneath a B-rep built face by face: each face's loops, projected onto its plane,
// become the constraints of a 2D constrained Delaunay triangulation (CGAL); the triangles
// inside the face are those separated from the unbounded region by an odd number of loops.

#include <solid/brep.h>

#include "brep_internal.h"
#include "plane_frame.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <deque>
#include <exception>

namespace solid {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
    std::uint32_t vertex = kNone;  // the B-rep vertex; kNone until the point is named
};
struct FaceInfo {
    int nesting = -1;  // loops crossed from the unbounded region; odd is inside the face
};
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using FaceBaseInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceBaseInfo>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Crossing constraints make insertion throw: a face whose loops cross is not triangulated.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, DataStructure, CGAL::No_constraint_intersection_tag>;

// Flood-fills the faces reachable from `start` without crossing a constraint with `nesting`,
// and queues the constrained edges on the way for the next level.
void markRegion(Cdt& cdt, Cdt::Face_handle start, int nesting, std::deque<Cdt::Edge>& border) {
    std::deque<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
        const Cdt::Face_handle face = queue.front();
        queue.pop_front();
        if (face->info().nesting != -1) continue;
        face->info().nesting = nesting;
        for (int i = 0; i < 3; ++i) {
            const Cdt::Face_handle neighbour = face->neighbor(i);
            if (neighbour->info().nesting != -1) continue;
            if (cdt.is_constrained(Cdt::Edge(face, i)))
                border.emplace_back(face, i);
            else
                queue.push_back(neighbour);
        }
    }
}

void markNesting(Cdt& cdt) {
    std::deque<Cdt::Edge> border;
    markRegion(cdt, cdt.infinite_face(), 0, border);
    while (!border.empty()) {
        const Cdt::Edge edge = border.front();
        border.pop_front();
        const Cdt::Face_handle neighbour = edge.first->neighbor(edge.second);
        if (neighbour->info().nesting == -1) markRegion(cdt, neighbour, edge.first->info().nesting + 1, border);
    }
}

}  // namespace

void Brep::triangulate() {
    surfacePoints_.clear();
    triangles_.clear();
    for (const Vertex& vertex : vertices_) surfacePoints_.push_back(vertex.position);

    for (std::uint32_t faceIndex = 0; faceIndex < faces_.size(); ++faceIndex) {
        const Face& face = faces_[faceIndex];
        if (face.loops.empty() || glm::dot(face.plane.normal, face.plane.normal) == 0.0) continue;
        const PlaneFrame frame(face.plane.normal);
        Cdt cdt;
        bool usable = true;
        try {
            for (std::uint32_t loop : face.loops) {
                const std::vector<std::uint32_t> loopVerts = loopVertices(loop);
                if (loopVerts.size() < 3) {
                    usable = false;
                    break;
                }
                std::vector<Cdt::Vertex_handle> handles;
                for (std::uint32_t v : loopVerts) {
                    if (v >= vertices_.size()) {
                        usable = false;
                        break;
                    }
                    const glm::dvec2 q = frame.project(vertices_[v].position);
                    const Cdt::Vertex_handle handle = cdt.insert(Cdt::Point(q.x, q.y));
                    // Two vertices that project onto one point: the face is degenerate.
                    if (handle->info().vertex != kNone && handle->info().vertex != v) usable = false;
                    handle->info().vertex = v;
                    handles.push_back(handle);
                }
                if (!usable) break;
                for (std::size_t i = 0; i < handles.size(); ++i)
                    cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
            }
        } catch (const std::exception&) {
            usable = false;  // the constraints cross: CGAL refuses them
        }
        if (!usable) continue;
        markNesting(cdt);
        for (auto it = cdt.finite_faces_begin(); it != cdt.finite_faces_end(); ++it) {
            if (it->info().nesting % 2 != 1) continue;
            Triangle triangle;
            for (int i = 0; i < 3; ++i) triangle.point[i] = it->vertex(i)->info().vertex;
            triangle.face = faceIndex;
            triangles_.push_back(triangle);
        }
    }
}

const Brep& triangulated(const Brep& brep, Brep& scratch) {
    if (!brep.triangles().empty() || brep.faces().empty()) return brep;
    scratch = brep;
    scratch.triangulate();
    return scratch;
}

}  // namespace solid

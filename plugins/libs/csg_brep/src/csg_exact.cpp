// The exact boundary of a polyhedral CSG tree: each leaf becomes a closed triangle mesh with
// exact (lazy rational) coordinates, transformed exactly so that its faces stay planar, and
// the tree is evaluated bottom-up with CGAL's corefinement booleans.

#include <solid/csg_brep.h>

#include <engine/error.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace solid {

namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// A box [lo, hi] in a leaf's frame, placed by the leaf's transform.
ExactMesh boxMesh(const glm::dvec3& lo, const glm::dvec3& hi, const csg::Affine& solidFromLocal) {
    const glm::dmat3& m = solidFromLocal.linear;  // column-major: m[column][row]
    const glm::dvec3& t = solidFromLocal.translation;
    const CGAL::Aff_transformation_3<Kernel> place(m[0][0], m[1][0], m[2][0], t.x, m[0][1], m[1][1], m[2][1], t.y,
                                                   m[0][2], m[1][2], m[2][2], t.z);
    ExactMesh mesh;
    ExactMesh::Vertex_index corner[8];
    for (int i = 0; i < 8; ++i) {
        const Kernel::Point_3 local(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        corner[i] = mesh.add_vertex(place.transform(local));
    }
    // Corner i has x from bit 0, y from bit 1, z from bit 2; each quad counter-clockwise
    // from outside. A mirroring transform turns them inside out: reverse them then.
    const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    const bool mirrored = glm::determinant(m) < 0.0;
    for (const auto& q : quads) {
        if (mirrored) {
            mesh.add_face(corner[q[0]], corner[q[2]], corner[q[1]]);
            mesh.add_face(corner[q[0]], corner[q[3]], corner[q[2]]);
        } else {
            mesh.add_face(corner[q[0]], corner[q[1]], corner[q[2]]);
            mesh.add_face(corner[q[0]], corner[q[2]], corner[q[3]]);
        }
    }
    return mesh;
}

class Evaluator {
public:
    explicit Evaluator(const csg::Solid& solid) : solid_(solid) {
        // A half-space becomes a box that covers the whole solid on its inner side.
        const csg::Box& b = solid.bounds();
        for (int i = 0; i < 8; ++i) corners_[i] = {i & 1 ? b.upper.x : b.lower.x, i & 2 ? b.upper.y : b.lower.y,
                                                   i & 4 ? b.upper.z : b.lower.z};
    }

    // nullopt: the empty set.
    std::optional<ExactMesh> evaluate(std::uint32_t node) {
        const csg::Solid::Node& n = solid_.nodes()[node];
        if (n.leaf) return leaf(solid_.primitives()[n.leafIndex]);
        std::optional<ExactMesh> a = evaluate(n.left);
        std::optional<ExactMesh> b = evaluate(n.right);
        switch (n.op) {
            case csg::Operation::Union:
                if (!a) return b;
                if (!b) return a;
                break;
            case csg::Operation::Intersection:
                if (!a || !b) return std::nullopt;
                break;
            case csg::Operation::Difference:
                if (!a || !b) return a;
                break;
        }
        ExactMesh out;
        bool manifold = false;
        switch (n.op) {
            case csg::Operation::Union: manifold = PMP::corefine_and_compute_union(*a, *b, out); break;
            case csg::Operation::Intersection: manifold = PMP::corefine_and_compute_intersection(*a, *b, out); break;
            case csg::Operation::Difference: manifold = PMP::corefine_and_compute_difference(*a, *b, out); break;
        }
        if (!manifold)
            throw engine::Error(std::string("exact B-rep: the ") + csg::operationName(n.op) + " at tree node " +
                                std::to_string(node) +
                                " is not a manifold solid (its operands touch along an edge or at a point), so it "
                                "has no valid B-rep; move an operand or use the level-set method");
        if (out.number_of_faces() == 0) return std::nullopt;
        return out;
    }

private:
    ExactMesh leaf(const csg::Solid::Leaf& leaf) const {
        const csg::Primitive& p = leaf.primitive;
        switch (p.kind) {
            case csg::PrimitiveKind::Box: return boxMesh(-p.halfSize, p.halfSize, leaf.solidFromLocal);
            case csg::PrimitiveKind::HalfSpace: {
                const csg::Affine localFromSolid = leaf.solidFromLocal.inverse();
                double reach = 1.0;
                for (const glm::dvec3& c : corners_) {
                    const glm::dvec3 q = localFromSolid.point(c);
                    reach = std::max({reach, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
                }
                reach *= 2.0;
                return boxMesh({-reach, -reach, -reach}, {reach, 0.0, reach}, leaf.solidFromLocal);
            }
            default:
                throw engine::Error(std::string("exact B-rep: a ") + csg::primitiveKindName(p.kind) +
                                    " is curved; only boxes and half-spaces have an exact polyhedral B-rep "
                                    "(use the level-set method)");
        }
    }

    const csg::Solid& solid_;
    glm::dvec3 corners_[8];
};

}  // namespace

Mesh exactMesh(const csg::Solid& solid) {
    if (!polyhedral(solid))
        throw engine::Error("exact B-rep: the tree has curved primitives; only boxes and half-spaces have an exact "
                            "polyhedral B-rep (use the level-set method)");
    Evaluator evaluator(solid);
    const std::optional<ExactMesh> result = evaluator.evaluate(solid.root());
    if (!result) throw engine::Error("exact B-rep: the solid is empty (its booleans leave no volume)");
    Mesh mesh;
    std::vector<std::uint32_t> index(result->number_of_vertices() + result->number_of_removed_vertices(), 0);
    for (const ExactMesh::Vertex_index v : result->vertices()) {
        const Kernel::Point_3& p = result->point(v);
        index[v] = std::uint32_t(mesh.points.size());
        mesh.points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    for (const ExactMesh::Face_index f : result->faces()) {
        for (const ExactMesh::Vertex_index v : CGAL::vertices_around_face(result->halfedge(f), *result))
            mesh.indices.push_back(index[v]);
    }
    return mesh;
}

}  // namespace solid

#pragma once

// Constructive solid geometry: a solid is a binary tree whose leaves are primitive solids, each
// placed by an affine transform, and whose inner nodes are the regularized booleans union,
// intersection and difference. The tree is the model: it is never converted to a boundary
// representation, and every query (ray spans, point classification, distance bounds) evaluates
// it directly.
//
// This library (target `csg_core`) has no dependency on the renderer beyond GLM; the `csg`
// plugin, the csg-info tool, the tests and the benchmark link it, and so can other modellers
// (B-rep conversion, voxelisation) that need point classification or ray intervals.
//
// All geometry is double precision. "Solid space" is the space of the tree's root.

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace csg {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// An axis-aligned box; empty when lower > upper on some axis. May be infinite.
struct Box {
    glm::dvec3 lower{kInf};
    glm::dvec3 upper{-kInf};

    bool empty() const { return lower.x > upper.x || lower.y > upper.y || lower.z > upper.z; }
    bool finite() const;
    void extend(const glm::dvec3& p);
    void extend(const Box& b);
    Box overlap(const Box& b) const;
    glm::dvec3 extent() const { return upper - lower; }
    double diagonal() const;  // 0 for an empty box
    // The parameter range [t0, t1] in which the ray o + t d is inside the box, clipped to
    // the range [t0, t1] passed in; false if there is none.
    bool clipRay(const glm::dvec3& o, const glm::dvec3& invD, double& t0, double& t1) const {
        // Slabs entered at the near side first, chosen by the direction's sign, so that no swap
        // or early exit branches in this innermost loop of every query. A ray parallel to a
        // slab (invD infinite) gets -inf / +inf from inside it and +inf / -inf from outside; a
        // ray on a slab's plane gets NaN, which the comparisons ignore (on the boundary is
        // inside).
        for (int axis = 0; axis < 3; ++axis) {
            const bool negative = std::signbit(invD[axis]);
            const double near = ((negative ? upper[axis] : lower[axis]) - o[axis]) * invD[axis];
            const double far = ((negative ? lower[axis] : upper[axis]) - o[axis]) * invD[axis];
            if (near > t0) t0 = near;
            if (far < t1) t1 = far;
        }
        return t0 <= t1;
    }
};

// x -> linear * x + translation.
struct Affine {
    glm::dmat3 linear{1.0};
    glm::dvec3 translation{0.0};

    glm::dvec3 point(const glm::dvec3& p) const { return linear * p + translation; }
    glm::dvec3 vector(const glm::dvec3& v) const { return linear * v; }
    Affine operator*(const Affine& inner) const {
        return {linear * inner.linear, linear * inner.translation + translation};
    }
    Affine inverse() const;
    // translate * rotate * scale (scale applied first), as scene nodes compose them.
    static Affine trs(const glm::dvec3& translate, const glm::dquat& rotate, const glm::dvec3& scale);
};

// The primitive solids, each in its own frame (y is the axis of the round ones):
//   Sphere     radius r around the origin.
//   Box        |x| <= hx, |y| <= hy, |z| <= hz (halfSize).
//   Cylinder   x^2 + z^2 <= r^2, |y| <= h/2: a capped cylinder.
//   Cone       x^2 + z^2 <= rho(y)^2, |y| <= h/2, rho linear from radius at y = -h/2 to
//              topRadius at y = +h/2; topRadius 0 is a capped cone, > 0 a truncated one.
//   Torus      the points within minorRadius of the circle of majorRadius in the xz plane.
//   HalfSpace  y <= 0 (outward normal +y); unbounded, so it must be intersected with or
//              subtracted from a bounded solid.
enum class PrimitiveKind : std::uint8_t { Sphere, Box, Cylinder, Cone, Torus, HalfSpace };
const char* primitiveKindName(PrimitiveKind kind);

struct Primitive {
    PrimitiveKind kind = PrimitiveKind::Sphere;
    double radius = 1.0;         // sphere, cylinder, cone (bottom)
    double topRadius = 0.0;      // cone (top)
    double halfHeight = 0.5;     // cylinder, cone
    glm::dvec3 halfSize{0.5};    // box
    double majorRadius = 1.0;    // torus
    double minorRadius = 0.25;   // torus

    static Primitive sphere(double radius);
    static Primitive box(const glm::dvec3& size);
    static Primitive cylinder(double radius, double height);
    static Primitive cone(double bottomRadius, double topRadius, double height);
    static Primitive torus(double majorRadius, double minorRadius);
    static Primitive halfSpace();

    // Exact local volume (infinite for a half-space).
    double volume() const;
};

enum class Operation : std::uint8_t { Union, Intersection, Difference };
const char* operationName(Operation op);

enum class Classification : std::uint8_t { Outside, Boundary, Inside };

// A point where a ray crosses a primitive's surface. primitive == kNoPrimitive marks an end that
// is not a surface (the ray's clipping range, or infinity).
struct Boundary {
    static constexpr std::uint32_t kNoPrimitive = 0xFFFFFFFFu;
    double t = 0.0;
    std::uint32_t primitive = kNoPrimitive;  // index into Solid::primitives()
    std::uint8_t face = 0;                   // which face of the primitive (box side, cap, ...)
    bool flipped = false;                    // the solid lies on the primitive's outer side here
    bool isSurface() const { return primitive != kNoPrimitive; }
};

// A parameter interval [enter.t, exit.t] in which the ray is inside the solid.
struct Span {
    Boundary enter, exit;
};

// A surface point found by a ray, in solid space.
struct SurfaceHit {
    double t = 0.0;
    glm::dvec3 normal{0.0};     // unit, pointing out of the solid (reversed on cut faces)
    glm::dvec2 uv{0.0};         // the primitive's own parameterisation
    std::uint32_t primitive = 0;
    std::uint32_t materialSlot = 0;
};

class Solid;

// Per-thread scratch memory for ray queries: sized once for a solid (reserve), then reused for
// every ray without allocating. Not shared between threads.
class Workspace {
public:
    void reserve(const Solid& solid);  // allocates only if the solid needs more than it has

private:
    friend class Solid;
    void grow(const Solid& solid);
    struct Frontier {
        double t;             // where the ray enters the node's culling box
        std::uint32_t order;  // the node's place in the program: breaks ties independently of input order
        std::uint32_t item;   // a part's node, or kUnionItem | the index of a union's entry in Solid::unions_
    };
    static constexpr std::uint32_t kUnionItem = 0x80000000u;
    std::vector<Span> spans_;
    std::vector<std::uint32_t> listStarts_;
    std::vector<Frontier> frontier_;  // the root union's nodes still to visit, nearest first
};

class Solid {
public:
    // A leaf placed in solid space. It is also the index of the new primitive in primitives().
    struct Leaf {
        Primitive primitive;
        Affine solidFromLocal;
        std::uint32_t materialSlot = 0;
    };
    // Node indices: leaves and operations share one numbering.
    std::uint32_t addLeaf(const Primitive& primitive, const Affine& solidFromLocal, std::uint32_t materialSlot = 0);
    std::uint32_t addOperation(Operation op, std::uint32_t left, std::uint32_t right);
    // An n-ary operation: the union or the intersection of the operands, or the first operand
    // minus all the others (A - B - C = A - (B u C)). The operands (the cutters of a
    // difference) are grouped into a binary tree by their bounds, a median split of their
    // centres along the widest axis, so that culling prunes whole regions and neither the
    // tree nor any query result depends on the order of the operands. Returns its root.
    std::uint32_t addOperation(Operation op, std::span<const std::uint32_t> operands);
    // Makes `root` the solid and prepares it for queries (bounds, culling boxes, the
    // evaluation program). Throws std::invalid_argument if the solid is unbounded. No node may
    // be added afterwards.
    void finalize(std::uint32_t root);

    bool finalized() const { return !program_.empty(); }
    std::size_t nodeCount() const { return nodes_.size(); }
    std::size_t depth() const { return depth_; }
    std::span<const Leaf> primitives() const { return leaves_; }
    // Bounds of the solid; tight for every primitive, an intersection's bounds are the overlap
    // of its operands' and a difference's those of its first operand (clipped by half-spaces).
    const Box& bounds() const { return bounds_; }
    // Spans a ray query can return at most; what Workspace::reserve sizes for.
    std::size_t maxSpans() const { return leafSpanCapacity_; }

    // ---- ray queries ------------------------------------------------------------------
    // The spans of the ray o + t d inside the solid, clipped to [tMin, tMax], sorted and
    // disjoint; spans shorter than the solid's sliver tolerance are dropped and spans that
    // touch are merged. A clipped end has no primitive. The result lives in `workspace` until
    // its next query. `d` need not be unit length.
    std::span<const Span> spans(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax,
                                Workspace& workspace) const;
    // The first surface crossing with tMin < t < tMax, ignoring crossings closer to the origin
    // than selfHitDistance() (so that a ray leaving a surface does not hit it again).
    bool firstHit(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax, Workspace& workspace,
                  SurfaceHit& hit) const;
    // The same crossing as firstHit, without its normal and uv (what an occlusion test needs).
    bool firstCrossing(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax, Workspace& workspace,
                       Boundary& crossing) const;
    // The outward unit normal and uv at a boundary of a span of the ray.
    SurfaceHit surfaceAt(const Boundary& boundary, const glm::dvec3& o, const glm::dvec3& d) const;

    // ---- point queries ----------------------------------------------------------------
    bool contains(const glm::dvec3& p) const;  // inside or on the boundary
    // A function that is negative inside, positive outside and 1-Lipschitz, so that its
    // absolute value never exceeds the distance to the boundary (it equals it near smooth parts
    // of most primitives). Unions take the minimum, intersections the maximum, differences
    // max(a, -b), and every node's value is raised to the signed distance to its bounds (also
    // a lower bound), which lets a union skip operands farther than the nearest one found.
    double distanceBound(const glm::dvec3& p) const;
    // Inside / outside if the point is farther than `tolerance` from the boundary as
    // distanceBound() sees it, Boundary otherwise. Consistent with spans(): points strictly
    // inside a span are Inside or Boundary, points outside every span Outside or Boundary.
    Classification classify(const glm::dvec3& p, double tolerance) const;

    // Distance (solid units) below which ray crossings are merged or dropped: 1e-9 of the
    // bounds' diagonal, far below any modelled feature and far above double rounding.
    double sliverLength() const { return sliverLength_; }
    // 1e-6 of the bounds' diagonal: the float rounding of a ray origin placed on a surface.
    double selfHitDistance() const { return selfHitDistance_; }

    // For the tessellator: membership of a point, and the sign structure of the tree.
    struct Node {
        bool leaf = true;
        Operation op = Operation::Union;
        std::uint32_t left = 0, right = 0;  // operations
        std::uint32_t leafIndex = 0;        // leaves
        Box bounds;                         // bounds of the node's solid (before finalize: not clipped by half-spaces)
        Box cullBox;                        // bounds within which the node can change the result
    };
    std::span<const Node> nodes() const { return nodes_; }
    std::uint32_t root() const { return root_; }

private:
    friend class Workspace;
    friend std::vector<float> packForShader(const Solid& solid);
    enum class Instruction : std::uint8_t { Leaf, Begin, Middle, End };
    struct Step {
        Instruction instruction;
        Operation op = Operation::Union;  // the node's operation (Begin, Middle, End)
        bool culled = false;              // Leaf, Begin: the culling box is empty, no ray reaches the node
        std::uint32_t node;
        std::uint32_t jump;               // Begin / Middle: the step after the node's End
        std::uint32_t leaf = 0;           // Leaf: the leaf's index
        double box[6] = {};               // Leaf, Begin: the culling box, lower x, y, z, then upper x, y, z
    };
    // A ray query's constants, computed once per query.
    struct Query {
        glm::dvec3 o, d, invD;
        double tMin, tMax;
        double eps;                 // the sliver length in units of t
        int nearSlab[3], farSlab[3];  // per axis: the index in Step::box of the side the ray enters and leaves by
    };
    Query query(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax) const;
    void emit(std::uint32_t node);
    std::size_t computeDepth() const;
    std::uint32_t groupByBounds(Operation op, std::span<std::uint32_t> operands);
    // Runs the program steps [begin, end) (one subtree) and leaves its span list at
    // arena[base, returned end).
    std::uint32_t run(std::size_t begin, std::size_t end, const Query& ray, Workspace& workspace, std::uint32_t base) const;
    bool firstCrossingOfRootUnion(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax, double near,
                                  Workspace& workspace, Boundary& crossing) const;
    void buildRootUnion();

    // The union nodes of the root union's hierarchy (the root first), each with the culling
    // boxes of its two operands side by side, so that the front-to-back search tests both
    // operands of a node at once from one small record (docs/csg.md, "Grouping the operands").
    // Two doubles, one per operand (GCC and Clang vector extensions: SSE2 on x86-64).
    typedef double Pair __attribute__((vector_size(16)));
    struct UnionNode {
        Pair bounds[2][3];  // [lower, upper][axis]; an empty box is (+inf, -inf), which every ray misses
        std::uint32_t order[2];           // the operands' places in the program
        std::uint32_t item[2];            // as Workspace::Frontier::item
    };
    std::vector<UnionNode> unions_;

    std::vector<Leaf> leaves_;
    std::vector<Node> nodes_;
    std::vector<Step> program_;
    // Per node: where its steps start in the program and the step after its last one.
    std::vector<std::uint32_t> programBegin_, programEnd_;
    // Per node: a hash of its content (primitives, transforms, operations, not materials) that
    // orders operands with equal bounds independently of their input order.
    std::vector<std::uint64_t> fingerprints_;
    std::size_t rootUnionFrontier_ = 0;  // entries firstCrossingOfRootUnion's frontier can hold at most
    std::uint32_t root_ = 0;
    std::size_t depth_ = 0;
    std::size_t leafSpanCapacity_ = 0;
    Box bounds_;
    double sliverLength_ = 0.0;
    double selfHitDistance_ = 0.0;
    // Per leaf: local-from-solid transform, the normal matrix, and the smallest singular value
    // of solidFromLocal (local distances times it are lower bounds of solid distances).
    std::vector<Affine> localFromSolid_;
    std::vector<glm::dmat3> normalMatrix_;
    std::vector<double> distanceScale_;
};

inline void Workspace::reserve(const Solid& solid) {
    // Checked on every ray: the common case (already large enough) stays inline.
    if (spans_.size() < 2 * solid.maxSpans() + 4 || listStarts_.size() < solid.depth() + 2 ||
        frontier_.capacity() < solid.rootUnionFrontier_)
        grow(solid);
}

// ---- per-primitive functions (local frame) -------------------------------------------
// Spans of the whole line o + t d inside the primitive (at most 2; infinite ends for the
// half-space, which carry no primitive). Returns the count.
int primitiveSpans(const Primitive& primitive, const glm::dvec3& o, const glm::dvec3& d, Span spans[2]);
bool primitiveContains(const Primitive& primitive, const glm::dvec3& p);
// 1-Lipschitz, negative inside; |value| <= distance to the surface.
double primitiveDistanceBound(const Primitive& primitive, const glm::dvec3& p);
// Outward normal (not unit length) of `face` at a point on it.
glm::dvec3 primitiveNormal(const Primitive& primitive, int face, const glm::dvec3& p);
glm::dvec2 primitiveUv(const Primitive& primitive, int face, const glm::dvec3& p);
// Tight solid-space bounds of the transformed primitive (infinite for a half-space).
Box primitiveBounds(const Primitive& primitive, const Affine& solidFromLocal);

// Eigenvalues (ascending) and unit eigenvectors (columns) of a symmetric 3x3 matrix (Jacobi).
void symmetricEigen(const glm::dmat3& m, glm::dvec3& values, glm::dmat3& vectors);

}  // namespace csg

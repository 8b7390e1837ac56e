// The CSG tree: construction, bounds and culling boxes, and its evaluation along rays and at
// points.
//
// N-ary operations are grouped by their operands' bounds as they are added (a median-split
// hierarchy), so that the binary tree is a bounding volume hierarchy over the parts and does not
// depend on the order the operands were written in.
//
// Ray queries run a flat program compiled from the tree at finalize(): for an operation node,
// Begin (cull the whole subtree if the ray misses its box), the left operand's steps, Middle
// (skip the right operand when the left result already decides the node), the right
// operand's steps, End (combine the two span lists on top of the stack). The span lists live
// one after another in the workspace, so a query allocates nothing and uses no recursion,
// whatever the depth of the tree. The nearest hit of a solid whose root is a union is found
// front to back instead (firstCrossingOfRootUnion), stopping as soon as no part further along the
// ray can change it.

#include <csg/solid.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace csg {

// ---- Box, Affine -------------------------------------------------------------------------

bool Box::finite() const {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(lower[i]) || !std::isfinite(upper[i])) return false;
    return true;
}

void Box::extend(const glm::dvec3& p) {
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
}

void Box::extend(const Box& b) {
    lower = glm::min(lower, b.lower);
    upper = glm::max(upper, b.upper);
}

Box Box::overlap(const Box& b) const {
    Box r;
    r.lower = glm::max(lower, b.lower);
    r.upper = glm::min(upper, b.upper);
    return r;
}

double Box::diagonal() const { return empty() ? 0.0 : glm::length(upper - lower); }

Affine Affine::inverse() const {
    const glm::dmat3 inv = glm::inverse(linear);
    return {inv, -(inv * translation)};
}

Affine Affine::trs(const glm::dvec3& translate, const glm::dquat& rotate, const glm::dvec3& scale) {
    glm::dmat3 m = glm::mat3_cast(rotate);
    m[0] *= scale.x;
    m[1] *= scale.y;
    m[2] *= scale.z;
    return {m, translate};
}

const char* operationName(Operation op) {
    switch (op) {
        case Operation::Union: return "union";
        case Operation::Intersection: return "intersection";
        case Operation::Difference: return "difference";
    }
    return "?";
}

// ---- construction ------------------------------------------------------------------------

namespace {

// The part of `box` where n . x <= c: the box's corners on that side and the points where its
// edges cross the plane.
Box clipBoxByPlane(const Box& box, const glm::dvec3& n, double c) {
    if (box.empty() || !box.finite()) return box;
    auto corner = [&](int i) {
        return glm::dvec3((i & 1) ? box.upper.x : box.lower.x, (i & 2) ? box.upper.y : box.lower.y,
                          (i & 4) ? box.upper.z : box.lower.z);
    };
    Box result;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 p = corner(i);
        const double side = glm::dot(n, p) - c;
        if (side <= 0.0) result.extend(p);
        for (int axis = 0; axis < 3; ++axis) {
            const int j = i | (1 << axis);
            if (j == i) continue;
            const glm::dvec3 q = corner(j);
            const double other = glm::dot(n, q) - c;
            if ((side < 0.0) != (other < 0.0) && side != other) result.extend(p + (side / (side - other)) * (q - p));
        }
    }
    return result;
}

// Content hashes (fingerprints): a running hash of 64-bit words, splitmix64's finaliser.
std::uint64_t mix(std::uint64_t hash, std::uint64_t word) {
    std::uint64_t z = hash ^ (word + 0x9E3779B97F4A7C15ull + (hash << 6) + (hash >> 2));
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

std::uint64_t mix(std::uint64_t hash, double value) {
    return mix(hash, std::bit_cast<std::uint64_t>(value == 0.0 ? 0.0 : value));  // -0 and +0 alike
}

std::uint64_t leafFingerprint(const Primitive& p, const Affine& solidFromLocal) {
    std::uint64_t h = mix(0, std::uint64_t(p.kind));
    for (const double v : {p.radius, p.topRadius, p.halfHeight, p.halfSize.x, p.halfSize.y, p.halfSize.z,
                           p.majorRadius, p.minorRadius})
        h = mix(h, v);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) h = mix(h, solidFromLocal.linear[c][r]);
    for (int i = 0; i < 3; ++i) h = mix(h, solidFromLocal.translation[i]);
    return h;
}

// Operands the spatial grouping can place: those with finite, non-empty bounds. The others
// (half-spaces, empty intersections) are grouped among themselves.
bool placeable(const Box& box) { return box.finite() && !box.empty(); }

}  // namespace

std::uint32_t Solid::addLeaf(const Primitive& primitive, const Affine& solidFromLocal, std::uint32_t materialSlot) {
    if (finalized()) throw std::logic_error("csg::Solid: addLeaf after finalize");
    Node node;
    node.leaf = true;
    node.leafIndex = static_cast<std::uint32_t>(leaves_.size());
    node.bounds = primitiveBounds(primitive, solidFromLocal);
    leaves_.push_back({primitive, solidFromLocal, materialSlot});
    nodes_.push_back(node);
    fingerprints_.push_back(leafFingerprint(primitive, solidFromLocal));
    return static_cast<std::uint32_t>(nodes_.size() - 1);
}

std::uint32_t Solid::addOperation(Operation op, std::uint32_t left, std::uint32_t right) {
    if (finalized()) throw std::logic_error("csg::Solid: addOperation after finalize");
    if (left >= nodes_.size() || right >= nodes_.size() || left == right)
        throw std::invalid_argument("csg::Solid: operands must be two different existing nodes");
    Node node;
    node.leaf = false;
    node.op = op;
    node.left = left;
    node.right = right;
    // Bounds for grouping further operations; finalize() tightens them with half-spaces.
    const Box& a = nodes_[left].bounds;
    const Box& b = nodes_[right].bounds;
    switch (op) {
        case Operation::Union:
            node.bounds = a;
            node.bounds.extend(b);
            break;
        case Operation::Intersection: node.bounds = a.overlap(b); break;
        case Operation::Difference: node.bounds = a; break;
    }
    nodes_.push_back(node);
    fingerprints_.push_back(mix(mix(mix(0, std::uint64_t(op) + 1000), fingerprints_[left]), fingerprints_[right]));
    return static_cast<std::uint32_t>(nodes_.size() - 1);
}

std::uint32_t Solid::addOperation(Operation op, std::span<const std::uint32_t> operands) {
    if (operands.empty()) throw std::invalid_argument("csg::Solid: an operation needs at least one operand");
    for (const std::uint32_t operand : operands)
        if (operand >= nodes_.size()) throw std::invalid_argument("csg::Solid: no such operand node");
    if (op == Operation::Difference) {
        if (operands.size() < 2) throw std::invalid_argument("csg::Solid: a difference needs at least one cutter");
        return addOperation(Operation::Difference, operands[0], addOperation(Operation::Union, operands.subspan(1)));
    }
    std::vector<std::uint32_t> placed, unplaced;
    for (const std::uint32_t operand : operands) (placeable(nodes_[operand].bounds) ? placed : unplaced).push_back(operand);
    if (unplaced.empty()) return groupByBounds(op, placed);
    if (placed.empty()) return groupByBounds(op, unplaced);
    return addOperation(op, groupByBounds(op, placed), groupByBounds(op, unplaced));
}

std::uint32_t Solid::groupByBounds(Operation op, std::span<std::uint32_t> operands) {
    if (operands.size() == 1) return operands[0];
    auto centre = [&](std::uint32_t n) {
        const Box& b = nodes_[n].bounds;
        return placeable(b) ? 0.5 * (b.lower + b.upper) : glm::dvec3(0.0);
    };
    Box centres;
    for (const std::uint32_t operand : operands) centres.extend(centre(operand));
    const glm::dvec3 extent = centres.extent();
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    // A total order on the operands' content: by centre along the axis, then by the rest of
    // their bounds, then by fingerprint. Operands equal in all of these are the same solid, so
    // which of them goes left cannot change a result.
    auto before = [&](std::uint32_t a, std::uint32_t b) {
        const Box& ba = nodes_[a].bounds;
        const Box& bb = nodes_[b].bounds;
        const double ca = centre(a)[axis], cb = centre(b)[axis];
        if (ca != cb) return ca < cb;
        for (int i = 0; i < 3; ++i) {
            if (ba.lower[i] != bb.lower[i]) return ba.lower[i] < bb.lower[i];
            if (ba.upper[i] != bb.upper[i]) return ba.upper[i] < bb.upper[i];
        }
        return fingerprints_[a] < fingerprints_[b];
    };
    const std::size_t half = operands.size() / 2;
    std::nth_element(operands.begin(), operands.begin() + std::ptrdiff_t(half), operands.end(), before);
    const std::uint32_t left = groupByBounds(op, operands.first(half));
    const std::uint32_t right = groupByBounds(op, operands.subspan(half));
    return addOperation(op, left, right);
}

std::size_t Solid::computeDepth() const {
    // Operands always have smaller indices than their operation, so one ascending pass works.
    std::vector<std::size_t> depth(nodes_.size(), 1);
    for (std::size_t i = 0; i < nodes_.size(); ++i)
        if (!nodes_[i].leaf) depth[i] = 1 + std::max(depth[nodes_[i].left], depth[nodes_[i].right]);
    return depth[root_];
}

void Solid::finalize(std::uint32_t root) {
    if (finalized()) throw std::logic_error("csg::Solid: finalize twice");
    if (root >= nodes_.size()) throw std::invalid_argument("csg::Solid: no such root node");
    root_ = root;

    // Each node must have one parent: the culling boxes are per node.
    std::vector<int> parents(nodes_.size(), 0);
    for (const Node& node : nodes_)
        if (!node.leaf) ++parents[node.left], ++parents[node.right];
    for (std::size_t i = 0; i < nodes_.size(); ++i)
        if (parents[i] > 1) throw std::invalid_argument("csg::Solid: a node is an operand of two operations");

    localFromSolid_.clear();
    normalMatrix_.clear();
    distanceScale_.clear();
    for (const Leaf& leaf : leaves_) {
        const Affine inverse = leaf.solidFromLocal.inverse();
        localFromSolid_.push_back(inverse);
        normalMatrix_.push_back(glm::transpose(inverse.linear));
        glm::dvec3 eigen;
        glm::dmat3 vectors;
        symmetricEigen(glm::transpose(leaf.solidFromLocal.linear) * leaf.solidFromLocal.linear, eigen, vectors);
        distanceScale_.push_back(std::sqrt(std::max(eigen.x, 0.0)));
    }

    // Bounds, bottom-up (operands have smaller indices). Half-spaces tighten them: a node lies
    // inside every half-space in `within` (its half-space leaves, through intersections and
    // as complements of the half-spaces a difference's cutter contains), and contains every
    // half-space in `contains` (through unions).
    struct Plane {
        glm::dvec3 n;
        double c;  // the half-space n . x <= c
    };
    std::vector<std::vector<Plane>> within(nodes_.size()), contains(nodes_.size());
    std::vector<std::size_t> capacity(nodes_.size(), 0);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        Node& node = nodes_[i];
        if (node.leaf) {
            const Leaf& leaf = leaves_[node.leafIndex];
            node.bounds = primitiveBounds(leaf.primitive, leaf.solidFromLocal);
            capacity[i] = leaf.primitive.kind == PrimitiveKind::Torus ? 2 : 1;
            if (leaf.primitive.kind == PrimitiveKind::HalfSpace) {
                const Affine& inv = localFromSolid_[node.leafIndex];
                const Plane plane{{inv.linear[0][1], inv.linear[1][1], inv.linear[2][1]}, -inv.translation.y};
                within[i] = contains[i] = {plane};
            }
            continue;
        }
        const Node& a = nodes_[node.left];
        const Node& b = nodes_[node.right];
        capacity[i] = capacity[node.left] + capacity[node.right];
        auto append = [](std::vector<Plane>& to, const std::vector<Plane>& from) { to.insert(to.end(), from.begin(), from.end()); };
        std::vector<Plane> clip;
        switch (node.op) {
            case Operation::Union:
                node.bounds = a.bounds;
                node.bounds.extend(b.bounds);
                append(contains[i], contains[node.left]);
                append(contains[i], contains[node.right]);
                break;
            case Operation::Intersection:
                node.bounds = a.bounds.overlap(b.bounds);
                append(within[i], within[node.left]);
                append(within[i], within[node.right]);
                clip = within[i];
                break;
            case Operation::Difference:
                node.bounds = a.bounds;
                within[i] = within[node.left];
                for (const Plane& plane : contains[node.right]) {
                    within[i].push_back({-plane.n, -plane.c});
                    clip.push_back(within[i].back());
                }
                break;
        }
        for (const Plane& plane : clip) node.bounds = clipBoxByPlane(node.bounds, plane.n, plane.c);
    }
    bounds_ = nodes_[root_].bounds;
    if (!bounds_.empty() && !bounds_.finite())
        throw std::invalid_argument(
            "the solid is unbounded: a half-space must be intersected with or subtracted from a bounded solid");

    // Culling boxes, top-down: where a node can still change the root's result. An
    // intersection's operand matters only inside the other operand; a difference's cutter only
    // inside the solid it cuts.
    std::vector<Box> region(nodes_.size());
    region[root_] = nodes_[root_].bounds;
    for (std::size_t i = nodes_.size(); i-- > 0;) {
        Node& node = nodes_[i];
        node.cullBox = node.bounds.overlap(region[i]);
        if (node.leaf) continue;
        const Box& within = node.cullBox;
        switch (node.op) {
            case Operation::Union:
                region[node.left] = region[node.right] = within;
                break;
            case Operation::Intersection:
                region[node.left] = within.overlap(nodes_[node.right].bounds);
                region[node.right] = within.overlap(nodes_[node.left].bounds);
                break;
            case Operation::Difference:
                region[node.left] = within;
                region[node.right] = within.overlap(nodes_[node.left].bounds);
                break;
        }
    }

    leafSpanCapacity_ = capacity[root_];
    depth_ = computeDepth();
    const double diagonal = bounds_.diagonal();
    sliverLength_ = 1e-9 * diagonal;
    selfHitDistance_ = 1e-6 * diagonal;
    emit(root_);
    buildRootUnion();
}

void Solid::buildRootUnion() {
    unions_.clear();
    rootUnionFrontier_ = 0;
    auto isUnion = [&](std::uint32_t node) { return !nodes_[node].leaf && nodes_[node].op == Operation::Union; };
    if (!isUnion(root_)) return;
    // Breadth first from the root; a union operand's item is the index its own entry gets.
    std::vector<std::uint32_t> pending{root_};
    for (std::size_t next = 0; next < pending.size(); ++next) {
        const Node& node = nodes_[pending[next]];
        UnionNode entry;
        const std::uint32_t operands[2] = {node.left, node.right};
        for (int k = 0; k < 2; ++k) {
            const std::uint32_t operand = operands[k];
            const Box& box = nodes_[operand].cullBox;
            for (int axis = 0; axis < 3; ++axis) {
                entry.bounds[0][axis][k] = box.empty() ? kInf : box.lower[axis];
                entry.bounds[1][axis][k] = box.empty() ? -kInf : box.upper[axis];
            }
            entry.order[k] = programBegin_[operand];
            if (isUnion(operand)) {
                entry.item[k] = Workspace::kUnionItem | static_cast<std::uint32_t>(pending.size());
                pending.push_back(operand);
            } else {
                entry.item[k] = operand;
            }
        }
        unions_.push_back(entry);
    }
    // The frontier holds at most the root and two operands per union node.
    rootUnionFrontier_ = 1 + 2 * unions_.size();
}

void Solid::emit(std::uint32_t root) {
    // An explicit stack: a chain of 100,000 nested operations must not exhaust the C++ stack.
    struct Frame {
        std::uint32_t node;
        int stage;  // 0: before the left operand, 1: before the right one, 2: done
        std::size_t begin, middle;
    };
    std::vector<Frame> stack{{root, 0, 0, 0}};
    auto step = [&](Instruction instruction, std::uint32_t index) {
        const Node& node = nodes_[index];
        Step result{instruction, node.op, node.cullBox.empty(), index, 0, node.leafIndex, {}};
        for (int axis = 0; axis < 3; ++axis) {
            result.box[axis] = node.cullBox.lower[axis];
            result.box[3 + axis] = node.cullBox.upper[axis];
        }
        return result;
    };
    program_.clear();
    programBegin_.assign(nodes_.size(), 0);
    programEnd_.assign(nodes_.size(), 0);
    while (!stack.empty()) {
        Frame& frame = stack.back();
        const Node& node = nodes_[frame.node];
        if (node.leaf) {
            programBegin_[frame.node] = static_cast<std::uint32_t>(program_.size());
            program_.push_back(step(Instruction::Leaf, frame.node));
            programEnd_[frame.node] = static_cast<std::uint32_t>(program_.size());
            stack.pop_back();
            continue;
        }
        if (frame.stage == 0) {
            frame.begin = program_.size();
            programBegin_[frame.node] = static_cast<std::uint32_t>(frame.begin);
            program_.push_back(step(Instruction::Begin, frame.node));
            frame.stage = 1;
            stack.push_back({node.left, 0, 0, 0});
        } else if (frame.stage == 1) {
            frame.middle = program_.size();
            program_.push_back(step(Instruction::Middle, frame.node));
            frame.stage = 2;
            stack.push_back({node.right, 0, 0, 0});
        } else {
            program_.push_back(step(Instruction::End, frame.node));
            const auto after = static_cast<std::uint32_t>(program_.size());
            program_[frame.begin].jump = after;
            program_[frame.middle].jump = after;
            programEnd_[frame.node] = after;
            stack.pop_back();
        }
    }
}

void Workspace::grow(const Solid& solid) {
    // The pending lists on the stack belong to disjoint subtrees (at most maxSpans() in all),
    // and a combination writes at most as many again behind them.
    const std::size_t spans = 2 * solid.maxSpans() + 4;
    if (spans_.size() < spans) spans_.resize(spans);
    if (listStarts_.size() < solid.depth() + 2) listStarts_.resize(solid.depth() + 2);
    frontier_.reserve(solid.rootUnionFrontier_);
}

// ---- ray queries -------------------------------------------------------------------------

namespace {

bool insideAfter(Operation op, bool a, bool b) {
    switch (op) {
        case Operation::Union: return a || b;
        case Operation::Intersection: return a && b;
        case Operation::Difference: return a && !b;
    }
    return false;
}

// Merges two sorted span lists by sweeping their boundaries in order. A boundary of the result
// is the operand boundary at which the combined state changes; in a difference the cutter's
// boundaries face the other way. Spans shorter than eps are dropped and spans that meet within
// eps are joined, so coincident faces leave neither slivers nor seams.
std::size_t combine(Operation op, const Span* a, std::size_t na, const Span* b, std::size_t nb, Span* out, double eps) {
    std::size_t i = 0, j = 0, n = 0;
    bool inA = false, inB = false, inside = false;
    auto at = [](const Span* list, std::size_t k) -> const Boundary& { return k % 2 ? list[k / 2].exit : list[k / 2].enter; };
    while (i < 2 * na || j < 2 * nb) {
        const bool fromA = j >= 2 * nb || (i < 2 * na && at(a, i).t <= at(b, j).t);
        Boundary boundary;
        if (fromA) {
            boundary = at(a, i++);
            inA = !inA;
        } else {
            boundary = at(b, j++);
            inB = !inB;
            if (op == Operation::Difference) boundary.flipped = !boundary.flipped;
        }
        const bool now = insideAfter(op, inA, inB);
        if (now == inside) continue;
        inside = now;
        if (now) {
            if (n > 0 && boundary.t - out[n - 1].exit.t <= eps) --n;  // reopen the span just closed
            else out[n].enter = boundary;
        } else {
            out[n].exit = boundary;
            if (boundary.t - out[n].enter.t > eps) ++n;
        }
    }
    return n;
}

// Signed distance to a box (negative inside): a lower bound of the signed distance to any
// solid inside it. -infinity for an infinite box, +infinity for the empty one.
double signedBoxDistance(const Box& box, const glm::dvec3& p) {
    const glm::dvec3 q = glm::max(box.lower - p, p - box.upper);
    const double outside = glm::length(glm::max(q, glm::dvec3(0.0)));
    return outside + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

// The first surface crossing in a span list strictly between near and tMax, or null.
const Boundary* firstSurfaceCrossing(std::span<const Span> spans, double near, double tMax) {
    for (const Span& span : spans)
        for (const Boundary* b : {&span.enter, &span.exit})
            if (b->isSurface() && b->t > near && b->t < tMax) return b;
    return nullptr;
}

}  // namespace

std::span<const Span> Solid::spans(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax,
                                   Workspace& workspace) const {
    workspace.reserve(*this);
    const std::uint32_t end = run(0, program_.size(), query(o, d, tMin, tMax), workspace, 0);
    return {workspace.spans_.data(), end};
}

Solid::Query Solid::query(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax) const {
    Query q;
    q.o = o;
    q.d = d;
    q.invD = 1.0 / d;
    q.tMin = tMin;
    q.tMax = tMax;
    q.eps = sliverLength_ / glm::length(d);
    // As in Box::clipRay: each slab entered at the near side, chosen by the direction's sign.
    for (int axis = 0; axis < 3; ++axis) {
        const bool negative = std::signbit(q.invD[axis]);
        q.nearSlab[axis] = negative ? 3 + axis : axis;
        q.farSlab[axis] = negative ? axis : 3 + axis;
    }
    return q;
}

std::uint32_t Solid::run(std::size_t begin, std::size_t programEnd, const Query& ray, Workspace& workspace,
                         std::uint32_t base) const {
    Span* arena = workspace.spans_.data();
    std::uint32_t* starts = workspace.listStarts_.data();
    std::size_t lists = 0;
    std::uint32_t end = base;
    const glm::dvec3& o = ray.o;
    const glm::dvec3& invD = ray.invD;
    // Box::clipRay's arithmetic on the step's copy of the culling box.
    auto hitsBox = [&](const Step& step) {
        if (step.culled) return false;
        double t0 = ray.tMin, t1 = ray.tMax;
        for (int axis = 0; axis < 3; ++axis) {
            const double near = (step.box[ray.nearSlab[axis]] - o[axis]) * invD[axis];
            const double far = (step.box[ray.farSlab[axis]] - o[axis]) * invD[axis];
            if (near > t0) t0 = near;
            if (far < t1) t1 = far;
        }
        return t0 <= t1;
    };

    std::size_t pc = begin;
    while (pc < programEnd) {
        const Step& step = program_[pc];
        switch (step.instruction) {
            case Instruction::Leaf: {
                starts[lists++] = end;
                ++pc;
                if (!hitsBox(step)) break;
                const Affine& inv = localFromSolid_[step.leaf];
                Span local[2];
                const int count = primitiveSpans(leaves_[step.leaf].primitive, inv.point(o), inv.vector(ray.d), local);
                for (int k = 0; k < count; ++k) {
                    Span s = local[k];
                    if (s.enter.isSurface()) s.enter.primitive = step.leaf;
                    if (s.exit.isSurface()) s.exit.primitive = step.leaf;
                    if (s.enter.t < ray.tMin) s.enter = Boundary{ray.tMin};
                    if (s.exit.t > ray.tMax) s.exit = Boundary{ray.tMax};
                    if (s.enter.t <= s.exit.t) arena[end++] = s;
                }
                break;
            }
            case Instruction::Begin:
                if (hitsBox(step)) {
                    ++pc;
                } else {
                    starts[lists++] = end;  // the whole subtree is empty along this ray
                    pc = step.jump;
                }
                break;
            case Instruction::Middle:
                // An empty left operand leaves an intersection or difference empty.
                pc = (step.op != Operation::Union && end == starts[lists - 1]) ? step.jump : pc + 1;
                break;
            case Instruction::End: {
                const std::uint32_t a = starts[lists - 2], b = starts[lists - 1];
                const std::size_t n = combine(step.op, arena + a, b - a, arena + b, end - b, arena + end, ray.eps);
                std::copy(arena + end, arena + end + n, arena + a);
                end = a + static_cast<std::uint32_t>(n);
                --lists;
                ++pc;
                break;
            }
        }
    }
    return end;
}

SurfaceHit Solid::surfaceAt(const Boundary& boundary, const glm::dvec3& o, const glm::dvec3& d) const {
    SurfaceHit hit;
    hit.t = boundary.t;
    const std::uint32_t index = boundary.isSurface() ? boundary.primitive : 0;
    const Leaf& leaf = leaves_[index];
    const glm::dvec3 local = localFromSolid_[index].point(o + boundary.t * d);
    glm::dvec3 n = normalMatrix_[index] * primitiveNormal(leaf.primitive, boundary.face, local);
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
    hit.normal = boundary.flipped ? -n : n;
    hit.uv = primitiveUv(leaf.primitive, boundary.face, local);
    hit.primitive = index;
    hit.materialSlot = leaf.materialSlot;
    return hit;
}

bool Solid::firstHit(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax, Workspace& workspace,
                     SurfaceHit& hit) const {
    Boundary crossing;
    if (!firstCrossing(o, d, tMin, tMax, workspace, crossing)) return false;
    hit = surfaceAt(crossing, o, d);
    return true;
}

bool Solid::firstCrossing(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax, Workspace& workspace,
                          Boundary& crossing) const {
    const double lengthD = glm::length(d);
    if (!(lengthD > 0.0) || !std::isfinite(lengthD)) return false;
    const double near = std::max(tMin, selfHitDistance_ / lengthD);
    if (!unions_.empty()) return firstCrossingOfRootUnion(o, d, tMin, tMax, near, workspace, crossing);
    const Boundary* first = firstSurfaceCrossing(spans(o, d, tMin, tMax, workspace), near, tMax);
    if (first) crossing = *first;
    return first != nullptr;
}

bool Solid::firstCrossingOfRootUnion(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax, double near,
                                     Workspace& workspace, Boundary& crossing) const {
    // The union's operands (its "parts": the first nodes below it that are not unions) are
    // evaluated in the order the ray enters their culling boxes and merged into one span list.
    // A part the ray enters later than the merged list's first crossing (by more than the
    // sliver length, within which spans are joined) cannot change what lies before it, so
    // that crossing is the solid's. A crossing of one part inside another is no crossing of
    // the merged list, so overlapping parts show only the outer surface.
    workspace.reserve(*this);
    Span* arena = workspace.spans_.data();
    std::vector<Workspace::Frontier>& frontier = workspace.frontier_;
    frontier.clear();
    const Query ray = query(o, d, tMin, tMax);
    const glm::dvec3& invD = ray.invD;
    const double eps = ray.eps;
    auto nearestFirst = [](const Workspace::Frontier& a, const Workspace::Frontier& b) {
        return a.t > b.t || (a.t == b.t && a.order > b.order);
    };
    auto push = [&](const Workspace::Frontier& entry) {
        frontier.push_back(entry);
        std::push_heap(frontier.begin(), frontier.end(), nearestFirst);
    };
    Workspace::Frontier next;
    {
        double t0 = tMin, t1 = tMax;
        const Box& box = nodes_[root_].cullBox;
        if (box.empty() || !box.clipRay(o, invD, t0, t1)) return false;
        next = {t0, programBegin_[root_], Workspace::kUnionItem};
    }
    // The near and far side of each slab, by the direction's sign.
    int nearSide[3];
    Pair origin[3], inverse[3];
    for (int axis = 0; axis < 3; ++axis) {
        nearSide[axis] = std::signbit(invD[axis]) ? 1 : 0;
        origin[axis] = Pair{o[axis], o[axis]};
        inverse[axis] = Pair{invD[axis], invD[axis]};
    }
    std::uint32_t merged = 0;  // the union of the parts evaluated so far: arena[0, merged)
    const Boundary* first = nullptr;
    for (;;) {
        if (first && next.t > first->t + 2.0 * eps) break;
        if (next.item & Workspace::kUnionItem) {
            // Both operands' boxes at once, with clipRay's arithmetic (the same entry distances).
            const UnionNode& u = unions_[next.item & ~Workspace::kUnionItem];
            Pair t0 = {tMin, tMin}, t1 = {tMax, tMax};
            for (int axis = 0; axis < 3; ++axis) {
                const Pair tNear = (u.bounds[nearSide[axis]][axis] - origin[axis]) * inverse[axis];
                const Pair tFar = (u.bounds[1 - nearSide[axis]][axis] - origin[axis]) * inverse[axis];
                t0 = tNear > t0 ? tNear : t0;
                t1 = tFar < t1 ? tFar : t1;
            }
            const bool hit0 = t0[0] <= t1[0], hit1 = t0[1] <= t1[1];
            if (hit0 || hit1) {
                // Operand k is the nearer one (by the frontier's order); the other waits in the
                // frontier. The nearer goes on unless the frontier holds a nearer node: it would
                // be the next one taken from the frontier anyway.
                int k = hit0 ? 0 : 1;
                if (hit0 && hit1) {
                    k = t0[1] < t0[0] || (t0[1] == t0[0] && u.order[1] < u.order[0]) ? 1 : 0;
                    push({t0[1 - k], u.order[1 - k], u.item[1 - k]});
                }
                const Workspace::Frontier nearer{t0[k], u.order[k], u.item[k]};
                if (frontier.empty() || nearestFirst(frontier.front(), nearer)) {
                    next = nearer;
                    continue;
                }
                push(nearer);
            }
        } else {
            // The part's list goes behind the merged one, their union behind both. An
            // operation's Begin would only test the box just entered again, so its steps start
            // after it.
            const std::uint32_t skipBegin = nodes_[next.item].leaf ? 0 : 1;
            const std::uint32_t part =
                run(next.order + skipBegin, programEnd_[next.item], ray, workspace, merged);
            const std::size_t n =
                combine(Operation::Union, arena, merged, arena + merged, part - merged, arena + part, eps);
            std::copy(arena + part, arena + part + n, arena);
            merged = static_cast<std::uint32_t>(n);
            first = firstSurfaceCrossing({arena, merged}, near, tMax);
        }
        if (frontier.empty()) break;
        std::pop_heap(frontier.begin(), frontier.end(), nearestFirst);
        next = frontier.back();
        frontier.pop_back();
    }
    if (first) crossing = *first;
    return first != nullptr;
}

// ---- point queries -----------------------------------------------------------------------

bool Solid::contains(const glm::dvec3& p) const {
    thread_local std::vector<char> stack;
    if (stack.size() < depth_ + 2) stack.resize(depth_ + 2);
    std::size_t top = 0;
    std::size_t pc = 0;
    auto inBox = [&](const Box& box) {
        return p.x >= box.lower.x && p.y >= box.lower.y && p.z >= box.lower.z && p.x <= box.upper.x &&
               p.y <= box.upper.y && p.z <= box.upper.z;
    };
    while (pc < program_.size()) {
        const Step& step = program_[pc];
        const Node& node = nodes_[step.node];
        switch (step.instruction) {
            case Instruction::Leaf:
                stack[top++] = inBox(node.cullBox) &&
                               primitiveContains(leaves_[node.leafIndex].primitive, localFromSolid_[node.leafIndex].point(p));
                ++pc;
                break;
            case Instruction::Begin:
                if (inBox(node.cullBox)) {
                    ++pc;
                } else {
                    stack[top++] = false;
                    pc = step.jump;
                }
                break;
            case Instruction::Middle: {
                // The left operand alone decides: false for an intersection or difference,
                // true for a union.
                const bool left = stack[top - 1];
                pc = (node.op == Operation::Union) == left ? step.jump : pc + 1;
                break;
            }
            case Instruction::End: {
                const bool b = stack[--top], a = stack[top - 1];
                stack[top - 1] = insideAfter(node.op, a, b);
                ++pc;
                break;
            }
        }
    }
    return top == 1 && stack[0];
}

double Solid::distanceBound(const glm::dvec3& p) const {
    // Depth first with an explicit stack (a 1000-deep chain must not exhaust the C++ stack).
    // Each node's value is raised to the signed distance to its bounds, itself a lower bound of
    // the distance to anything inside them, so an operand's value is known to be at least the
    // distance to its box before it is evaluated: a union's second operand (the farther one)
    // cannot lower the minimum when its box is farther than the first operand's value, and a
    // cutter cannot raise max(a, -b) when its box is farther than -a. Such operands are
    // skipped without changing the result.
    struct Frame {
        std::uint32_t node;
        double box;          // the signed distance to the node's bounds
        std::uint8_t stage;  // 0: before the first operand, 1: after it, 2: after the second
        std::uint32_t second;
        double secondBox;
        double first;  // the first operand's value
    };
    thread_local std::vector<Frame> stack;
    if (stack.size() < depth_ + 1) stack.resize(depth_ + 1);
    auto boxDistance = [&](std::uint32_t node) { return signedBoxDistance(nodes_[node].bounds, p); };
    std::size_t top = 0;
    stack[top++] = {root_, boxDistance(root_), 0, 0, 0.0, 0.0};
    double value = 0.0;  // of the node finished last
    while (top > 0) {
        Frame& frame = stack[top - 1];
        const Node& node = nodes_[frame.node];
        if (node.leaf) {
            const std::uint32_t leaf = node.leafIndex;
            value = distanceScale_[leaf] * primitiveDistanceBound(leaves_[leaf].primitive, localFromSolid_[leaf].point(p));
            value = std::max(value, frame.box);
            --top;
            continue;
        }
        if (frame.stage == 0) {
            std::uint32_t first = node.left, second = node.right;
            double firstBox = boxDistance(first), secondBox = boxDistance(second);
            if (node.op == Operation::Union && secondBox < firstBox) std::swap(first, second), std::swap(firstBox, secondBox);
            frame.second = second;
            frame.secondBox = secondBox;
            frame.stage = 1;
            stack[top++] = {first, firstBox, 0, 0, 0.0, 0.0};
            continue;
        }
        if (frame.stage == 1) {
            frame.first = value;
            const bool decided = (node.op == Operation::Union && frame.secondBox >= value) ||
                                 (node.op == Operation::Difference && frame.secondBox >= -value);
            if (!decided) {
                frame.stage = 2;
                stack[top++] = {frame.second, frame.secondBox, 0, 0, 0.0, 0.0};
                continue;
            }
        } else {
            switch (node.op) {
                case Operation::Union: value = std::min(frame.first, value); break;
                case Operation::Intersection: value = std::max(frame.first, value); break;
                case Operation::Difference: value = std::max(frame.first, -value); break;
            }
        }
        value = std::max(value, frame.box);
        --top;
    }
    return value;
}

Classification Solid::classify(const glm::dvec3& p, double tolerance) const {
    const double g = distanceBound(p);
    if (g < -tolerance) return Classification::Inside;
    if (g > tolerance) return Classification::Outside;
    return Classification::Boundary;
}

// ---- linear algebra ----------------------------------------------------------------------

void symmetricEigen(const glm::dmat3& input, glm::dvec3& values, glm::dmat3& vectors) {
    // Cyclic Jacobi rotations; glm is column-major, a[c][r].
    glm::dmat3 a = input;
    vectors = glm::dmat3(1.0);
    for (int sweep = 0; sweep < 50; ++sweep) {
        const double off = a[1][0] * a[1][0] + a[2][0] * a[2][0] + a[2][1] * a[2][1];
        if (off <= 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) || off == 0.0) break;
        for (int p = 0; p < 2; ++p) {
            for (int q = p + 1; q < 3; ++q) {
                if (a[q][p] == 0.0) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[q][p]);
                const double t = std::copysign(1.0, theta) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                glm::dmat3 rotation(1.0);
                rotation[p][p] = c;
                rotation[q][q] = c;
                rotation[q][p] = s;
                rotation[p][q] = -s;
                a = glm::transpose(rotation) * a * rotation;
                vectors = vectors * rotation;
            }
        }
    }
    values = {a[0][0], a[1][1], a[2][2]};
    // Ascending order, vectors alongside.
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2 - i; ++j)
            if (values[j] > values[j + 1]) {
                std::swap(values[j], values[j + 1]);
                std::swap(vectors[j], vectors[j + 1]);
            }
}

}  // namespace csg

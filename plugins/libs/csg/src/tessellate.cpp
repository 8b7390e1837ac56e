#include <csg/tessellate.h>

#include "full_turn.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace csg {

namespace {

constexpr int kMaxSteps = 2048;  // per parameter direction of one patch

// One parametric patch of a primitive's surface: (u, v) in [0, 1]^2 -> a local point on `face`.
struct Patch {
    int face = 0;
    int nu = 1, nv = 1;
    // Kind of map; see point().
    enum class Map { SpherePatch, BoxFace, ConeSide, ConeCap, TorusPatch, Plane } map = Map::BoxFace;
    double a = 0.0, b = 0.0;        // Plane: x range start / z range start
    double sizeA = 0.0, sizeB = 0.0;  // Plane: x and z extents
};

glm::dvec3 patchPoint(const Primitive& p, const Patch& patch, double u, double v) {
    switch (patch.map) {
        case Patch::Map::SpherePatch: {
            const double theta = std::numbers::pi * v, phi = kTwoPi * u;
            return p.radius * glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
        }
        case Patch::Map::BoxFace: {
            const int axis = patch.face / 2, ia = (axis + 1) % 3, ib = (axis + 2) % 3;
            glm::dvec3 x;
            x[axis] = (patch.face % 2) ? p.halfSize[axis] : -p.halfSize[axis];
            x[ia] = (2.0 * u - 1.0) * p.halfSize[ia];
            x[ib] = (2.0 * v - 1.0) * p.halfSize[ib];
            return x;
        }
        case Patch::Map::ConeSide: {
            const double y = (2.0 * v - 1.0) * p.halfHeight;
            const double rho = p.radius + (p.topRadius - p.radius) * v;
            const double phi = kTwoPi * u;
            return {rho * std::cos(phi), y, -rho * std::sin(phi)};
        }
        case Patch::Map::ConeCap: {
            const double radius = (patch.face == 1 ? p.radius : p.topRadius) * v;
            const double phi = kTwoPi * u;
            return {radius * std::cos(phi), patch.face == 1 ? -p.halfHeight : p.halfHeight, -radius * std::sin(phi)};
        }
        case Patch::Map::TorusPatch: {
            const double phi = kTwoPi * u, theta = kTwoPi * v;
            const double rho = p.majorRadius + p.minorRadius * std::cos(theta);
            return {rho * std::cos(phi), p.minorRadius * std::sin(theta), -rho * std::sin(phi)};
        }
        case Patch::Map::Plane: return {patch.a + u * patch.sizeA, 0.0, patch.b + v * patch.sizeB};
    }
    return {};
}

// Steps to divide an arc of `angle` radians on a circle of radius `radius` (solid units) so that
// chords deviate at most `tolerance` (with the sphere plugin's margin for cell diagonals).
int arcSteps(double angle, double radius, double tolerance) {
    if (radius <= 0.0) return 1;
    const double relative = std::min(1.0, tolerance / radius);
    const double step = 1.35 * std::acos(1.0 - relative);
    return std::clamp(static_cast<int>(std::ceil(angle / step)), 3, kMaxSteps);
}

int lengthSteps(double length, double spacing) {
    if (spacing <= 0.0) return 1;
    return std::clamp(static_cast<int>(std::ceil(length / spacing)), 1, kMaxSteps);
}

// Largest singular value of a 3x3 matrix.
double maxStretch(const glm::dmat3& m) {
    glm::dvec3 values;
    glm::dmat3 vectors;
    symmetricEigen(glm::transpose(m) * m, values, vectors);
    return std::sqrt(std::max(values.z, 0.0));
}

// The patches of one leaf at a tolerance; `trimSpacing` > 0 bounds the grid spacing so that
// trimming curves are followed (0: the leaf meets no other leaf).
std::vector<Patch> patchesFor(const Solid& solid, const Solid::Leaf& leaf, double tolerance, double trimSpacing) {
    const Primitive& p = leaf.primitive;
    const double stretch = maxStretch(leaf.solidFromLocal.linear);
    auto steps = [&](double angle, double radius, double length) {
        int n = radius > 0.0 ? arcSteps(angle, radius * stretch, tolerance) : 1;
        if (trimSpacing > 0.0) n = std::max(n, lengthSteps(length * stretch, trimSpacing));
        return std::min(n, kMaxSteps);
    };
    std::vector<Patch> patches;
    switch (p.kind) {
        case PrimitiveKind::Sphere: {
            Patch patch;
            patch.map = Patch::Map::SpherePatch;
            patch.nu = steps(kTwoPi, p.radius, kTwoPi * p.radius);
            patch.nv = std::max(2, steps(std::numbers::pi, p.radius, std::numbers::pi * p.radius));
            patches.push_back(patch);
            break;
        }
        case PrimitiveKind::Box:
            for (int face = 0; face < 6; ++face) {
                const int axis = face / 2;
                Patch patch;
                patch.map = Patch::Map::BoxFace;
                patch.face = face;
                patch.nu = steps(0.0, 0.0, 2.0 * p.halfSize[(axis + 1) % 3]);
                patch.nv = steps(0.0, 0.0, 2.0 * p.halfSize[(axis + 2) % 3]);
                patches.push_back(patch);
            }
            break;
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone: {
            const double big = std::max(p.radius, p.topRadius);
            Patch side;
            side.map = Patch::Map::ConeSide;
            side.face = 0;
            side.nu = steps(kTwoPi, big, kTwoPi * big);
            const double slant = std::hypot(2.0 * p.halfHeight, p.topRadius - p.radius);
            side.nv = steps(0.0, 0.0, slant);
            patches.push_back(side);
            for (int face = 1; face <= 2; ++face) {
                const double radius = face == 1 ? p.radius : p.topRadius;
                if (radius <= 0.0) continue;
                Patch cap;
                cap.map = Patch::Map::ConeCap;
                cap.face = face;
                cap.nu = side.nu;
                cap.nv = steps(0.0, 0.0, radius);
                patches.push_back(cap);
            }
            break;
        }
        case PrimitiveKind::Torus: {
            Patch patch;
            patch.map = Patch::Map::TorusPatch;
            const double outer = p.majorRadius + p.minorRadius;
            patch.nu = steps(kTwoPi, outer, kTwoPi * outer);
            patch.nv = steps(kTwoPi, p.minorRadius, kTwoPi * p.minorRadius);
            patches.push_back(patch);
            break;
        }
        case PrimitiveKind::HalfSpace: {
            // The plane within the solid's bounds, seen in the plane's own frame.
            const Affine local = leaf.solidFromLocal.inverse();
            const Box& b = solid.bounds();
            Box extent;
            for (int corner = 0; corner < 8; ++corner) {
                const glm::dvec3 c((corner & 1) ? b.upper.x : b.lower.x, (corner & 2) ? b.upper.y : b.lower.y,
                                   (corner & 4) ? b.upper.z : b.lower.z);
                extent.extend(local.point(c));
            }
            Patch patch;
            patch.map = Patch::Map::Plane;
            const double pad = 1e-3 * b.diagonal();
            patch.a = extent.lower.x - pad;
            patch.b = extent.lower.z - pad;
            patch.sizeA = extent.upper.x - extent.lower.x + 2.0 * pad;
            patch.sizeB = extent.upper.z - extent.lower.z + 2.0 * pad;
            const double spacing = trimSpacing > 0.0 ? trimSpacing : std::max(patch.sizeA, patch.sizeB);
            patch.nu = lengthSteps(patch.sizeA, spacing);
            patch.nv = lengthSteps(patch.sizeB, spacing);
            patches.push_back(patch);
            break;
        }
    }
    return patches;
}

// The smallest radius of curvature (or half-extent) of a leaf in solid units: what trimming
// curves on or by it can bend with.
double featureSize(const Solid::Leaf& leaf) {
    const Primitive& p = leaf.primitive;
    glm::dvec3 values;
    glm::dmat3 vectors;
    symmetricEigen(glm::transpose(leaf.solidFromLocal.linear) * leaf.solidFromLocal.linear, values, vectors);
    const double shrink = std::sqrt(std::max(values.x, 0.0));
    double size = kInf;
    switch (p.kind) {
        case PrimitiveKind::Sphere: size = p.radius; break;
        case PrimitiveKind::Box: size = std::min({p.halfSize.x, p.halfSize.y, p.halfSize.z}); break;
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone: size = std::min(std::max(p.radius, p.topRadius), p.halfHeight); break;
        case PrimitiveKind::Torus: size = p.minorRadius; break;
        case PrimitiveKind::HalfSpace: break;
    }
    return size * shrink;
}

class Builder {
public:
    Builder(const Solid& solid, engine::TriangleMesh& mesh) : solid_(solid), mesh_(mesh) {
        delta_ = 1e-7 * solid.bounds().diagonal();
    }

    void leaf(std::uint32_t index, const Patch& patch) {
        leafIndex_ = index;
        leaf_ = &solid_.primitives()[index];
        patch_ = &patch;
        const Affine& m = leaf_->solidFromLocal;
        normalMatrix_ = glm::transpose(glm::inverse(m.linear));
        const int nu = patch.nu, nv = patch.nv;
        std::vector<int> labels(std::size_t(nu + 1) * (nv + 1));
        for (int j = 0; j <= nv; ++j)
            for (int i = 0; i <= nu; ++i) labels[std::size_t(j) * (nu + 1) + i] = label({double(i) / nu, double(j) / nv});
        gridVertex_.assign(labels.size() * 2, -1);
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
                int l[4];
                for (int k = 0; k < 4; ++k) l[k] = labels[std::size_t(corners[k][1]) * (nu + 1) + corners[k][0]];
                if (l[0] == 0 && l[1] == 0 && l[2] == 0 && l[3] == 0) continue;
                triangle(corners[0], corners[1], corners[2], l[0], l[1], l[2]);
                triangle(corners[0], corners[2], corners[3], l[0], l[2], l[3]);
            }
    }

private:
    struct Param {
        double u, v;
    };
    // A polygon corner: a grid vertex (reusable) or a point found by bisection.
    struct Corner {
        Param param;
        int gridI = -1, gridJ = -1;
    };

    glm::dvec3 localPoint(Param q) const { return patchPoint(leaf_->primitive, *patch_, q.u, q.v); }

    glm::dvec3 outwardNormal(const glm::dvec3& local) const {
        glm::dvec3 n = normalMatrix_ * primitiveNormal(leaf_->primitive, patch_->face, local);
        const double length = glm::length(n);
        return length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
    }

    // +1: the solid's boundary with the primitive's orientation; -1: boundary facing the other
    // way (a cutter's surface); 0: not on the boundary.
    int label(Param q) const {
        const glm::dvec3 local = localPoint(q);
        const glm::dvec3 x = leaf_->solidFromLocal.point(local);
        const glm::dvec3 n = outwardNormal(local);
        const bool behind = solid_.contains(x - delta_ * n), ahead = solid_.contains(x + delta_ * n);
        if (behind == ahead) return 0;
        return behind ? 1 : -1;
    }

    std::uint32_t vertex(const Corner& c, int sign) {
        int* cached = nullptr;
        if (c.gridI >= 0) {
            cached = &gridVertex_[2 * (std::size_t(c.gridJ) * (patch_->nu + 1) + c.gridI) + (sign > 0 ? 0 : 1)];
            if (*cached >= 0) return static_cast<std::uint32_t>(*cached);
        }
        const glm::dvec3 local = localPoint(c.param);
        const glm::dvec3 n = double(sign) * outwardNormal(local);
        mesh_.positions.push_back(glm::vec3(leaf_->solidFromLocal.point(local)));
        mesh_.normals.push_back(glm::vec3(n));
        mesh_.uvs.push_back(glm::vec2(primitiveUv(leaf_->primitive, patch_->face, local)));
        const auto index = static_cast<std::uint32_t>(mesh_.positions.size() - 1);
        if (cached) *cached = static_cast<int>(index);
        return index;
    }

    // The point between a (label == sign) and b (label != sign) where the label changes.
    Corner crossing(Param a, Param b, int sign) const {
        for (int iteration = 0; iteration < 18; ++iteration) {
            const Param mid{0.5 * (a.u + b.u), 0.5 * (a.v + b.v)};
            if (label(mid) == sign) a = mid;
            else b = mid;
        }
        return {a, -1, -1};
    }

    void triangle(const int* ca, const int* cb, const int* cc, int la, int lb, int lc) {
        const int nu = patch_->nu, nv = patch_->nv;
        const Corner corners[3] = {{{double(ca[0]) / nu, double(ca[1]) / nv}, ca[0], ca[1]},
                                   {{double(cb[0]) / nu, double(cb[1]) / nv}, cb[0], cb[1]},
                                   {{double(cc[0]) / nu, double(cc[1]) / nv}, cc[0], cc[1]}};
        const int labels[3] = {la, lb, lc};
        for (const int sign : {1, -1}) {
            if (la != sign && lb != sign && lc != sign) continue;
            // Sutherland-Hodgman against "label == sign".
            Corner polygon[6];
            int count = 0;
            for (int k = 0; k < 3; ++k) {
                const int next = (k + 1) % 3;
                const bool in = labels[k] == sign, nextIn = labels[next] == sign;
                if (in) polygon[count++] = corners[k];
                if (in && !nextIn) polygon[count++] = crossing(corners[k].param, corners[next].param, sign);
                if (!in && nextIn) polygon[count++] = crossing(corners[next].param, corners[k].param, sign);
            }
            std::uint32_t indices[6];
            for (int k = 0; k < count; ++k) indices[k] = vertex(polygon[k], sign);
            for (int k = 1; k + 1 < count; ++k) emit(indices[0], indices[k], indices[k + 1]);
        }
    }

    void emit(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        const glm::vec3 pa = mesh_.positions[a], pb = mesh_.positions[b], pc = mesh_.positions[c];
        const glm::vec3 n = glm::cross(pb - pa, pc - pa);
        if (!(glm::dot(n, n) > 0.0f)) return;  // collapsed (a pole, a cone's apex)
        const glm::vec3 expected = mesh_.normals[a] + mesh_.normals[b] + mesh_.normals[c];
        if (glm::dot(n, expected) < 0.0f) std::swap(b, c);
        mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
        mesh_.faceMaterials.push_back(leaf_->materialSlot);
    }

    const Solid& solid_;
    engine::TriangleMesh& mesh_;
    double delta_ = 0.0;
    std::uint32_t leafIndex_ = 0;
    const Solid::Leaf* leaf_ = nullptr;
    const Patch* patch_ = nullptr;
    glm::dmat3 normalMatrix_{1.0};
    std::vector<int> gridVertex_;
};

}  // namespace

engine::TriangleMesh tessellate(const Solid& solid, double tolerance, std::size_t maxTriangles) {
    engine::TriangleMesh mesh;
    if (solid.bounds().empty()) return mesh;
    const double diagonal = solid.bounds().diagonal();
    if (!(tolerance > 0.0)) tolerance = 1e-3 * diagonal;
    tolerance = std::max(tolerance, 1e-7 * diagonal);

    const auto leaves = solid.primitives();
    // Leaves whose bounds meet another leaf's get trimming resolution.
    std::vector<Box> leafBounds;
    for (const auto& leaf : leaves) leafBounds.push_back(primitiveBounds(leaf.primitive, leaf.solidFromLocal));
    // Sweep along x: a leaf is compared only with the leaves that start before it ends, so
    // that many disjoint parts cost n log n, not n^2.
    std::vector<std::size_t> byLowerX(leaves.size());
    for (std::size_t i = 0; i < leaves.size(); ++i) byLowerX[i] = i;
    std::sort(byLowerX.begin(), byLowerX.end(),
              [&](std::size_t a, std::size_t b) { return leafBounds[a].lower.x < leafBounds[b].lower.x; });
    std::vector<bool> meets(leaves.size(), false);
    for (std::size_t k = 0; k < byLowerX.size(); ++k) {
        const Box& a = leafBounds[byLowerX[k]];
        for (std::size_t m = k + 1; m < byLowerX.size() && leafBounds[byLowerX[m]].lower.x <= a.upper.x; ++m)
            if (!a.overlap(leafBounds[byLowerX[m]]).empty()) meets[byLowerX[k]] = meets[byLowerX[m]] = true;
    }
    double smallest = kInf;
    for (std::size_t i = 0; i < leaves.size(); ++i)
        if (meets[i]) smallest = std::min(smallest, featureSize(leaves[i]));
    if (!std::isfinite(smallest)) smallest = diagonal;

    std::vector<std::vector<Patch>> patches(leaves.size());
    for (int attempt = 0; attempt < 30; ++attempt) {
        // Chords of length L across a curve of radius rho deviate by L^2 / (8 rho).
        const double trimSpacing = std::sqrt(8.0 * tolerance * smallest);
        std::size_t estimate = 0;
        for (std::size_t i = 0; i < leaves.size(); ++i) {
            patches[i] = patchesFor(solid, leaves[i], tolerance, meets[i] ? trimSpacing : 0.0);
            for (const Patch& patch : patches[i]) estimate += 2 * std::size_t(patch.nu) * std::size_t(patch.nv);
        }
        if (estimate <= maxTriangles) break;
        tolerance *= 2.0;
    }
    Builder builder(solid, mesh);
    for (std::size_t i = 0; i < leaves.size(); ++i)
        for (const Patch& patch : patches[i]) builder.leaf(static_cast<std::uint32_t>(i), patch);
    return mesh;
}

}  // namespace csg

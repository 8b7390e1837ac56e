// The primitive solids in their own frames: ray spans, inside tests, distance bounds, normals,
// uvs and tight transformed bounds. See solid.h for each primitive's definition.

#include "full_turn.h"

#include <csg/polynomial.h>
#include <csg/solid.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace csg {

namespace {


Boundary surface(double t, int face) {
    Boundary b;
    b.t = t;
    b.primitive = 0;  // the caller (Solid) fills in the primitive index
    b.face = static_cast<std::uint8_t>(face);
    return b;
}

Boundary openEnd(double t) {
    Boundary b;
    b.t = t;
    return b;  // kNoPrimitive
}

// Sorted roots of a t^2 + 2 b t + c = 0 with a > 0 (Haines et al.'s stable form: the
// discriminant and the two roots avoid subtracting nearly equal numbers).
bool quadraticRoots(double a, double b, double c, double& t0, double& t1) {
    const double disc = b * b - a * c;
    if (disc < 0.0) return false;
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) {
        t0 = t1 = 0.0;
    } else {
        t0 = q / a;
        t1 = c / q;
    }
    if (t0 > t1) std::swap(t0, t1);
    return true;
}

int sphereSpans(double r, const glm::dvec3& o, const glm::dvec3& d, Span* out) {
    const double a = glm::dot(d, d);
    if (!(a > 0.0)) return 0;
    const double b = glm::dot(o, d);
    // b^2 - a c computed from the ray's closest point to the centre: exact for far origins.
    const glm::dvec3 closest = o - (b / a) * d;
    const double disc = a * (r * r - glm::dot(closest, closest));
    if (disc < 0.0) return 0;
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    double t0, t1;
    if (q == 0.0) {
        t0 = t1 = 0.0;
    } else {
        t0 = q / a;
        t1 = (glm::dot(o, o) - r * r) / q;
    }
    if (t0 > t1) std::swap(t0, t1);
    out[0] = {surface(t0, 0), surface(t1, 0)};
    return 1;
}

int boxSpans(const glm::dvec3& h, const glm::dvec3& o, const glm::dvec3& d, Span* out) {
    double tNear = -kInf, tFar = kInf;
    int nearFace = 0, farFace = 0;
    for (int axis = 0; axis < 3; ++axis) {
        if (d[axis] == 0.0) {
            if (std::abs(o[axis]) > h[axis]) return 0;
            continue;
        }
        const double inv = 1.0 / d[axis];
        double t0 = (-h[axis] - o[axis]) * inv, t1 = (h[axis] - o[axis]) * inv;
        // Face 2 axis is the -axis side, 2 axis + 1 the +axis side.
        int f0 = 2 * axis, f1 = 2 * axis + 1;
        if (t0 > t1) {
            std::swap(t0, t1);
            std::swap(f0, f1);
        }
        if (t0 > tNear) tNear = t0, nearFace = f0;
        if (t1 < tFar) tFar = t1, farFace = f1;
    }
    if (!(tNear <= tFar) || std::isinf(tNear)) return 0;
    out[0] = {surface(tNear, nearFace), surface(tFar, farFace)};
    return 1;
}

// Cylinder (topRadius == radius) and cone: the quadric x^2 + z^2 - rho(y)^2 <= 0 between the
// caps. Faces: 0 side, 1 bottom cap (y = -h/2), 2 top cap.
int coneSpans(double r0, double r1, double hh, const glm::dvec3& o, const glm::dvec3& d, Span* out) {
    // The slab |y| <= hh.
    double s0 = -kInf, s1 = kInf;
    int f0 = 1, f1 = 2;
    if (d.y == 0.0) {
        if (std::abs(o.y) > hh) return 0;
    } else {
        s0 = (-hh - o.y) / d.y;
        s1 = (hh - o.y) / d.y;
        if (s0 > s1) {
            std::swap(s0, s1);
            std::swap(f0, f1);
        }
    }
    const double rm = 0.5 * (r0 + r1), k = (r1 - r0) / (2.0 * hh);
    const double e = rm + k * o.y, g = k * d.y;
    const double a = d.x * d.x + d.z * d.z - g * g;
    const double b = o.x * d.x + o.z * d.z - e * g;
    const double c = o.x * o.x + o.z * o.z - e * e;
    // The parameter pieces where the quadric is <= 0 (at most two, possibly unbounded).
    double pieces[2][2];
    int pieceCount = 0;
    const double scale = d.x * d.x + d.z * d.z + d.y * d.y * (1.0 + k * k);
    if (std::abs(a) <= 1e-12 * scale) {
        // Parallel to the axis (cylinder) or to a generator line (cone): linear or constant.
        if (b == 0.0) {
            if (c > 0.0) return 0;
            pieces[pieceCount][0] = -kInf, pieces[pieceCount++][1] = kInf;
        } else {
            const double t = -c / (2.0 * b);
            if (b > 0.0) pieces[pieceCount][0] = -kInf, pieces[pieceCount++][1] = t;
            else pieces[pieceCount][0] = t, pieces[pieceCount++][1] = kInf;
        }
    } else {
        double t0, t1;
        const bool real = quadraticRoots(a, b, c, t0, t1);
        if (a > 0.0) {
            if (!real) return 0;
            pieces[pieceCount][0] = t0, pieces[pieceCount++][1] = t1;
        } else if (!real) {
            pieces[pieceCount][0] = -kInf, pieces[pieceCount++][1] = kInf;
        } else {
            pieces[pieceCount][0] = -kInf, pieces[pieceCount++][1] = t0;
            pieces[pieceCount][0] = t1, pieces[pieceCount++][1] = kInf;
        }
    }
    // Within the slab only one nappe of the double cone is present and the solid is convex,
    // so the pieces that survive clipping form one interval: take their hull.
    double enter = kInf, exit = -kInf;
    int enterFace = 0, exitFace = 0;
    for (int i = 0; i < pieceCount; ++i) {
        double lo = pieces[i][0], hi = pieces[i][1];
        int loFace = 0, hiFace = 0;
        if (s0 >= lo) lo = s0, loFace = f0;
        if (s1 <= hi) hi = s1, hiFace = f1;
        if (!(lo <= hi)) continue;
        if (lo < enter) enter = lo, enterFace = loFace;
        if (hi > exit) exit = hi, exitFace = hiFace;
    }
    if (!(enter <= exit) || std::isinf(enter) || std::isinf(exit)) return 0;
    out[0] = {surface(enter, enterFace), surface(exit, exitFace)};
    return 1;
}

// The torus quartic in the distance s along the unit direction from the ray's point closest to
// the centre (which keeps the coefficients well conditioned for far origins), solved on the
// chord of the bounding sphere of radius R + r.
int torusSpans(double R, double r, const glm::dvec3& o, const glm::dvec3& d, Span* out) {
    const double length = glm::length(d);
    if (!(length > 0.0)) return 0;
    const glm::dvec3 u = d / length;
    const double s0 = -glm::dot(o, u);
    const glm::dvec3 p = o + s0 * u;
    const double m = glm::dot(p, p);
    const double outer = R + r;
    if (m >= outer * outer) return 0;
    const double half = std::sqrt(outer * outer - m);
    const double A = m + R * R - r * r;
    const double q0 = p.x * p.x + p.z * p.z, q1 = p.x * u.x + p.z * u.z, q2 = u.x * u.x + u.z * u.z;
    const double R2 = R * R;
    const double c[5] = {A * A - 4.0 * R2 * q0, -8.0 * R2 * q1, 2.0 * A - 4.0 * R2 * q2, 0.0, 1.0};
    double roots[4];
    const int n = polynomialRoots(c, 4, -half, half, roots);
    // Inside where the quartic is negative: test each piece between roots at its middle rather
    // than trusting the alternation, so that a double root cannot swap inside and outside.
    double edges[6];
    int edgeCount = 0;
    edges[edgeCount++] = -half;
    for (int i = 0; i < n; ++i) edges[edgeCount++] = roots[i];
    edges[edgeCount++] = half;
    int count = 0;
    bool open = false;
    double start = 0.0;
    for (int i = 0; i + 1 < edgeCount; ++i) {
        const double mid = 0.5 * (edges[i] + edges[i + 1]);
        const bool inside = edges[i + 1] > edges[i] && evaluatePolynomial(c, 4, mid) < 0.0;
        if (inside && !open) open = true, start = edges[i];
        if (!inside && open) {
            open = false;
            if (count < 2) out[count++] = {surface((start + s0) / length, 0), surface((edges[i] + s0) / length, 0)};
        }
    }
    if (open && count < 2) out[count++] = {surface((start + s0) / length, 0), surface((half + s0) / length, 0)};
    return count;
}

int halfSpaceSpans(const glm::dvec3& o, const glm::dvec3& d, Span* out) {
    if (d.y == 0.0) {
        if (o.y > 0.0) return 0;
        out[0] = {openEnd(-kInf), openEnd(kInf)};
        return 1;
    }
    const double t = -o.y / d.y;
    if (d.y > 0.0) out[0] = {openEnd(-kInf), surface(t, 0)};
    else out[0] = {surface(t, 0), openEnd(kInf)};
    return 1;
}

// Signed distance to the 2D box |q| <= h (exact).
double boxDistance2(double qx, double qy) {
    const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0);
    return std::sqrt(ox * ox + oy * oy) + std::min(std::max(qx, qy), 0.0);
}

double azimuth(const glm::dvec3& p) {
    double phi = std::atan2(-p.z, p.x);
    return phi < 0.0 ? phi + kTwoPi : phi;
}

}  // namespace

const char* primitiveKindName(PrimitiveKind kind) {
    switch (kind) {
        case PrimitiveKind::Sphere: return "sphere";
        case PrimitiveKind::Box: return "box";
        case PrimitiveKind::Cylinder: return "cylinder";
        case PrimitiveKind::Cone: return "cone";
        case PrimitiveKind::Torus: return "torus";
        case PrimitiveKind::HalfSpace: return "halfspace";
    }
    return "?";
}

Primitive Primitive::sphere(double radius) {
    Primitive p;
    p.kind = PrimitiveKind::Sphere;
    p.radius = radius;
    return p;
}
Primitive Primitive::box(const glm::dvec3& size) {
    Primitive p;
    p.kind = PrimitiveKind::Box;
    p.halfSize = 0.5 * size;
    return p;
}
Primitive Primitive::cylinder(double radius, double height) {
    Primitive p;
    p.kind = PrimitiveKind::Cylinder;
    p.radius = p.topRadius = radius;
    p.halfHeight = 0.5 * height;
    return p;
}
Primitive Primitive::cone(double bottomRadius, double topRadius, double height) {
    Primitive p;
    p.kind = PrimitiveKind::Cone;
    p.radius = bottomRadius;
    p.topRadius = topRadius;
    p.halfHeight = 0.5 * height;
    return p;
}
Primitive Primitive::torus(double majorRadius, double minorRadius) {
    Primitive p;
    p.kind = PrimitiveKind::Torus;
    p.majorRadius = majorRadius;
    p.minorRadius = minorRadius;
    return p;
}
Primitive Primitive::halfSpace() {
    Primitive p;
    p.kind = PrimitiveKind::HalfSpace;
    return p;
}

double Primitive::volume() const {
    const double pi = std::numbers::pi;
    switch (kind) {
        case PrimitiveKind::Sphere: return 4.0 / 3.0 * pi * radius * radius * radius;
        case PrimitiveKind::Box: return 8.0 * halfSize.x * halfSize.y * halfSize.z;
        case PrimitiveKind::Cylinder: return pi * radius * radius * 2.0 * halfHeight;
        case PrimitiveKind::Cone:
            return pi * 2.0 * halfHeight / 3.0 * (radius * radius + radius * topRadius + topRadius * topRadius);
        case PrimitiveKind::Torus: return 2.0 * pi * pi * majorRadius * minorRadius * minorRadius;
        case PrimitiveKind::HalfSpace: return kInf;
    }
    return 0.0;
}

int primitiveSpans(const Primitive& p, const glm::dvec3& o, const glm::dvec3& d, Span spans[2]) {
    switch (p.kind) {
        case PrimitiveKind::Sphere: return sphereSpans(p.radius, o, d, spans);
        case PrimitiveKind::Box: return boxSpans(p.halfSize, o, d, spans);
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone: return coneSpans(p.radius, p.topRadius, p.halfHeight, o, d, spans);
        case PrimitiveKind::Torus: return torusSpans(p.majorRadius, p.minorRadius, o, d, spans);
        case PrimitiveKind::HalfSpace: return halfSpaceSpans(o, d, spans);
    }
    return 0;
}

double primitiveDistanceBound(const Primitive& p, const glm::dvec3& x) {
    switch (p.kind) {
        case PrimitiveKind::Sphere: return glm::length(x) - p.radius;
        case PrimitiveKind::Box: {
            const glm::dvec3 q = glm::abs(x) - p.halfSize;
            const glm::dvec3 outside = glm::max(q, glm::dvec3(0.0));
            return glm::length(outside) + std::min(std::max({q.x, q.y, q.z}), 0.0);
        }
        case PrimitiveKind::Cylinder:
            return boxDistance2(std::sqrt(x.x * x.x + x.z * x.z) - p.radius, std::abs(x.y) - p.halfHeight);
        case PrimitiveKind::Cone: {
            // The largest signed distance to the lines of the meridian trapezoid's caps and
            // side: exact inside, a lower bound outside (the trapezoid is convex).
            const double rho = std::sqrt(x.x * x.x + x.z * x.z);
            const double rm = 0.5 * (p.radius + p.topRadius), k = (p.topRadius - p.radius) / (2.0 * p.halfHeight);
            const double side = (rho - rm - k * x.y) / std::sqrt(1.0 + k * k);
            return std::max(std::abs(x.y) - p.halfHeight, side);
        }
        case PrimitiveKind::Torus: {
            const double rho = std::sqrt(x.x * x.x + x.z * x.z) - p.majorRadius;
            return std::sqrt(rho * rho + x.y * x.y) - p.minorRadius;
        }
        case PrimitiveKind::HalfSpace: return x.y;
    }
    return kInf;
}

bool primitiveContains(const Primitive& p, const glm::dvec3& x) {
    switch (p.kind) {
        case PrimitiveKind::Sphere: return glm::dot(x, x) <= p.radius * p.radius;
        case PrimitiveKind::Box:
            return std::abs(x.x) <= p.halfSize.x && std::abs(x.y) <= p.halfSize.y && std::abs(x.z) <= p.halfSize.z;
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone: {
            if (std::abs(x.y) > p.halfHeight) return false;
            const double rho = p.radius + (p.topRadius - p.radius) * (x.y + p.halfHeight) / (2.0 * p.halfHeight);
            return x.x * x.x + x.z * x.z <= rho * rho;
        }
        case PrimitiveKind::Torus: {
            const double q = x.x * x.x + x.y * x.y + x.z * x.z + p.majorRadius * p.majorRadius -
                             p.minorRadius * p.minorRadius;
            return q * q <= 4.0 * p.majorRadius * p.majorRadius * (x.x * x.x + x.z * x.z);
        }
        case PrimitiveKind::HalfSpace: return x.y <= 0.0;
    }
    return false;
}

glm::dvec3 primitiveNormal(const Primitive& p, int face, const glm::dvec3& x) {
    switch (p.kind) {
        case PrimitiveKind::Sphere: return x;
        case PrimitiveKind::Box: {
            glm::dvec3 n(0.0);
            n[face / 2] = (face % 2) ? 1.0 : -1.0;
            return n;
        }
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone: {
            if (face == 1) return {0.0, -1.0, 0.0};
            if (face == 2) return {0.0, 1.0, 0.0};
            const double k = (p.topRadius - p.radius) / (2.0 * p.halfHeight);
            const double rho = 0.5 * (p.radius + p.topRadius) + k * x.y;
            const double radial = std::sqrt(x.x * x.x + x.z * x.z);
            // On the apex of a cone the side direction is undefined: point along the axis.
            if (radial == 0.0) return {0.0, k > 0.0 ? -1.0 : 1.0, 0.0};
            // grad(x^2 + z^2 - rho(y)^2) / 2, with x, z rescaled onto the exact radius.
            return {x.x / radial * rho, -k * rho, x.z / radial * rho};
        }
        case PrimitiveKind::Torus: {
            const double radial = std::sqrt(x.x * x.x + x.z * x.z);
            if (radial == 0.0) return {0.0, x.y >= 0.0 ? 1.0 : -1.0, 0.0};
            return {x.x - p.majorRadius * x.x / radial, x.y, x.z - p.majorRadius * x.z / radial};
        }
        case PrimitiveKind::HalfSpace: return {0.0, 1.0, 0.0};
    }
    return {0.0, 1.0, 0.0};
}

glm::dvec2 primitiveUv(const Primitive& p, int face, const glm::dvec3& x) {
    switch (p.kind) {
        case PrimitiveKind::Sphere: {
            const double len = glm::length(x);
            const double theta = std::acos(std::clamp(len > 0.0 ? x.y / len : 1.0, -1.0, 1.0));
            return {azimuth(x) / kTwoPi, 1.0 - theta / std::numbers::pi};
        }
        case PrimitiveKind::Box: {
            const int axis = face / 2, a = (axis + 1) % 3, b = (axis + 2) % 3;
            return {0.5 * (x[a] / p.halfSize[a] + 1.0), 0.5 * (x[b] / p.halfSize[b] + 1.0)};
        }
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone: {
            if (face == 0) return {azimuth(x) / kTwoPi, 0.5 * (x.y / p.halfHeight + 1.0)};
            const double radius = face == 1 ? p.radius : p.topRadius;
            if (radius == 0.0) return {0.5, 0.5};
            return {0.5 * (x.x / radius + 1.0), 0.5 * (x.z / radius + 1.0)};
        }
        case PrimitiveKind::Torus: {
            const double radial = std::sqrt(x.x * x.x + x.z * x.z);
            double theta = std::atan2(x.y, radial - p.majorRadius);
            if (theta < 0.0) theta += kTwoPi;
            return {azimuth(x) / kTwoPi, theta / kTwoPi};
        }
        case PrimitiveKind::HalfSpace: return {x.x, -x.z};
    }
    return {0.0, 0.0};
}

Box primitiveBounds(const Primitive& p, const Affine& m) {
    Box box;
    const glm::dmat3& L = m.linear;
    // Half-extent along solid axis i of the image of the local unit disk in the xz plane, and
    // of the unit ball: the support functions sqrt(L_i0^2 + L_i2^2) and |row i|.
    auto diskExtent = [&](int i) { return std::sqrt(L[0][i] * L[0][i] + L[2][i] * L[2][i]); };
    auto ballExtent = [&](int i) { return std::sqrt(L[0][i] * L[0][i] + L[1][i] * L[1][i] + L[2][i] * L[2][i]); };
    switch (p.kind) {
        case PrimitiveKind::Sphere: {
            glm::dvec3 e;
            for (int i = 0; i < 3; ++i) e[i] = p.radius * ballExtent(i);
            box.extend(m.translation - e);
            box.extend(m.translation + e);
            break;
        }
        case PrimitiveKind::Box:
            for (int corner = 0; corner < 8; ++corner) {
                const glm::dvec3 c((corner & 1) ? p.halfSize.x : -p.halfSize.x, (corner & 2) ? p.halfSize.y : -p.halfSize.y,
                                   (corner & 4) ? p.halfSize.z : -p.halfSize.z);
                box.extend(m.point(c));
            }
            break;
        case PrimitiveKind::Cylinder:
        case PrimitiveKind::Cone:
            // The convex hull of the two cap disks.
            for (int cap = 0; cap < 2; ++cap) {
                const double radius = cap ? p.topRadius : p.radius;
                const glm::dvec3 centre = m.point({0.0, cap ? p.halfHeight : -p.halfHeight, 0.0});
                glm::dvec3 e;
                for (int i = 0; i < 3; ++i) e[i] = radius * diskExtent(i);
                box.extend(centre - e);
                box.extend(centre + e);
            }
            break;
        case PrimitiveKind::Torus: {
            // The torus is the circle of radius R swept by a ball of radius r (a Minkowski sum),
            // and support functions add.
            glm::dvec3 e;
            for (int i = 0; i < 3; ++i) e[i] = p.majorRadius * diskExtent(i) + p.minorRadius * ballExtent(i);
            box.extend(m.translation - e);
            box.extend(m.translation + e);
            break;
        }
        case PrimitiveKind::HalfSpace:
            box.lower = glm::dvec3(-kInf);
            box.upper = glm::dvec3(kInf);
            break;
    }
    return box;
}

}  // namespace csg

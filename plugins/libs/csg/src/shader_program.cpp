// The CSG evaluation program for the viewer's fragment shader. Layout of the packed floats
// (shapeData), all integers stored exactly as floats:
//
//   [0] step count   [1] offset of the first leaf record   [2] sliver length (solid units)   [3] 0
//   steps, kStepFloats each: instruction (0 leaf, 1 begin, 2 middle, 3 end), operation (0 union,
//     1 intersection, 2 difference), culled, jump, leaf, 0, culling box lower x y z, upper x y z
//   leaves, kLeafFloats each: kind, radius, top radius, half height, major radius, minor radius,
//     half size x y z, material slot, 0, 0, local-from-solid linear part (columns) and translation,
//     normal matrix (columns), 0, 0, 0
//
// The GLSL mirrors Solid::run, combine, the primitive span functions, primitiveNormal and
// primitiveUv; a change to one of those is a change here.

#include <csg/shader_program.h>

#include <cmath>
#include <limits>
#include <string>

namespace csg {

namespace {

constexpr std::size_t kHeaderFloats = 4;
constexpr std::size_t kStepFloats = 12;
constexpr std::size_t kLeafFloats = 36;

// Merges and drops crossings closer than this fraction of the solid's diagonal: coincident
// faces computed in single precision differ by a few ulps of the ray's length, far more than
// Solid's double-precision sliver length (1e-9 of the diagonal).
constexpr double kShaderSliverFraction = 1e-5;

// The float below (or above) a double, so that float culling boxes still contain the double ones.
float roundedDown(double value) {
    const float f = static_cast<float>(value);
    return double(f) > value ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float roundedUp(double value) {
    const float f = static_cast<float>(value);
    return double(f) < value ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

std::vector<float> packForShader(const Solid& solid) {
    if (!solid.finalized() || 2 * solid.maxSpans() + 4 > kShaderMaxSpans || solid.depth() + 2 > kShaderMaxLists) return {};
    const std::size_t leafOffset = kHeaderFloats + kStepFloats * solid.program_.size();
    std::vector<float> data;
    data.reserve(leafOffset + kLeafFloats * solid.leaves_.size());
    data.insert(data.end(), {float(solid.program_.size()), float(leafOffset),
                             float(kShaderSliverFraction * solid.bounds().diagonal()), 0.0f});
    for (const Solid::Step& step : solid.program_) {
        data.insert(data.end(), {float(step.instruction), float(step.op), step.culled ? 1.0f : 0.0f, float(step.jump),
                                 float(step.leaf), 0.0f});
        for (int i = 0; i < 3; ++i) data.push_back(roundedDown(step.box[i]));
        for (int i = 3; i < 6; ++i) data.push_back(roundedUp(step.box[i]));
    }
    for (std::size_t i = 0; i < solid.leaves_.size(); ++i) {
        const Solid::Leaf& leaf = solid.leaves_[i];
        const Primitive& p = leaf.primitive;
        data.insert(data.end(), {float(p.kind), float(p.radius), float(p.topRadius), float(p.halfHeight), float(p.majorRadius),
                                 float(p.minorRadius), float(p.halfSize.x), float(p.halfSize.y), float(p.halfSize.z),
                                 float(leaf.materialSlot), 0.0f, 0.0f});
        const Affine& localFromSolid = solid.localFromSolid_[i];
        for (int column = 0; column < 3; ++column)
            for (int row = 0; row < 3; ++row) data.push_back(float(localFromSolid.linear[column][row]));
        for (int row = 0; row < 3; ++row) data.push_back(float(localFromSolid.translation[row]));
        for (int column = 0; column < 3; ++column)
            for (int row = 0; row < 3; ++row) data.push_back(float(solid.normalMatrix_[i][column][row]));
        data.resize(leafOffset + kLeafFloats * (i + 1), 0.0f);
    }
    return data;
}

const std::string& csgShaderSource() {
    static const std::string source = "const int CSG_MAX_SPANS = " + std::to_string(kShaderMaxSpans) +
                                      ";\nconst int CSG_MAX_LISTS = " + std::to_string(kShaderMaxLists) + ";\n" + R"glsl(
// csg::Solid's program run per ray (csg/shader_program.cpp packs shapeData).
const int CSG_STEP_FLOATS = 12;
const int CSG_LEAF_FLOATS = 36;
const float CSG_TWO_PI = 6.28318530717959;

float csgInfinity() { return uintBitsToFloat(0x7F800000u); }
float csgFetch(int i) { return texelFetch(shapeData, i).r; }

// The span arena: enter and exit t, and per end the leaf (-1: an end that is no surface) and
// the face + 256 if the solid lies on the primitive's outer side there.
vec2 csgT[CSG_MAX_SPANS];
ivec4 csgEnds[CSG_MAX_SPANS];
int csgListStart[CSG_MAX_LISTS];

float csgBoundaryT(int list, int k) { return (k & 1) == 0 ? csgT[list + k / 2].x : csgT[list + k / 2].y; }
ivec2 csgBoundary(int list, int k) { return (k & 1) == 0 ? csgEnds[list + k / 2].xy : csgEnds[list + k / 2].zw; }

// ---- primitive spans in the primitive's frame: at most 2, faces -1 for ends that are no surface

int csgSphereSpans(float r, vec3 o, vec3 d, out vec2 spans[2], out ivec2 faces[2]) {
    float a = dot(d, d);
    if (!(a > 0.0)) return 0;
    float b = dot(o, d);
    vec3 closest = o - (b / a) * d;
    float disc = a * (r * r - dot(closest, closest));
    if (disc < 0.0) return 0;
    float q = -(b + (b >= 0.0 ? 1.0 : -1.0) * sqrt(disc));
    float t0 = 0.0, t1 = 0.0;
    if (q != 0.0) {
        t0 = q / a;
        t1 = (dot(o, o) - r * r) / q;
    }
    spans[0] = vec2(min(t0, t1), max(t0, t1));
    faces[0] = ivec2(0, 0);
    return 1;
}

int csgBoxSpans(vec3 h, vec3 o, vec3 d, out vec2 spans[2], out ivec2 faces[2]) {
    float tNear = -csgInfinity(), tFar = csgInfinity();
    int nearFace = 0, farFace = 0;
    for (int axis = 0; axis < 3; ++axis) {
        if (d[axis] == 0.0) {
            if (abs(o[axis]) > h[axis]) return 0;
            continue;
        }
        float inv = 1.0 / d[axis];
        float t0 = (-h[axis] - o[axis]) * inv, t1 = (h[axis] - o[axis]) * inv;
        int f0 = 2 * axis, f1 = 2 * axis + 1;
        if (t0 > t1) {
            float s = t0; t0 = t1; t1 = s;
            int f = f0; f0 = f1; f1 = f;
        }
        if (t0 > tNear) { tNear = t0; nearFace = f0; }
        if (t1 < tFar) { tFar = t1; farFace = f1; }
    }
    if (!(tNear <= tFar) || isinf(tNear)) return 0;
    spans[0] = vec2(tNear, tFar);
    faces[0] = ivec2(nearFace, farFace);
    return 1;
}

// Cylinder and cone: faces 0 side, 1 bottom cap, 2 top cap.
int csgConeSpans(float r0, float r1, float hh, vec3 o, vec3 d, out vec2 spans[2], out ivec2 faces[2]) {
    float inf = csgInfinity();
    float s0 = -inf, s1 = inf;
    int f0 = 1, f1 = 2;
    if (d.y == 0.0) {
        if (abs(o.y) > hh) return 0;
    } else {
        s0 = (-hh - o.y) / d.y;
        s1 = (hh - o.y) / d.y;
        if (s0 > s1) {
            float s = s0; s0 = s1; s1 = s;
            f0 = 2; f1 = 1;
        }
    }
    float rm = 0.5 * (r0 + r1), k = (r1 - r0) / (2.0 * hh);
    float e = rm + k * o.y, g = k * d.y;
    float a = d.x * d.x + d.z * d.z - g * g;
    float b = o.x * d.x + o.z * d.z - e * g;
    float c = o.x * o.x + o.z * o.z - e * e;
    vec2 pieces[2];
    int pieceCount = 0;
    float scale = d.x * d.x + d.z * d.z + d.y * d.y * (1.0 + k * k);
    if (abs(a) <= 1e-6 * scale) {
        if (b == 0.0) {
            if (c > 0.0) return 0;
            pieces[pieceCount++] = vec2(-inf, inf);
        } else {
            float t = -c / (2.0 * b);
            pieces[pieceCount++] = b > 0.0 ? vec2(-inf, t) : vec2(t, inf);
        }
    } else {
        float disc = b * b - a * c;
        bool real = disc >= 0.0;
        float t0 = 0.0, t1 = 0.0;
        if (real) {
            float q = -(b + (b >= 0.0 ? 1.0 : -1.0) * sqrt(disc));
            if (q != 0.0) {
                t0 = q / a;
                t1 = c / q;
            }
            if (t0 > t1) { float s = t0; t0 = t1; t1 = s; }
        }
        if (a > 0.0) {
            if (!real) return 0;
            pieces[pieceCount++] = vec2(t0, t1);
        } else if (!real) {
            pieces[pieceCount++] = vec2(-inf, inf);
        } else {
            pieces[pieceCount++] = vec2(-inf, t0);
            pieces[pieceCount++] = vec2(t1, inf);
        }
    }
    // Within the slab the solid is convex: the hull of the clipped pieces.
    float enter = inf, exit = -inf;
    int enterFace = 0, exitFace = 0;
    for (int i = 0; i < pieceCount; ++i) {
        float lo = pieces[i].x, hi = pieces[i].y;
        int loFace = 0, hiFace = 0;
        if (s0 >= lo) { lo = s0; loFace = f0; }
        if (s1 <= hi) { hi = s1; hiFace = f1; }
        if (!(lo <= hi)) continue;
        if (lo < enter) { enter = lo; enterFace = loFace; }
        if (hi > exit) { exit = hi; exitFace = hiFace; }
    }
    if (!(enter <= exit) || isinf(enter) || isinf(exit)) return 0;
    spans[0] = vec2(enter, exit);
    faces[0] = ivec2(enterFace, exitFace);
    return 1;
}

float csgPolynomial(float c[5], int degree, float x) {
    float value = c[degree];
    for (int i = degree - 1; i >= 0; --i) value = value * x + c[i];
    return value;
}

// The root of c in [a, b], where c is monotone and changes sign (fa: its value at a).
float csgRefineRoot(float c[5], float derivative[5], int degree, float a, float b, float fa) {
    float x = 0.5 * (a + b);
    for (int iteration = 0; iteration < 64; ++iteration) {
        float fx = csgPolynomial(c, degree, x);
        if (fx == 0.0) return x;
        if ((fx < 0.0) == (fa < 0.0)) { a = x; fa = fx; } else { b = x; }
        float slope = csgPolynomial(derivative, degree - 1, x);
        float next = slope != 0.0 ? x - fx / slope : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (next == x || b - a <= 4.8e-7 * max(abs(a), abs(b))) return next;
        x = next;
    }
    return x;
}

// The roots of c in [lo, hi], given the roots of its derivative there (sorted).
int csgRootsBetween(float c[5], int degree, float critical[4], int criticalCount, float lo, float hi, out float roots[4]) {
    float derivative[5] = float[5](0.0, 0.0, 0.0, 0.0, 0.0);
    for (int i = 1; i <= degree; ++i) derivative[i - 1] = c[i] * float(i);
    int count = 0;
    float a = lo;
    float fa = csgPolynomial(c, degree, a);
    if (fa == 0.0) roots[count++] = a;
    for (int piece = 0; piece <= criticalCount && count < degree; ++piece) {
        float b = piece < criticalCount ? critical[piece] : hi;
        float fb = csgPolynomial(c, degree, b);
        if (fb == 0.0) {
            if (count == 0 || roots[count - 1] != b) roots[count++] = b;
        } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
            roots[count++] = csgRefineRoot(c, derivative, degree, a, b, fa);
        }
        a = b;
        fa = fb;
    }
    return count;
}

// The real roots of a quartic in [lo, hi], through the roots of its derivatives.
int csgQuarticRoots(float c[5], float lo, float hi, out float roots[4]) {
    float d1[5] = float[5](c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], 0.0);
    float d2[5] = float[5](d1[1], 2.0 * d1[2], 3.0 * d1[3], 0.0, 0.0);
    float d3[5] = float[5](d2[1], 2.0 * d2[2], 0.0, 0.0, 0.0);
    float none[4] = float[4](0.0, 0.0, 0.0, 0.0);
    float r3[4], r2[4], r1[4];
    int n3 = csgRootsBetween(d3, 1, none, 0, lo, hi, r3);
    int n2 = csgRootsBetween(d2, 2, r3, n3, lo, hi, r2);
    int n1 = csgRootsBetween(d1, 3, r2, n2, lo, hi, r1);
    return csgRootsBetween(c, 4, r1, n1, lo, hi, roots);
}

// The torus quartic in the distance s along the unit direction from the ray's point closest
// to the centre, on the chord of the bounding sphere.
int csgTorusSpans(float R, float r, vec3 o, vec3 d, out vec2 spans[2], out ivec2 faces[2]) {
    float len = length(d);
    if (!(len > 0.0)) return 0;
    vec3 u = d / len;
    float sc = -dot(o, u);
    vec3 p = o + sc * u;
    float m = dot(p, p);
    float outer = R + r;
    if (m >= outer * outer) return 0;
    float half_ = sqrt(outer * outer - m);
    float A = m + R * R - r * r;
    float q0 = p.x * p.x + p.z * p.z, q1 = p.x * u.x + p.z * u.z, q2 = u.x * u.x + u.z * u.z;
    float R2 = R * R;
    float c[5] = float[5](A * A - 4.0 * R2 * q0, -8.0 * R2 * q1, 2.0 * A - 4.0 * R2 * q2, 0.0, 1.0);
    float roots[4];
    int n = csgQuarticRoots(c, -half_, half_, roots);
    float edges[6];
    int edgeCount = 0;
    edges[edgeCount++] = -half_;
    for (int i = 0; i < n; ++i) edges[edgeCount++] = roots[i];
    edges[edgeCount++] = half_;
    int count = 0;
    bool open = false;
    float start = 0.0;
    for (int i = 0; i + 1 < edgeCount; ++i) {
        float mid = 0.5 * (edges[i] + edges[i + 1]);
        bool inside = edges[i + 1] > edges[i] && csgPolynomial(c, 4, mid) < 0.0;
        if (inside && !open) { open = true; start = edges[i]; }
        if (!inside && open) {
            open = false;
            if (count < 2) { spans[count] = vec2(start + sc, edges[i] + sc) / len; faces[count] = ivec2(0, 0); ++count; }
        }
    }
    if (open && count < 2) { spans[count] = vec2(start + sc, half_ + sc) / len; faces[count] = ivec2(0, 0); ++count; }
    return count;
}

int csgHalfSpaceSpans(vec3 o, vec3 d, out vec2 spans[2], out ivec2 faces[2]) {
    float inf = csgInfinity();
    if (d.y == 0.0) {
        if (o.y > 0.0) return 0;
        spans[0] = vec2(-inf, inf);
        faces[0] = ivec2(-1, -1);
        return 1;
    }
    float t = -o.y / d.y;
    spans[0] = d.y > 0.0 ? vec2(-inf, t) : vec2(t, inf);
    faces[0] = d.y > 0.0 ? ivec2(-1, 0) : ivec2(0, -1);
    return 1;
}

int csgLeafBase(int leaf) { return int(csgFetch(1)) + leaf * CSG_LEAF_FLOATS; }

int csgPrimitiveSpans(int base, vec3 o, vec3 d, out vec2 spans[2], out ivec2 faces[2]) {
    int kind = int(csgFetch(base));
    if (kind == 0) return csgSphereSpans(csgFetch(base + 1), o, d, spans, faces);
    if (kind == 1) return csgBoxSpans(vec3(csgFetch(base + 6), csgFetch(base + 7), csgFetch(base + 8)), o, d, spans, faces);
    if (kind == 2 || kind == 3) return csgConeSpans(csgFetch(base + 1), csgFetch(base + 2), csgFetch(base + 3), o, d, spans, faces);
    if (kind == 4) return csgTorusSpans(csgFetch(base + 4), csgFetch(base + 5), o, d, spans, faces);
    return csgHalfSpaceSpans(o, d, spans, faces);
}

mat3 csgMatrix(int at) {
    return mat3(csgFetch(at), csgFetch(at + 1), csgFetch(at + 2), csgFetch(at + 3), csgFetch(at + 4), csgFetch(at + 5),
                csgFetch(at + 6), csgFetch(at + 7), csgFetch(at + 8));
}

bool csgInsideAfter(int op, bool a, bool b) {
    if (op == 0) return a || b;
    if (op == 1) return a && b;
    return a && !b;
}

// Merges the span lists [a, a + na) and [b, b + nb) into [out0, out0 + returned count).
int csgCombine(int op, int a, int na, int b, int nb, int out0, float eps) {
    int i = 0, j = 0, n = 0;
    bool inA = false, inB = false, inside = false;
    while (i < 2 * na || j < 2 * nb) {
        bool fromA = j >= 2 * nb || (i < 2 * na && csgBoundaryT(a, i) <= csgBoundaryT(b, j));
        float t;
        ivec2 end;
        if (fromA) {
            t = csgBoundaryT(a, i);
            end = csgBoundary(a, i);
            ++i;
            inA = !inA;
        } else {
            t = csgBoundaryT(b, j);
            end = csgBoundary(b, j);
            ++j;
            inB = !inB;
            if (op == 2) end.y ^= 256;
        }
        bool now = csgInsideAfter(op, inA, inB);
        if (now != inside) {
            inside = now;
            int k = out0 + n;
            if (now) {
                if (n > 0 && t - csgT[k - 1].y <= eps) {
                    --n;
                } else if (k < CSG_MAX_SPANS) {
                    csgT[k].x = t;
                    csgEnds[k].xy = end;
                }
            } else if (k < CSG_MAX_SPANS) {
                csgT[k].y = t;
                csgEnds[k].zw = end;
                if (t - csgT[k].x > eps) ++n;
            }
        }
    }
    return n;
}

bool csgHitsBox(int at, vec3 o, vec3 invD, float tMin, float tMax) {
    if (csgFetch(at + 2) != 0.0) return false;
    float t0 = tMin, t1 = tMax;
    for (int axis = 0; axis < 3; ++axis) {
        float lower = csgFetch(at + 6 + axis), upper = csgFetch(at + 9 + axis);
        bool negative = invD[axis] < 0.0;
        float entry = ((negative ? upper : lower) - o[axis]) * invD[axis];
        float leave = ((negative ? lower : upper) - o[axis]) * invD[axis];
        if (entry > t0) t0 = entry;
        if (leave < t1) t1 = leave;
    }
    return t0 <= t1;
}

// Solid::run: the spans of o + t d inside the solid within [tMin, tMax], at csgT[0, returned).
int csgRun(vec3 o, vec3 d, float tMin, float tMax, float eps) {
    vec3 invD = 1.0 / d;
    int stepCount = int(csgFetch(0));
    int lists = 0, end = 0, pc = 0;
    while (pc < stepCount) {
        int at = 4 + pc * CSG_STEP_FLOATS;
        int instruction = int(csgFetch(at));
        if (instruction == 0) {
            csgListStart[lists++] = end;
            ++pc;
            if (!csgHitsBox(at, o, invD, tMin, tMax)) continue;
            int leaf = int(csgFetch(at + 4));
            int base = csgLeafBase(leaf);
            mat3 linear = csgMatrix(base + 12);
            vec3 translation = vec3(csgFetch(base + 21), csgFetch(base + 22), csgFetch(base + 23));
            vec2 spans[2];
            ivec2 faces[2];
            int count = csgPrimitiveSpans(base, linear * o + translation, linear * d, spans, faces);
            for (int k = 0; k < count && end < CSG_MAX_SPANS; ++k) {
                vec2 span = spans[k];
                ivec4 ends = ivec4(faces[k].x >= 0 ? leaf : -1, max(faces[k].x, 0), faces[k].y >= 0 ? leaf : -1, max(faces[k].y, 0));
                if (span.x < tMin) { span.x = tMin; ends.xy = ivec2(-1, 0); }
                if (span.y > tMax) { span.y = tMax; ends.zw = ivec2(-1, 0); }
                if (span.x <= span.y) {
                    csgT[end] = span;
                    csgEnds[end] = ends;
                    ++end;
                }
            }
        } else if (instruction == 1) {
            if (csgHitsBox(at, o, invD, tMin, tMax)) {
                ++pc;
            } else {
                csgListStart[lists++] = end;
                pc = int(csgFetch(at + 3));
            }
        } else if (instruction == 2) {
            // An empty left operand leaves an intersection or difference empty.
            pc = (int(csgFetch(at + 1)) != 0 && end == csgListStart[lists - 1]) ? int(csgFetch(at + 3)) : pc + 1;
        } else {
            int a = csgListStart[lists - 2], b = csgListStart[lists - 1];
            int n = csgCombine(int(csgFetch(at + 1)), a, b - a, b, end - b, end, eps);
            for (int k = 0; k < n; ++k) {
                csgT[a + k] = csgT[end + k];
                csgEnds[a + k] = csgEnds[end + k];
            }
            end = a + n;
            --lists;
            ++pc;
        }
    }
    return end;
}

float csgAzimuth(vec3 p) {
    float phi = atan(-p.z, p.x);
    return phi < 0.0 ? phi + CSG_TWO_PI : phi;
}

vec3 csgPrimitiveNormal(int base, int face, vec3 x) {
    int kind = int(csgFetch(base));
    if (kind == 0) return x;
    if (kind == 1) {
        vec3 n = vec3(0.0);
        n[face / 2] = (face % 2) != 0 ? 1.0 : -1.0;
        return n;
    }
    if (kind == 2 || kind == 3) {
        if (face == 1) return vec3(0.0, -1.0, 0.0);
        if (face == 2) return vec3(0.0, 1.0, 0.0);
        float radius = csgFetch(base + 1), topRadius = csgFetch(base + 2), halfHeight = csgFetch(base + 3);
        float k = (topRadius - radius) / (2.0 * halfHeight);
        float rho = 0.5 * (radius + topRadius) + k * x.y;
        float radial = length(x.xz);
        if (radial == 0.0) return vec3(0.0, k > 0.0 ? -1.0 : 1.0, 0.0);
        return vec3(x.x / radial * rho, -k * rho, x.z / radial * rho);
    }
    if (kind == 4) {
        float radial = length(x.xz);
        if (radial == 0.0) return vec3(0.0, x.y >= 0.0 ? 1.0 : -1.0, 0.0);
        float major = csgFetch(base + 4);
        return vec3(x.x - major * x.x / radial, x.y, x.z - major * x.z / radial);
    }
    return vec3(0.0, 1.0, 0.0);
}

vec2 csgPrimitiveUv(int base, int face, vec3 x) {
    int kind = int(csgFetch(base));
    if (kind == 0) {
        float len = length(x);
        float theta = acos(clamp(len > 0.0 ? x.y / len : 1.0, -1.0, 1.0));
        return vec2(csgAzimuth(x) / CSG_TWO_PI, 1.0 - theta / 3.14159265358979);
    }
    if (kind == 1) {
        int axis = face / 2, a = (axis + 1) % 3, b = (axis + 2) % 3;
        vec3 h = vec3(csgFetch(base + 6), csgFetch(base + 7), csgFetch(base + 8));
        return vec2(0.5 * (x[a] / h[a] + 1.0), 0.5 * (x[b] / h[b] + 1.0));
    }
    if (kind == 2 || kind == 3) {
        float halfHeight = csgFetch(base + 3);
        if (face == 0) return vec2(csgAzimuth(x) / CSG_TWO_PI, 0.5 * (x.y / halfHeight + 1.0));
        float radius = face == 1 ? csgFetch(base + 1) : csgFetch(base + 2);
        if (radius == 0.0) return vec2(0.5);
        return vec2(0.5 * (x.x / radius + 1.0), 0.5 * (x.z / radius + 1.0));
    }
    if (kind == 4) {
        float theta = atan(x.y, length(x.xz) - csgFetch(base + 4));
        if (theta < 0.0) theta += CSG_TWO_PI;
        return vec2(csgAzimuth(x) / CSG_TWO_PI, theta / CSG_TWO_PI);
    }
    return vec2(x.x, -x.z);
}

bool shapeIntersect(vec3 origin, vec3 direction, out float t, out vec3 normal, out vec2 uv) {
    float lengthD = length(direction);
    if (!(lengthD > 0.0)) return false;
    int end = csgRun(origin, direction, 0.0, csgInfinity(), csgFetch(2) / lengthD);
    for (int k = 0; k < 2 * end; ++k) {
        ivec2 boundary = csgBoundary(0, k);
        float bt = csgBoundaryT(0, k);
        if (boundary.x < 0 || !(bt > 0.0)) continue;
        int base = csgLeafBase(boundary.x);
        // The first crossing decides; another slot's pass draws it.
        if (shapeMaterialSlot >= 0 && int(csgFetch(base + 9)) != shapeMaterialSlot) return false;
        mat3 linear = csgMatrix(base + 12);
        vec3 translation = vec3(csgFetch(base + 21), csgFetch(base + 22), csgFetch(base + 23));
        vec3 local = linear * (origin + bt * direction) + translation;
        int face = boundary.y & 255;
        vec3 n = csgMatrix(base + 24) * csgPrimitiveNormal(base, face, local);
        float len = length(n);
        n = len > 0.0 ? n / len : vec3(0.0, 1.0, 0.0);
        normal = (boundary.y & 256) != 0 ? -n : n;
        uv = csgPrimitiveUv(base, face, local);
        t = bt;
        return true;
    }
    return false;
}
)glsl";
    return source;
}

}  // namespace csg

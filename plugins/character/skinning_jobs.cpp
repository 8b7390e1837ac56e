#include "skinning_jobs.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace character {

void computeSkinningMatrices(const SkinnedMesh& mesh, std::span<const glm::mat4> models, std::span<glm::mat4> skinning) {
    for (std::size_t k = 0; k < mesh.palette.size(); ++k) skinning[k] = models[mesh.palette[k]] * mesh.inverseBind[k];
}

namespace {

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// The influences' spans agree with `n` vertices and name only palette entries below `paletteSize`.
bool influencesValid(std::span<const glm::u16vec4> joints, std::span<const glm::vec4> weights, std::span<const glm::u16vec4> moreJoints,
                     std::span<const glm::vec4> moreWeights, std::size_t n, std::size_t paletteSize) {
    if (joints.size() != n || weights.size() != n) return false;
    if (moreJoints.size() != moreWeights.size() || (!moreJoints.empty() && moreJoints.size() != n)) return false;
    // The largest index, without a branch per vertex (a vector maximum: this pass reads as many
    // joint indices as the skinning itself).
    const auto highest = [](std::span<const glm::u16vec4> indices) {
        glm::u16vec4 m(0);
        for (const glm::u16vec4& j : indices) m = glm::max(m, j);
        return std::max(std::max(m.x, m.y), std::max(m.z, m.w));
    };
    return (joints.empty() || highest(joints) < paletteSize) && (moreJoints.empty() || highest(moreJoints) < paletteSize);
}

bool verticesValid(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals, std::span<glm::vec3> outPositions,
                   std::span<glm::vec3> outNormals) {
    const std::size_t n = positions.size();
    return outPositions.size() == n && (normals.empty() || normals.size() == n) && outNormals.size() == normals.size();
}

// Eight floats in one SIMD register through GCC's and Clang's vector extension, which lowers
// to SSE on x86-64 (as two 4-wide operations), to AVX in the x86-64-v3 clone below, and to
// NEON on ARM: one code path, several times the speed of glm's scalar mat4 arithmetic
// (bench/skinning_bench).
using Float8 = float __attribute__((vector_size(32)));

// A blended matrix as two registers: columns 0 and 1 in `front`, 2 and 3 in `back` (a glm
// matrix is its 16 floats column after column, so each half is one load).
struct BlendedMatrix {
    Float8 front;
    Float8 back;
};

// Matrix k of the palette, weighted.
[[gnu::always_inline]] inline BlendedMatrix weighted(const glm::mat4* skinning, std::uint16_t k, float w) {
    const float* m = &skinning[k][0][0];
    Float8 front, back;
    std::memcpy(&front, m, sizeof front);  // glm::mat4 need not be 32-byte aligned
    std::memcpy(&back, m + 8, sizeof back);
    return {w * front, w * back};
}

// The four matrices of (j, w), weighted and summed.
[[gnu::always_inline]] inline BlendedMatrix blend(const glm::mat4* skinning, const glm::u16vec4& j, const glm::vec4& w) {
    BlendedMatrix sum = weighted(skinning, j[0], w[0]);
    for (int i = 1; i < 4; ++i) {
        const BlendedMatrix term = weighted(skinning, j[i], w[i]);
        sum.front += term.front;
        sum.back += term.back;
    }
    return sum;
}

// Element k of each of eight registers, as one register (lane l: rows[l][k]), for the
// elements `kElements` lists: an 8 x 8 transpose in three rounds of shuffles (unpack, pairs,
// halves), of which the compiler keeps what the listed elements need.
template <int... kElements>
[[gnu::always_inline]] inline void transpose(const Float8 (&rows)[8], Float8* out) {
    Float8 t[8], u[8];
    for (int i = 0; i < 8; i += 2) {
        t[i] = __builtin_shufflevector(rows[i], rows[i + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[i + 1] = __builtin_shufflevector(rows[i], rows[i + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
    for (int i = 0; i < 8; i += 4)
        for (int k = 0; k < 2; ++k) {
            u[i + 2 * k] = __builtin_shufflevector(t[i + k], t[i + k + 2], 0, 1, 8, 9, 4, 5, 12, 13);
            u[i + 2 * k + 1] = __builtin_shufflevector(t[i + k], t[i + k + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        }
    // u[k] holds element k of rows 0-3 in its low half and element k + 4 in its high half;
    // u[4 + k] the same of rows 4-7.
    Float8 all[8];
    for (int k = 0; k < 4; ++k) {
        all[k] = __builtin_shufflevector(u[k], u[4 + k], 0, 1, 2, 3, 8, 9, 10, 11);
        all[k + 4] = __builtin_shufflevector(u[k], u[4 + k], 4, 5, 6, 7, 12, 13, 14, 15);
    }
    int i = 0;
    ((out[i++] = all[kElements]), ...);
}

// Eight vertices at once, first to first + count - 1 (count <= 8; lanes past count repeat the
// last vertex and are not stored; kFull: a whole block, count = 8 known at compile time). Each
// vertex's matrices are blended as two 8-wide halves; the blends are then transposed so that
// lane l of every register is vertex first + l, and the transform, the cofactors and the
// normalisation run on all eight together.
template <bool kEightInfluences, bool kFull>
[[gnu::always_inline]] inline void skinLinearBlock(const SkinningJob& job, std::size_t first, std::size_t count) {
    if constexpr (kFull) count = 8;
    // The vertex of lane l.
    const auto vertex = [first, count](std::size_t l) { return first + (kFull ? l : std::min(l, count - 1)); };
    const glm::mat4* skinning = job.skinning.data();
    Float8 front[8], back[8];
    for (std::size_t l = 0; l < 8; ++l) {
        const std::size_t v = vertex(l);
        BlendedMatrix m = blend(skinning, job.joints[v], job.weights[v]);
        if constexpr (kEightInfluences) {
            const BlendedMatrix more = blend(skinning, job.moreJoints[v], job.moreWeights[v]);
            m.front += more.front;
            m.back += more.back;
        }
        front[l] = m.front;
        back[l] = m.back;
    }
    // c[k][r]: row r of blended column k, lane l for vertex first + l.
    Float8 c[4][3];
    Float8 columns01[6], columns23[6];
    transpose<0, 1, 2, 4, 5, 6>(front, columns01);
    transpose<0, 1, 2, 4, 5, 6>(back, columns23);
    for (int r = 0; r < 3; ++r) {
        c[0][r] = columns01[r];
        c[1][r] = columns01[3 + r];
        c[2][r] = columns23[r];
        c[3][r] = columns23[3 + r];
    }
    // The block's vectors, x, y and z in a register each.
    const auto lanes = [&](std::span<const glm::vec3> vectors, Float8 (&out)[3]) {
        float axes[3][8];
        for (std::size_t l = 0; l < 8; ++l)
            for (int axis = 0; axis < 3; ++axis) axes[axis][l] = vectors[vertex(l)][axis];
        std::memcpy(out, axes, sizeof axes);
    };
    Float8 p[3];
    lanes(job.positions, p);
    Float8 moved[3];
    for (int r = 0; r < 3; ++r) moved[r] = c[0][r] * p[0] + c[1][r] * p[1] + c[2][r] * p[2] + c[3][r];
    for (std::size_t l = 0; l < count; ++l) job.outPositions[first + l] = {moved[0][l], moved[1][l], moved[2][l]};
    if (job.normals.empty()) return;
    // The cofactor matrix is det(m) times the inverse transpose: normalising removes the
    // factor, and the determinant's sign keeps a mirroring matrix from turning normals inside out.
    const auto cross = [](const Float8 (&a)[3], const Float8 (&b)[3], Float8 (&out)[3]) {
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    };
    Float8 cof0[3], cof1[3], cof2[3];
    cross(c[1], c[2], cof0);
    cross(c[2], c[0], cof1);
    cross(c[0], c[1], cof2);
    Float8 n[3];
    lanes(job.normals, n);
    Float8 turned[3];
    for (int r = 0; r < 3; ++r) turned[r] = cof0[r] * n[0] + cof1[r] * n[1] + cof2[r] * n[2];
    const Float8 det = c[0][0] * cof0[0] + c[0][1] * cof0[1] + c[0][2] * cof0[2];
    const Float8 length2 = turned[0] * turned[0] + turned[1] * turned[1] + turned[2] * turned[2];
    // One vector square root and division for the eight (-fno-math-errno lets them vectorise).
    float dets[8], lengths2[8], scale[8];
    std::memcpy(dets, &det, sizeof dets);
    std::memcpy(lengths2, &length2, sizeof lengths2);
    for (int l = 0; l < 8; ++l) scale[l] = (dets[l] < 0.0f ? -1.0f : 1.0f) / std::sqrt(lengths2[l]);
    for (std::size_t l = 0; l < count; ++l) {
        const std::size_t v = first + l;
        // A collapsed matrix has no normal direction; keep the bind normal rather than NaN.
        if (!(length2[l] > 0.0f)) job.outNormals[v] = job.normals[v];
        else job.outNormals[v] = {turned[0][l] * scale[l], turned[1][l] * scale[l], turned[2][l] * scale[l]};
    }
}

// Linear blend skinning of every vertex, with the second set of influences or without (the
// 4-influence path does not test for it per vertex). Inlined into the two functions below,
// and so compiled for each of their versions.
template <bool kEightInfluences>
[[gnu::always_inline]] inline void skinLinearLoop(const SkinningJob& job) {
    const std::size_t n = job.positions.size(), full = n - n % 8;
    for (std::size_t first = 0; first < full; first += 8) skinLinearBlock<kEightInfluences, true>(job, first, 8);
    if (full < n) skinLinearBlock<kEightInfluences, false>(job, full, n - full);
}

// The loops are also compiled for x86-64-v3 (AVX2: each 8-wide operation one instruction), and
// the loader picks the version the processor runs. Both compute the same bits: the same
// exactly rounded IEEE operations in the same order, and -ffp-contract=off (CMakeLists.txt)
// keeps the compiler from fusing a multiply and an add in either.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CHARACTER_SKINNING_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define CHARACTER_SKINNING_CLONES
#endif

CHARACTER_SKINNING_CLONES void skinLinear4(const SkinningJob& job) { skinLinearLoop<false>(job); }
CHARACTER_SKINNING_CLONES void skinLinear8(const SkinningJob& job) { skinLinearLoop<true>(job); }

}  // namespace

bool SkinningJob::validate() const {
    return verticesValid(positions, normals, outPositions, outNormals) &&
           influencesValid(joints, weights, moreJoints, moreWeights, positions.size(), skinning.size());
}

bool SkinningJob::run() const {
    if (!validate()) return false;
    if (moreJoints.empty()) skinLinear4(*this);
    else skinLinear8(*this);
    return true;
}

namespace {

// The rotation nearest `a` (the rotational factor of its polar decomposition when det a > 0),
// by the iteration of Mueller, Bender, Chentanez and Macklin, "A Robust Method to Extract the
// Rotational Part of Deformations" (2016): turn R by the torque sum_i R_i x a_i of its columns
// against a's until that vanishes. Unlike Newton's polar iteration it needs no inverse, so
// singular matrices (a joint scaled to zero) are fine. Started from a's columns normalised,
// which is a itself for a rotation; in double precision, a fixed cap on the steps.
glm::quat nearestRotation(const glm::mat3& a) {
    const glm::dmat3 m(a);
    glm::dmat3 start(1.0);
    for (int c = 0; c < 3; ++c)
        if (const double length = glm::length(m[c]); length > 0.0) start[c] = m[c] / length;
    glm::dquat q = glm::normalize(glm::quat_cast(start));
    if (!std::isfinite(q.w) || glm::dot(q, q) == 0.0) q = glm::dquat(1.0, 0.0, 0.0, 0.0);
    for (int step = 0; step < 64; ++step) {
        const glm::dmat3 r = glm::mat3_cast(q);
        const glm::dvec3 torque = glm::cross(r[0], m[0]) + glm::cross(r[1], m[1]) + glm::cross(r[2], m[2]);
        const double alignment = std::abs(glm::dot(r[0], m[0]) + glm::dot(r[1], m[1]) + glm::dot(r[2], m[2])) + 1e-9;
        const glm::dvec3 omega = torque / alignment;
        const double angle = glm::length(omega);
        if (angle < 1e-12) break;
        q = glm::normalize(glm::angleAxis(angle, omega / angle) * q);
    }
    return glm::quat(q);
}

// The translation of a blended dual quaternion whose real part has unit length:
// 2 (w d.xyz - d.w r.xyz + r.xyz x d.xyz). Its dual part need not be orthogonal to the real
// part (a blend's is not); this formula ignores the component along it, which is what
// normalising the dual quaternion would remove.
glm::vec3 translationOf(const glm::quat& r, const glm::quat& d) {
    const glm::vec3 rv(r.x, r.y, r.z), dv(d.x, d.y, d.z);
    return 2.0f * (r.w * dv - d.w * rv + glm::cross(rv, dv));
}

// The cofactor matrix of m: det(m) times its inverse transpose, defined also when m is singular.
glm::mat3 cofactors(const glm::mat3& m) { return {glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1])}; }

// The blend of one vertex's influences: the dual quaternions summed in the hemisphere of the
// heaviest influence (the pivot), and the stretches summed.
struct DualBlend {
    glm::quat real{0.0f, 0.0f, 0.0f, 0.0f};
    glm::quat dual{0.0f, 0.0f, 0.0f, 0.0f};
    glm::mat3 stretch{0.0f};
};

void accumulate(const DualQuaternionSkinningJob& job, const glm::u16vec4& j, const glm::vec4& w, const glm::quat& pivot, DualBlend& blend) {
    for (int i = 0; i < 4; ++i) {
        if (w[i] == 0.0f) continue;
        const DualQuaternion& q = job.rigid[j[i]];
        const float signedWeight = glm::dot(pivot, q.real) < 0.0f ? -w[i] : w[i];
        blend.real += signedWeight * q.real;
        blend.dual += signedWeight * q.dual;
        blend.stretch += w[i] * job.stretch[j[i]];
    }
}

// The palette index of the heaviest of four influences, and its weight.
std::pair<std::uint16_t, float> heaviest(const glm::u16vec4& j, const glm::vec4& w) {
    int best = 0;
    for (int i = 1; i < 4; ++i)
        if (w[i] > w[best]) best = i;
    return {j[best], w[best]};
}

}  // namespace

bool DualQuaternionPaletteJob::validate() const {
    return rigid.size() == skinning.size() && stretch.size() == skinning.size() &&
           std::all_of(skinning.begin(), skinning.end(), [](const glm::mat4& m) { return finite(m); });
}

bool DualQuaternionPaletteJob::run() const {
    if (!validate()) return false;
    for (std::size_t k = 0; k < skinning.size(); ++k) {
        const glm::mat3 a(skinning[k]);
        const glm::quat r = nearestRotation(a);
        const glm::vec3 t(skinning[k][3]);
        rigid[k] = {r, 0.5f * glm::quat(0.0f, t.x, t.y, t.z) * r};
        stretch[k] = glm::mat3_cast(glm::conjugate(r)) * a;
    }
    return true;
}

bool DualQuaternionSkinningJob::validate() const {
    return stretch.size() == rigid.size() && verticesValid(positions, normals, outPositions, outNormals) &&
           influencesValid(joints, weights, moreJoints, moreWeights, positions.size(), rigid.size());
}

bool DualQuaternionSkinningJob::run() const {
    if (!validate()) return false;
    const bool eight = !moreJoints.empty(), withNormals = !normals.empty();
    for (std::size_t v = 0; v < positions.size(); ++v) {
        auto [pivotJoint, pivotWeight] = heaviest(joints[v], weights[v]);
        if (eight)
            if (const auto [joint, weight] = heaviest(moreJoints[v], moreWeights[v]); weight > pivotWeight) pivotJoint = joint;
        const glm::quat pivot = rigid[pivotJoint].real;
        DualBlend blend;
        accumulate(*this, joints[v], weights[v], pivot, blend);
        if (eight) accumulate(*this, moreJoints[v], moreWeights[v], pivot, blend);
        // The blend's real part is at least the pivot's weight long (all terms are in its
        // hemisphere), so it is zero only when every weight is.
        const float length = glm::length(blend.real);
        const glm::quat real = length > 0.0f ? blend.real / length : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
        const glm::quat dual = length > 0.0f ? blend.dual / length : glm::quat(0.0f, 0.0f, 0.0f, 0.0f);
        outPositions[v] = real * (blend.stretch * positions[v]) + translationOf(real, dual);
        if (!withNormals) continue;
        const glm::vec3 turned = real * (cofactors(blend.stretch) * normals[v]);
        const float length2 = glm::dot(turned, turned);
        // A collapsed stretch has no normal direction; keep the bind normal rather than NaN.
        if (!(length2 > 0.0f)) {
            outNormals[v] = normals[v];
            continue;
        }
        outNormals[v] = turned * ((glm::determinant(blend.stretch) < 0.0f ? -1.0f : 1.0f) / std::sqrt(length2));
    }
    return true;
}

}  // namespace character

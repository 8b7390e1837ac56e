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

// Four and eight floats in one SIMD register through GCC's and Clang's vector extension,
// which lowers to SSE on x86-64 (an 8-wide operation as two 4-wide ones), to AVX in the
// x86-64-v3 clone below, and to NEON on ARM: one code path, several times the speed of glm's
// scalar mat4 arithmetic for the blend of the matrices (bench/skinning_bench).
using Float4 = float __attribute__((vector_size(16)));
using Float8 = float __attribute__((vector_size(32)));

Float4 yzx(Float4 a) { return Float4{a[1], a[2], a[0], a[3]}; }
// cross(a, b) in the first three lanes: (a * b.yzx - a.yzx * b).yzx.
Float4 cross(Float4 a, Float4 b) { return yzx(a * yzx(b) - yzx(a) * b); }
Float4 lowHalf(Float8 a) { return __builtin_shufflevector(a, a, 0, 1, 2, 3); }
Float4 highHalf(Float8 a) { return __builtin_shufflevector(a, a, 4, 5, 6, 7); }
// The cross products of the low halves and of the high halves of a and b, side by side in one
// 8-wide operation.
[[gnu::always_inline]] inline void crossHalves(Float8 a, Float8 b, Float4& low, Float4& high) {
    const Float8 ayzx = __builtin_shufflevector(a, a, 1, 2, 0, 3, 5, 6, 4, 7), byzx = __builtin_shufflevector(b, b, 1, 2, 0, 3, 5, 6, 4, 7);
    const Float8 product = a * byzx - ayzx * b;
    const Float8 both = __builtin_shufflevector(product, product, 1, 2, 0, 3, 5, 6, 4, 7);
    low = lowHalf(both);
    high = highHalf(both);
}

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

// Linear blend skinning of every vertex, with the second set of influences or without (the
// 4-influence path does not test for it per vertex). Inlined into the two functions below,
// and so compiled for each of their versions.
template <bool kEightInfluences>
[[gnu::always_inline]] inline void skinLinearLoop(const SkinningJob& job) {
    const bool withNormals = !job.normals.empty();
    const glm::mat4* skinning = job.skinning.data();
    const std::size_t n = job.positions.size();
    // Vertices go in blocks whose normals are normalised together: one vector square root and
    // division for the block instead of one per vertex, whose latency would stall the loop.
    constexpr std::size_t kBlock = 8;
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t count = std::min(kBlock, n - first);
        Float4 turned[kBlock];
        float length2[kBlock], sign[kBlock], scale[kBlock];
        std::fill(length2, length2 + kBlock, 1.0f);
        std::fill(sign, sign + kBlock, 1.0f);
        for (std::size_t l = 0; l < count; ++l) {
            const std::size_t v = first + l;
            // One blended matrix per vertex, then one transform: cheaper than four transforms,
            // and normals need only the blended matrix's cofactors.
            BlendedMatrix m = blend(skinning, job.joints[v], job.weights[v]);
            if constexpr (kEightInfluences) {
                const BlendedMatrix more = blend(skinning, job.moreJoints[v], job.moreWeights[v]);
                m.front += more.front;
                m.back += more.back;
            }
            const Float4 c[4] = {lowHalf(m.front), highHalf(m.front), lowHalf(m.back), highHalf(m.back)};
            const glm::vec3& p = job.positions[v];
            const Float4 moved = c[0] * p.x + c[1] * p.y + c[2] * p.z + c[3];
            job.outPositions[v] = {moved[0], moved[1], moved[2]};
            if (!withNormals) continue;
            // The cofactor matrix is det(m) times the inverse transpose: normalising removes the
            // factor, and the determinant's sign keeps a mirroring matrix from turning normals inside out.
            // cross(c1, c2) and cross(c2, c0) together, from (c1 | c2) and (c2 | c0).
            Float4 cof0, cof1;
            crossHalves(__builtin_shufflevector(m.front, m.back, 4, 5, 6, 7, 8, 9, 10, 11),
                        __builtin_shufflevector(m.back, m.front, 0, 1, 2, 3, 8, 9, 10, 11), cof0, cof1);
            const Float4 cof2 = cross(c[0], c[1]);
            const glm::vec3& normal = job.normals[v];
            const Float4 t = cof0 * normal.x + cof1 * normal.y + cof2 * normal.z;
            turned[l] = t;
            length2[l] = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
            sign[l] = c[0][0] * cof0[0] + c[0][1] * cof0[1] + c[0][2] * cof0[2] < 0.0f ? -1.0f : 1.0f;
        }
        if (!withNormals) continue;
        for (std::size_t l = 0; l < kBlock; ++l) scale[l] = sign[l] / std::sqrt(length2[l]);
        for (std::size_t l = 0; l < count; ++l) {
            const std::size_t v = first + l;
            // A collapsed matrix has no normal direction; keep the bind normal rather than NaN.
            if (!(length2[l] > 0.0f)) job.outNormals[v] = job.normals[v];
            else job.outNormals[v] = {turned[l][0] * scale[l], turned[l][1] * scale[l], turned[l][2] * scale[l]};
        }
    }
}

// The loops are also compiled for x86-64-v3 (AVX2: the 8-wide blend in one instruction), and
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

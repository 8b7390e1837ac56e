#pragma once

// Skinning jobs (the runtime of animation_jobs.h, in the same style: spans in, spans out,
// validate() and run(), never allocating).
//
//   computeSkinningMatrices      model matrices                -> one skinning matrix per palette entry
//   SkinningJob                  skinning matrices, vertices   -> linear blend skinned vertices
//   DualQuaternionPaletteJob     skinning matrices             -> rigid parts (dual quaternions) and stretches
//   DualQuaternionSkinningJob    dual quaternions, stretches   -> dual-quaternion skinned vertices
//
// Both skinning jobs take 4 influences per vertex, or 8 when the second set is given.

#include "character_asset.h"

#include <span>

namespace character {

// skinning[k] = models[mesh.palette[k]] * mesh.inverseBind[k], the matrices the skinning jobs blend.
void computeSkinningMatrices(const SkinnedMesh& mesh, std::span<const glm::mat4> models, std::span<glm::mat4> skinning);

// Influences, in both skinning jobs: per vertex 4 palette indices and weights, and optionally
// 4 more (glTF's JOINTS_1 and WEIGHTS_1). A vertex's weights, all 8 when the second set is
// there, sum to 1 (the importer normalises them).
//
// Linear blend skinning: v' = sum_i w_i M_i v, where M_i = P_i B_i^-1 are the skinning
// matrices. Normals are transformed by the inverse transpose of the blended matrix (through
// its cofactors, which differ from it by the determinant, removed by normalising) and are unit
// length. Meshes without the second set take a path that blends only 4 matrices.
struct SkinningJob {
    std::span<const glm::mat4> skinning;
    std::span<const glm::u16vec4> joints;
    std::span<const glm::vec4> weights;
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;  // empty, or one per position
    std::span<glm::vec3> outPositions;   // one per position
    std::span<glm::vec3> outNormals;     // as many as normals
    std::span<const glm::u16vec4> moreJoints;  // empty, or one per position: influences 5 to 8
    std::span<const glm::vec4> moreWeights;    // as many as moreJoints

    bool validate() const;  // sizes agree, every joint index < skinning.size()
    bool run() const;
};

// A rigid transform as a unit dual quaternion real + eps dual: real is the rotation, dual is
// (1/2) t real, with t the translation as a pure quaternion (Kavan et al. 2007).
struct DualQuaternion {
    glm::quat real{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat dual{0.0f, 0.0f, 0.0f, 0.0f};
};

// Splits each skinning matrix M = [A | t] into its rigid part and the stretch before it, as
// Kavan et al. (2007, section 4.2) do for scale and shear: A = R S, with R the rotation
// nearest A (the rotational part of its polar decomposition, by the iteration of Mueller et
// al. 2016, robust also for singular A) and S = R^T A, so that M v = R (S v) + t exactly.
// rigid[k] holds (R, t) as a dual quaternion, stretch[k] holds S (the identity for a rigid M).
struct DualQuaternionPaletteJob {
    std::span<const glm::mat4> skinning;
    std::span<DualQuaternion> rigid;  // as many as skinning
    std::span<glm::mat3> stretch;     // as many as skinning

    bool validate() const;  // equal sizes, finite matrices whose last row is (0, 0, 0, 1)
    bool run() const;
};

// Dual-quaternion skinning (Kavan et al. 2007, with their two-phase handling of scale):
// v' = R_b (S_b v) + t_b, where S_b = sum_i w_i S_i blends the stretches linearly and (R_b,
// t_b) is the normalised blend sum_i w_i s_i q_i of the rigid parts' dual quaternions, each
// turned into the hemisphere of the first influence (s_i = +-1). Unlike linear blending it
// does not collapse a twisted joint (no "candy wrapper"). Normals: R_b times the cofactors of
// S_b, normalised. With one influence, or equal ones, it is exactly M v.
struct DualQuaternionSkinningJob {
    std::span<const DualQuaternion> rigid;
    std::span<const glm::mat3> stretch;  // as many as rigid
    std::span<const glm::u16vec4> joints;
    std::span<const glm::vec4> weights;
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;  // empty, or one per position
    std::span<glm::vec3> outPositions;   // one per position
    std::span<glm::vec3> outNormals;     // as many as normals
    std::span<const glm::u16vec4> moreJoints;  // empty, or one per position: influences 5 to 8
    std::span<const glm::vec4> moreWeights;    // as many as moreJoints

    bool validate() const;  // sizes agree, every joint index < rigid.size()
    bool run() const;
};

}  // namespace character

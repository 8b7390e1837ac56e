// The skinning jobs (plugins/character/skinning_jobs.h): dual-quaternion skinning against
// linear blending and against closed-form volumes, the split of scale and shear off the rigid
// part, 8 influences against a sum computed here and through the glTF import, and what the
// jobs refuse.

#include "character_test_support.h"

#include <gltf_import.h>
#include <skinning_jobs.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

using namespace character;

namespace {

// A closed cylinder along x from 0 to `length`, radius `radius`, `segments` around and `rings`
// ring intervals along, with a centre vertex on each cap; triangles face outwards. Bound to
// two joints: joint 0 up to x = length / 4, joint 1 from 3 length / 4 on, a linear ramp of
// weights in between.
struct Cylinder {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
    std::vector<glm::u16vec4> joints;
    std::vector<glm::vec4> weights;

    Cylinder(float length, float radius, int segments, int rings) {
        for (int ring = 0; ring <= rings; ++ring) {
            const float x = length * float(ring) / float(rings);
            for (int s = 0; s < segments; ++s) {
                const float angle = engine::kTwoPi * float(s) / float(segments);
                add({x, radius * std::cos(angle), radius * std::sin(angle)}, {0.0f, std::cos(angle), std::sin(angle)}, length);
            }
        }
        const auto first = std::uint32_t(positions.size());
        add({0.0f, 0.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}, length);
        add({length, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, length);
        auto at = [segments](int ring, int s) { return std::uint32_t(ring * segments + (s % segments)); };
        for (int ring = 0; ring < rings; ++ring)
            for (int s = 0; s < segments; ++s)
                indices.insert(indices.end(), {at(ring, s), at(ring, s + 1), at(ring + 1, s + 1), at(ring, s), at(ring + 1, s + 1), at(ring + 1, s)});
        for (int s = 0; s < segments; ++s) {
            indices.insert(indices.end(), {first, at(0, s + 1), at(0, s)});
            indices.insert(indices.end(), {first + 1, at(rings, s), at(rings, s + 1)});
        }
    }

    void add(const glm::vec3& p, const glm::vec3& n, float length) {
        positions.push_back(p);
        normals.push_back(n);
        const float second = std::clamp((p.x - 0.25f * length) / (0.5f * length), 0.0f, 1.0f);
        joints.push_back({0, 1, 0, 0});
        weights.push_back({1.0f - second, second, 0.0f, 0.0f});
    }
};

// The enclosed volume of a closed, outward-facing triangle mesh, by the divergence theorem:
// the sum of the signed volumes of the tetrahedra from the origin to each triangle.
double volume(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices) {
    double sum = 0.0;
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        const glm::dvec3 a(positions[indices[t]]), b(positions[indices[t + 1]]), c(positions[indices[t + 2]]);
        sum += glm::dot(a, glm::cross(b, c));
    }
    return sum / 6.0;
}

struct Skinned {
    std::vector<glm::vec3> positions, normals;
};

Skinned skinLinear(const std::vector<glm::mat4>& skinning, const std::vector<glm::u16vec4>& joints, const std::vector<glm::vec4>& weights,
                   const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                   std::span<const glm::u16vec4> moreJoints = {}, std::span<const glm::vec4> moreWeights = {}) {
    Skinned out{std::vector<glm::vec3>(positions.size()), std::vector<glm::vec3>(normals.size())};
    EXPECT_TRUE((SkinningJob{skinning, joints, weights, positions, normals, out.positions, out.normals, moreJoints, moreWeights}.run()));
    return out;
}

Skinned skinDualQuaternion(const std::vector<glm::mat4>& skinning, const std::vector<glm::u16vec4>& joints, const std::vector<glm::vec4>& weights,
                           const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                           std::span<const glm::u16vec4> moreJoints = {}, std::span<const glm::vec4> moreWeights = {}) {
    std::vector<DualQuaternion> rigid(skinning.size());
    std::vector<glm::mat3> stretch(skinning.size());
    EXPECT_TRUE((DualQuaternionPaletteJob{skinning, rigid, stretch}.run()));
    Skinned out{std::vector<glm::vec3>(positions.size()), std::vector<glm::vec3>(normals.size())};
    EXPECT_TRUE((DualQuaternionSkinningJob{rigid, stretch, joints, weights, positions, normals, out.positions, out.normals, moreJoints, moreWeights}.run()));
    return out;
}

glm::mat4 randomRigid(std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    glm::mat4 m = glm::mat4_cast(glm::normalize(glm::quat(unit(rng), unit(rng), unit(rng), unit(rng))));
    m[3] = glm::vec4(2.0f * unit(rng), 2.0f * unit(rng), 2.0f * unit(rng), 1.0f);
    return m;
}

#define EXPECT_VEC3_NEAR(a, b, tolerance) \
    for (int c = 0; c < 3; ++c) EXPECT_NEAR((a)[c], (b)[c], tolerance) << "component " << c

}  // namespace

TEST(DualQuaternionSkinning, KeepsTheVolumeOfATwistedCylinderWhereLinearBlendingCollapses) {
    // Joint 1 turns half a turn about the cylinder's axis. Linear blending scales the cross
    // section at weight s by |1 - 2s|, and the average of (1 - 2s)^2 over the ramp is 1/3: the
    // outer halves of the length keep their volume, the ramp keeps a third of its own, 2/3 in
    // all, pinched to nothing at the middle (the candy wrapper). Dual quaternions turn each
    // ring rigidly and keep the volume.
    constexpr float kLength = 2.0f, kRadius = 0.5f;
    constexpr int kSegments = 64, kRings = 64;
    const Cylinder cylinder(kLength, kRadius, kSegments, kRings);
    // The rest mesh against the closed form of a prism on a regular 64-gon.
    const double prism = kLength * 0.5 * kSegments * kRadius * kRadius * std::sin(2.0 * M_PI / kSegments);
    const double rest = volume(cylinder.positions, cylinder.indices);
    ASSERT_NEAR(rest, prism, 1e-5 * prism);

    const std::vector<glm::mat4> skinning{glm::mat4(1.0f), glm::rotate(glm::mat4(1.0f), engine::kPi, glm::vec3(1, 0, 0))};
    const Skinned linear = skinLinear(skinning, cylinder.joints, cylinder.weights, cylinder.positions, cylinder.normals);
    const Skinned dual = skinDualQuaternion(skinning, cylinder.joints, cylinder.weights, cylinder.positions, cylinder.normals);
    const double linearVolume = volume(linear.positions, cylinder.indices), dualVolume = volume(dual.positions, cylinder.indices);
    // The discrete ramp: rings at s = k / 32, whose squared scales average slightly above 1/3.
    EXPECT_NEAR(linearVolume / rest, 2.0 / 3.0, 0.01);
    EXPECT_NEAR(dualVolume / rest, 1.0, 0.005);
    // The middle ring (s = 1/2): on the axis for linear blending, at the full radius turned a
    // quarter turn for dual quaternions.
    const std::size_t middle = std::size_t(kRings / 2) * kSegments;
    EXPECT_LT(glm::length(glm::vec2(linear.positions[middle].y, linear.positions[middle].z)), 1e-6f);
    // (Which way it turns is the blend's choice: the two rotations are opposite in 4D.)
    EXPECT_NEAR(dual.positions[middle].x, 1.0f, 1e-6f);
    EXPECT_NEAR(dual.positions[middle].y, 0.0f, 1e-6f);
    EXPECT_NEAR(std::abs(dual.positions[middle].z), kRadius, 1e-6f);
    // Normals stay radial (the twist turns them with their ring).
    for (std::size_t v = 0; v < std::size_t((kRings + 1) * kSegments); ++v) {
        const glm::vec3& p = dual.positions[v];
        EXPECT_VEC3_NEAR(dual.normals[v], glm::normalize(glm::vec3(0.0f, p.y, p.z)), 1e-5f);
    }
}

TEST(DualQuaternionSkinning, EqualsLinearBlendingForOneRigidInfluence) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::vector<glm::mat4> skinning;
    for (int k = 0; k < 8; ++k) skinning.push_back(randomRigid(rng));
    std::vector<glm::u16vec4> joints;
    std::vector<glm::vec4> weights;
    std::vector<glm::vec3> positions, normals;
    for (int v = 0; v < 500; ++v) {
        // The single influence in any of the four slots, the others of weight zero.
        const auto joint = std::uint16_t(rng() % skinning.size());
        const int slot = int(rng() % 4);
        glm::u16vec4 j(std::uint16_t(rng() % skinning.size()));
        glm::vec4 w(0.0f);
        j[slot] = joint;
        w[slot] = 1.0f;
        joints.push_back(j);
        weights.push_back(w);
        positions.push_back({unit(rng), unit(rng), unit(rng)});
        normals.push_back(glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + glm::vec3(0.0f, 0.0f, 2.0f)));
    }
    const Skinned linear = skinLinear(skinning, joints, weights, positions, normals);
    const Skinned dual = skinDualQuaternion(skinning, joints, weights, positions, normals);
    for (std::size_t v = 0; v < positions.size(); ++v) {
        EXPECT_VEC3_NEAR(dual.positions[v], linear.positions[v], 1e-5f);
        EXPECT_VEC3_NEAR(dual.normals[v], linear.normals[v], 1e-5f);
    }
}

TEST(DualQuaternionPaletteJob, SplitsScaleAndShearOffTheRigidPartExactly) {
    // Non-rigid skinning matrices: scaled and sheared, mirrored, and one joint scaled to zero
    // along an axis. One influence reproduces M v, and the normal the inverse transpose.
    std::mt19937 rng(3);
    const glm::mat4 rigid = randomRigid(rng);
    glm::mat4 shear(1.0f);
    shear[1][0] = 0.4f;
    shear[2][1] = -0.3f;
    const std::vector<glm::mat4> skinning{rigid * glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 0.5f, 1.5f)) * shear,
                                          rigid * glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f)),
                                          rigid * glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 0.0f, 1.0f))};
    std::vector<DualQuaternion> dq(skinning.size());
    std::vector<glm::mat3> stretch(skinning.size());
    ASSERT_TRUE((DualQuaternionPaletteJob{skinning, dq, stretch}.run()));
    for (std::size_t k = 0; k < skinning.size(); ++k) {
        EXPECT_NEAR(glm::length(dq[k].real), 1.0f, 1e-6f);
        // The rotation is a proper rotation (no mirror): the mirror stays in the stretch.
        EXPECT_GT(glm::determinant(glm::mat3_cast(dq[k].real)), 0.0f);
    }
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (std::uint16_t k = 0; k < skinning.size(); ++k) {
        const std::vector<glm::u16vec4> joints{glm::u16vec4(k, 0, 0, 0)};
        const std::vector<glm::vec4> weights{glm::vec4(1, 0, 0, 0)};
        const std::vector<glm::vec3> positions{{unit(rng), unit(rng), unit(rng)}};
        const std::vector<glm::vec3> normals{glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f))};
        const Skinned dual = skinDualQuaternion(skinning, joints, weights, positions, normals);
        EXPECT_VEC3_NEAR(dual.positions[0], glm::vec3(skinning[k] * glm::vec4(positions[0], 1.0f)), 1e-5f);
        if (k < 2) {
            const glm::vec3 expected = glm::normalize(glm::transpose(glm::inverse(glm::mat3(skinning[k]))) * normals[0]);
            EXPECT_VEC3_NEAR(dual.normals[0], expected, 1e-5f);
        }
    }
}

TEST(SkinningJobs, EightInfluencesMatchTheWeightedSumAndEqualFourMergedOnes) {
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), positive(0.05f, 1.0f);
    // Rotations of at most one radian, so that any two are within 2 radians and their
    // quaternions in one hemisphere: dual-quaternion blending then does not depend on which
    // influence is the pivot (the heaviest, which merging changes).
    std::vector<glm::mat4> skinning;
    for (int k = 0; k < 16; ++k) {
        glm::mat4 m = glm::mat4_cast(glm::angleAxis(std::abs(unit(rng)), glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)))));
        m[3] = glm::vec4(unit(rng), unit(rng), unit(rng), 1.0f);
        skinning.push_back(m);
    }
    std::vector<glm::u16vec4> joints, moreJoints, mergedJoints;
    std::vector<glm::vec4> weights, moreWeights, mergedWeights;
    std::vector<glm::vec3> positions, normals;
    for (int v = 0; v < 200; ++v) {
        // Eight influences on four distinct joints, each joint twice: the same as four
        // influences with the pairs' weights added.
        glm::u16vec4 j;
        for (int i = 0; i < 4; ++i) j[i] = std::uint16_t((v + 3 * i) % 16);
        float raw[8], sum = 0.0f;
        for (float& w : raw) sum += (w = positive(rng));
        joints.push_back(j);
        moreJoints.push_back({j.y, j.z, j.w, j.x});
        weights.push_back(glm::vec4(raw[0], raw[1], raw[2], raw[3]) / sum);
        moreWeights.push_back(glm::vec4(raw[4], raw[5], raw[6], raw[7]) / sum);
        mergedJoints.push_back(j);
        mergedWeights.push_back(glm::vec4(raw[0] + raw[7], raw[1] + raw[4], raw[2] + raw[5], raw[3] + raw[6]) / sum);
        positions.push_back({unit(rng), unit(rng), unit(rng)});
        normals.push_back(glm::normalize(glm::vec3(unit(rng), unit(rng), 2.0f)));
    }
    const Skinned linear = skinLinear(skinning, joints, weights, positions, normals, moreJoints, moreWeights);
    const Skinned merged = skinLinear(skinning, mergedJoints, mergedWeights, positions, normals);
    const Skinned dual = skinDualQuaternion(skinning, joints, weights, positions, normals, moreJoints, moreWeights);
    const Skinned dualMerged = skinDualQuaternion(skinning, mergedJoints, mergedWeights, positions, normals);
    for (std::size_t v = 0; v < positions.size(); ++v) {
        // v' = sum over the 8 influences of w_i M_i v, in double precision.
        glm::dvec3 expected(0.0);
        for (int i = 0; i < 8; ++i) {
            const std::uint16_t joint = i < 4 ? joints[v][i] : moreJoints[v][i - 4];
            const double w = i < 4 ? weights[v][i] : moreWeights[v][i - 4];
            expected += w * glm::dvec3(glm::dmat4(skinning[joint]) * glm::dvec4(glm::dvec3(positions[v]), 1.0));
        }
        EXPECT_VEC3_NEAR(linear.positions[v], glm::vec3(expected), 1e-5f);
        EXPECT_VEC3_NEAR(linear.positions[v], merged.positions[v], 1e-5f);
        EXPECT_VEC3_NEAR(linear.normals[v], merged.normals[v], 1e-5f);
        EXPECT_VEC3_NEAR(dual.positions[v], dualMerged.positions[v], 1e-5f);
        EXPECT_VEC3_NEAR(dual.normals[v], dualMerged.normals[v], 1e-5f);
    }
}

TEST(SkinningJobs, LinearBlendingMatchesTheFormulasInDoublePrecisionForNonRigidMatrices) {
    // Scaled, sheared and (one in four) mirrored matrices, 4 influences, 203 vertices: whole
    // blocks of 8 and a remainder. v' = sum w_i M_i v, and n' the inverse transpose of the
    // blended matrix times n, normalised, both computed here in double precision.
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), positive(0.05f, 1.0f);
    std::vector<glm::mat4> skinning;
    for (int k = 0; k < 12; ++k) {
        glm::mat4 m = randomRigid(rng);
        glm::mat4 shear(1.0f);
        shear[1][0] = 0.3f * unit(rng);
        shear[2][1] = 0.3f * unit(rng);
        const float mirror = k % 4 == 0 ? -1.0f : 1.0f;
        skinning.push_back(m * glm::scale(glm::mat4(1.0f), glm::vec3(mirror * (1.0f + 0.5f * unit(rng)), 1.0f + 0.5f * unit(rng), 1.0f)) * shear);
    }
    std::vector<glm::u16vec4> joints;
    std::vector<glm::vec4> weights;
    std::vector<glm::vec3> positions, normals;
    for (int v = 0; v < 203; ++v) {
        glm::u16vec4 j;
        for (int i = 0; i < 4; ++i) j[i] = std::uint16_t(rng() % skinning.size());
        // A mirrored joint alone, or unmirrored ones only, so that blends stay invertible.
        if (j.x % 4 == 0) j = glm::u16vec4(j.x);
        else
            for (int i = 0; i < 4; ++i)
                if (j[i] % 4 == 0) j[i] = std::uint16_t(j[i] + 1);
        glm::vec4 w(positive(rng), positive(rng), positive(rng), positive(rng));
        joints.push_back(j);
        weights.push_back(w / (w.x + w.y + w.z + w.w));
        positions.push_back({unit(rng), unit(rng), unit(rng)});
        normals.push_back(glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + glm::vec3(0.0f, 0.0f, 2.0f)));
    }
    const Skinned linear = skinLinear(skinning, joints, weights, positions, normals);
    for (std::size_t v = 0; v < positions.size(); ++v) {
        glm::dmat4 blended(0.0);
        for (int i = 0; i < 4; ++i) blended += double(weights[v][i]) * glm::dmat4(skinning[joints[v][i]]);
        const glm::dvec3 position(blended * glm::dvec4(glm::dvec3(positions[v]), 1.0));
        const glm::dmat3 linearPart(blended);
        // (A mirror turns the cofactors against the inverse transpose; the job turns them back.)
        const glm::dvec3 normal = glm::normalize(glm::transpose(glm::inverse(linearPart)) * glm::dvec3(normals[v]));
        EXPECT_VEC3_NEAR(linear.positions[v], glm::vec3(position), 1e-5f);
        EXPECT_VEC3_NEAR(linear.normals[v], glm::vec3(normal), 1e-4f);
    }
}

TEST(SkinningJobs, RefuseInconsistentInputsAndLeaveTheOutputs) {
    const std::vector<glm::mat4> skinning{glm::mat4(1.0f), glm::mat4(1.0f)};
    std::vector<DualQuaternion> rigid(2);
    std::vector<glm::mat3> stretch(2);
    const std::vector<glm::u16vec4> joints{{0, 1, 0, 0}}, past{{0, 2, 0, 0}};
    const std::vector<glm::vec4> weights{{0.5f, 0.5f, 0, 0}};
    const std::vector<glm::vec3> positions{{1, 2, 3}}, normals{{0, 0, 1}};
    std::vector<glm::vec3> out{glm::vec3(7.0f)}, outNormals{glm::vec3(7.0f)};
    std::vector<glm::u16vec4> twoMore(2);
    std::vector<glm::vec4> twoMoreWeights(2);
    for (const auto& [j, more, moreWeights] : {std::tuple(past, std::span<const glm::u16vec4>(), std::span<const glm::vec4>()),
                                               std::tuple(joints, std::span<const glm::u16vec4>(twoMore), std::span<const glm::vec4>(twoMoreWeights))}) {
        EXPECT_FALSE((SkinningJob{skinning, j, weights, positions, normals, out, outNormals, more, moreWeights}.run()));
        EXPECT_FALSE((DualQuaternionSkinningJob{rigid, stretch, j, weights, positions, normals, out, outNormals, more, moreWeights}.run()));
    }
    EXPECT_FALSE((DualQuaternionSkinningJob{rigid, std::span<const glm::mat3>(stretch).first(1), joints, weights, positions, normals, out, outNormals}.run()));
    EXPECT_FALSE((DualQuaternionSkinningJob{rigid, stretch, joints, weights, positions, normals, out, {}}.run()));
    glm::mat4 broken(1.0f);
    broken[3][0] = std::nanf("");
    const std::vector<glm::mat4> nan{glm::mat4(1.0f), broken};
    EXPECT_FALSE((DualQuaternionPaletteJob{nan, rigid, stretch}.run()));
    EXPECT_FALSE((DualQuaternionPaletteJob{skinning, std::span<DualQuaternion>(rigid).first(1), stretch}.run()));
    EXPECT_EQ(out[0], glm::vec3(7.0f));
    EXPECT_EQ(outNormals[0], glm::vec3(7.0f));
    EXPECT_EQ(rigid[1].real, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST(CharacterImport, ASecondSetOfInfluencesIsReadAndRenormalisedWithTheFirst) {
    const CharacterAsset eight = importGltf(character_test::dataFile("variants/eight_influences.gltf"));
    const CharacterAsset unused = importGltf(character_test::dataFile("variants/unused_second_influences.gltf"));
    ASSERT_EQ(eight.meshes.size(), 1u);
    EXPECT_EQ(eight.meshes[0].moreJoints.size(), eight.meshes[0].positions.size());
    EXPECT_TRUE(unused.meshes[0].moreJoints.empty()) << "a second set of zero weights takes the 4-influence path";
    const auto geometry = [](const std::string& file, const std::string& skinning) {
        return character_test::createCharacter(R"({"type": "character", "file": ")" + file + R"(", "skinning": ")" + skinning + "\"}");
    };
    for (const char* skinning : {"linear", "dual_quaternion"}) {
        const auto expected = geometry("SimpleSkin/SimpleSkin.gltf", skinning), split = geometry("variants/eight_influences.gltf", skinning);
        for (double time : {0.0, 1.7, 3.1}) {
            const auto a = expected->evaluate(time)->triangles()->positions, b = split->evaluate(time)->triangles()->positions;
            ASSERT_EQ(a.size(), b.size());
            for (std::size_t v = 0; v < a.size(); ++v) EXPECT_VEC3_NEAR(b[v], a[v], 1e-6f);
        }
    }
    try {
        importGltf(character_test::dataFile("broken/joint_1_past_skin.gltf"));
        ADD_FAILURE() << "a JOINTS_1 index past the skin must be refused";
    } catch (const engine::Error& e) {
        EXPECT_NE(std::string(e.what()).find("JOINTS_1: vertex 3 names joint 2, past the skin's 2 joints"), std::string::npos) << e.what();
    }
}

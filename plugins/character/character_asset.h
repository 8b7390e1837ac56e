#pragma once

// The runtime data of a character, as the importers (gltf_import.h) build it and the animation
// jobs (animation_jobs.h) read it: flat arrays indexed by joint, with every parent before its
// children, so that one forward pass over the joints is the whole hierarchy (no recursion, no
// pointers). Nothing here allocates once built.

#include <engine/math.h>

#include <cstdint>
#include <string>
#include <vector>

namespace character {

// A joint's transform relative to its parent: translation, rotation, scale, applied as
// T * R * S (the glTF convention).
struct JointTransform {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // unit; glm order (w, x, y, z)
    glm::vec3 scale{1.0f};

    bool operator==(const JointTransform&) const = default;
};

glm::mat4 toMatrix(const JointTransform& transform);

// Every node of the file's scene is a joint (skin joints, mesh nodes and plain groups alike), so
// that animation channels and meshes can refer to any node by one index.
struct Skeleton {
    std::vector<std::string> names;     // the node's name, or "node <i>" when it has none
    std::vector<int> parents;           // parents[j] < j; -1 for a root
    std::vector<JointTransform> rest;   // the node's own transform in the file

    std::size_t size() const { return parents.size(); }
};

enum class Interpolation { Step, Linear, CubicSpline };
enum class ChannelTarget { Translation, Rotation, Scale };

// One animated property of one joint. Its keys are times[firstKey .. firstKey + keyCount) and
// values[firstValue ..): one value per key, or three (in-tangent, value, out-tangent) for
// CubicSpline. Vectors use xyz of the vec4; rotations store (x, y, z, w).
struct Channel {
    std::uint32_t joint = 0;
    ChannelTarget target = ChannelTarget::Translation;
    Interpolation interpolation = Interpolation::Linear;
    std::uint32_t firstKey = 0;
    std::uint32_t keyCount = 0;
    std::uint32_t firstValue = 0;
};

// The morph target weights of one node's mesh: `count` weights per key (three times as many
// for CubicSpline: all in-tangents, all values, all out-tangents), in Clip::weights from
// firstValue on; keys in Clip::times as for Channel.
struct WeightChannel {
    std::uint32_t joint = 0;
    Interpolation interpolation = Interpolation::Linear;
    std::uint32_t firstKey = 0;
    std::uint32_t keyCount = 0;
    std::uint32_t firstValue = 0;
    std::uint32_t count = 0;
};

// A named animation. Times are seconds in the file's time line; the clip plays from start to
// end (the earliest and latest key of any channel).
struct Clip {
    std::string name;
    float start = 0.0f;
    float end = 0.0f;
    std::vector<Channel> channels;
    std::vector<float> times;
    std::vector<glm::vec4> values;
    std::vector<WeightChannel> weightChannels;
    std::vector<float> weights;

    float duration() const { return end - start; }
};

// Morph targets of a mesh, applied before skinning: vertex v of target t moves by
// positionDeltas[t * vertices + v] times the target's weight (normals likewise, renormalised).
struct MorphTargets {
    std::uint32_t count = 0;
    std::vector<glm::vec3> positionDeltas;  // count * vertices, one target after the other
    std::vector<glm::vec3> normalDeltas;    // empty, or as positionDeltas
    std::vector<float> defaultWeights;      // count: the mesh's weights, where no clip animates them
    std::uint32_t joint = 0;                // the mesh's node, whose weight channels animate them
};

// One glTF mesh primitive, ready to skin. Each vertex has 4 influences, or 8 when the file
// gives a second set: indices into the palette and weights that together sum to 1. palette[k] is a skeleton joint; its model transform times
// inverseBind[k] maps the bind-pose vertex to the posed one. A mesh without a skin, and the
// vertices of a skinned mesh whose weights are all zero, follow the mesh's own node: the
// importer gives them a palette entry for that node (with an identity inverse bind matrix).
struct SkinnedMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // empty or one per position
    std::vector<glm::vec2> uvs;      // empty or one per position
    std::vector<std::uint32_t> indices;
    std::vector<glm::u16vec4> joints;  // into palette
    std::vector<glm::vec4> weights;
    std::vector<glm::u16vec4> moreJoints;  // empty, or influences 5 to 8 (JOINTS_1, WEIGHTS_1)
    std::vector<glm::vec4> moreWeights;
    std::vector<std::uint32_t> palette;  // skeleton joints
    std::vector<glm::mat4> inverseBind;  // one per palette entry
    std::uint32_t materialSlot = 0;
    MorphTargets morph;
};

// A material as the file describes it, mapped onto the engine's "diffuse" material.
// baseColorTexture is the glTF texture whose image multiplies baseColor, or -1.
struct MaterialDescription {
    std::string name;
    glm::vec3 baseColor{1.0f};
    int baseColorTexture = -1;
};

struct CharacterAsset {
    Skeleton skeleton;
    std::vector<SkinnedMesh> meshes;
    std::vector<Clip> clips;
    std::vector<MaterialDescription> materials;  // by SkinnedMesh::materialSlot

    // The clip called `name`, or the clip of that index if `name` is a number; -1 if none.
    int findClip(const std::string& name) const;
    std::size_t vertexCount() const;
};

}  // namespace character

// The "character" plugin: a skinned, animated glTF 2.0 character, or a BVH motion capture drawn as
// bones, as a deforming triangle mesh.
//
//   {"type": "character", "file": "CesiumMan.gltf", "animation": "0", "speed": 1, "loop": true}
//   {"type": "character", "file": "Fox.glb", "animation": "Walk", "blend_with": "Run", "blend": 0.5}
//   {"type": "character", "file": "Fox.glb", "animation": "Walk", "blend_with": "Run", "crossfade": [1, 0.5]}
//   {"type": "character", "file": "131_01.bvh", "bvh_unit": 0.056444}
//   {"type": "character", "file": "RiggedFigure.glb", "motion": "131_01.bvh", "joint_map": "cmu-131.json"}
//   {"type": "character", "file": "CesiumMan.gltf", "subdivision": {"level": 2}}
//   {"type": "character", "file": "Fox.glb", "skinning": "dual_quaternion"}
//   {"type": "character", "file": "Fox.glb", "animation": "Walk",
//    "layers": [{"animation": "Survey", "weight": 0.5, "mode": "additive", "mask": ["b_Neck_04"]}]}
//   {"type": "character", "file": "Fox.glb", "travel": [0, 0, 150],
//    "foot_planting": {"ground": {"type": "terrain.fractal", ...}, "legs": [{"hip": ..., "knee": ..., "ankle": ...}]}}
//
// Every evaluation samples the clip(s), blends, applies the layers and runs forward kinematics
// (planting the feet on the ground, foot_planting.h, when asked). Characters skinned linearly
// by at most 4 influences, without morph targets or subdivision, give a SkinnedShape
// (skinned_shape.h), which skins its triangles when a backend asks and offers the viewer its
// palette to skin on the GPU (engine::RasterSkin); the others are skinned here on the CPU. All
// shapes of one character share a topology id, so the Embree backend refits its BVH from frame
// to frame and the viewer re-uploads only the palette (or the positions and normals).
// Keys: docs/scene-format.md; the whole pipeline: docs/characters.md.

#include "animation_jobs.h"
#include "bvh_import.h"
#include "character_layers.h"
#include "gltf_import.h"
#include "gltf_texture.h"
#include "planting_keys.h"
#include "retarget.h"
#include "skinned_shape.h"

#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/material.h>
#include <engine/plugin.h>
#include <engine/properties.h>

#include <subdivision/subdivision.h>

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace character {

namespace {

enum class SkinningMethod { Linear, DualQuaternion };

// Which clips play, how they mix, and how the pose deforms the meshes.
struct Motion {
    int clip = -1;  // -1: the rest pose
    Playback playback;
    int blendClip = -1;  // -1: no blend
    float blend = 0.5f;  // weight of blendClip
    bool synchronise = true;
    std::optional<std::pair<double, double>> crossFade;  // start, duration (seconds)
    SkinningMethod skinning = SkinningMethod::Linear;
    glm::vec3 travel{0.0f};  // the root's velocity, model units per second
};

// The clips at one scene time: which clip times to sample and the weight of the second.
struct MotionSample {
    float timeA = 0.0f;
    float timeB = 0.0f;
    float beta = 0.0f;  // weight of Motion::blendClip
};

class CharacterGeometry final : public engine::Geometry {
public:
    CharacterGeometry(CharacterAsset asset, Motion motion, std::vector<Layer> layers,
                      std::vector<std::shared_ptr<const engine::Material>> materials, std::optional<FootPlanting> planting,
                      const engine::Properties& properties)
        : asset_(std::move(asset)), motion_(motion), layers_(std::move(layers), asset_.skeleton.size()), materials_(std::move(materials)),
          planting_(std::move(planting)),
          topologyId_(engine::newTopologyId()) {
        const std::size_t joints = asset_.skeleton.size();
        if (planting_) planted_.resize(joints);
        poseA_.resize(joints);
        poseB_.resize(joints);
        pose_.resize(joints);
        models_.resize(joints);
        std::size_t paletteSize = 0, morphTargets = 0, morphedVertices = 0;
        bool normals = true, uvs = true;
        for (const SkinnedMesh& mesh : asset_.meshes) {
            paletteSize = std::max(paletteSize, mesh.palette.size());
            normals = normals && !mesh.normals.empty();
            uvs = uvs && !mesh.uvs.empty();
            if (mesh.morph.count > 0) {
                morphTargets = std::max(morphTargets, std::size_t(mesh.morph.count));
                morphedVertices = std::max(morphedVertices, mesh.positions.size());
            }
        }
        skinning_.resize(paletteSize);
        if (motion_.skinning == SkinningMethod::DualQuaternion) {
            rigid_.resize(paletteSize);
            stretch_.resize(paletteSize);
        }
        weightsA_.resize(morphTargets);
        weightsB_.resize(morphTargets);
        morphedPositions_.resize(morphedVertices);
        morphedNormals_.resize(normals ? morphedVertices : 0);
        // What every frame shares: indices, uvs and face materials of all meshes in one mesh.
        for (const SkinnedMesh& mesh : asset_.meshes) {
            const auto base = std::uint32_t(template_.positions.size());
            template_.positions.insert(template_.positions.end(), mesh.positions.begin(), mesh.positions.end());
            if (normals) template_.normals.insert(template_.normals.end(), mesh.normals.begin(), mesh.normals.end());
            if (uvs) template_.uvs.insert(template_.uvs.end(), mesh.uvs.begin(), mesh.uvs.end());
            for (std::uint32_t index : mesh.indices) template_.indices.push_back(base + index);
            template_.faceMaterials.insert(template_.faceMaterials.end(), mesh.indices.size() / 3, mesh.materialSlot);
        }
        // The skinned meshes as the cage of a subdivision surface, refined after skinning.
        if (const std::optional<subdivision::Settings> settings = subdivision::readSettings(properties)) {
            const subdivision::Cage cage = subdivision::cageFromTriangles(template_);
            subdivision::checkRefinedSize(properties, *settings, cage);
            subdivider_.emplace(cage, settings->level, settings->surface);
        }
        // The GPU skins linearly; a subdivided character is refined here after skinning.
        if (!subdivider_ && motion_.skinning == SkinningMethod::Linear) skin_ = CharacterSkin::make(asset_, template_);
    }

    bool isAnimated() const override {
        const auto animated = [this](int clip) {
            return clip >= 0 && !(asset_.clips[std::size_t(clip)].channels.empty() && asset_.clips[std::size_t(clip)].weightChannels.empty());
        };
        return animated(motion_.clip) || animated(motion_.blendClip) || layers_.animates(asset_) || motion_.travel != glm::vec3(0.0f);
    }

    std::shared_ptr<const engine::Shape> evaluate(double time) const override {
        const MotionSample sample = motionAt(time);
        computePose(sample);
        layers_.apply(asset_, time, motion_.playback, pose_);
        const glm::mat4 root = glm::translate(glm::mat4(1.0f), float(time) * motion_.travel);
        if (planting_) FootPlantingJob{&asset_.skeleton, planting_->legs, planting_->ground, root, pose_, planted_, models_}.run();
        else LocalToModelJob{&asset_.skeleton, pose_, root, models_}.run();
        // Skinned when a backend asks for triangles, or by a rasterizer on the GPU.
        if (skin_) return withMaterials(skin_->pose(asset_, models_, topologyId_));
        engine::TriangleMesh mesh = template_;
        const bool normals = !mesh.normals.empty();
        std::size_t offset = 0;
        for (const SkinnedMesh& part : asset_.meshes) {
            const std::size_t n = part.positions.size();
            std::span<const glm::vec3> positions = part.positions, partNormals;
            if (normals) partNormals = part.normals;
            if (part.morph.count > 0) {
                const std::span<glm::vec3> morphed(morphedPositions_.data(), n);
                const std::span<glm::vec3> morphedNormals = normals ? std::span<glm::vec3>(morphedNormals_.data(), n) : std::span<glm::vec3>();
                MorphJob{&part.morph, morphWeights(part.morph, sample), positions, partNormals, morphed, morphedNormals}.run();
                positions = morphed;
                partNormals = morphedNormals;
            }
            skin(part, positions, partNormals, std::span<glm::vec3>(mesh.positions).subspan(offset, n),
                 normals ? std::span<glm::vec3>(mesh.normals).subspan(offset, n) : std::span<glm::vec3>());
            offset += n;
        }
        if (subdivider_) {
            engine::TriangleMesh refined = subdivider_->mesh();
            subdivider_->evaluate(mesh.positions, refined);
            mesh = std::move(refined);
        }
        return withMaterials(std::make_shared<engine::MeshShape>(std::move(mesh), topologyId_));
    }

private:
    std::shared_ptr<const engine::Shape> withMaterials(std::shared_ptr<engine::Shape> shape) const {
        shape->materials = materials_;
        for (const MaterialDescription& material : asset_.materials) shape->materialNames.push_back(material.name);
        return shape;
    }

    MotionSample motionAt(double time) const {
        const Motion& m = motion_;
        if (m.clip < 0) return {};
        const Clip& a = asset_.clips[std::size_t(m.clip)];
        if (m.blendClip < 0) return {clipTime(a, time, m.playback)};
        const Clip& b = asset_.clips[std::size_t(m.blendClip)];
        const float beta = m.crossFade ? crossFadeWeight(time, m.crossFade->first, m.crossFade->second) : m.blend;
        if (m.synchronise && !m.crossFade && m.playback.loop) {
            const auto [ta, tb] = synchronisedClipTimes(a, b, beta, time, m.playback.speed);
            return {ta, tb, beta};
        }
        return {clipTime(a, time, m.playback), clipTime(b, time, m.playback), beta};
    }

    // Skins one mesh in the current pose (models_) by the motion's method.
    void skin(const SkinnedMesh& part, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
              std::span<glm::vec3> outPositions, std::span<glm::vec3> outNormals) const {
        const std::span<glm::mat4> skinning(skinning_.data(), part.palette.size());
        computeSkinningMatrices(part, models_, skinning);
        bool done = false;  // the importer guarantees consistent data
        if (motion_.skinning == SkinningMethod::DualQuaternion) {
            const std::span<DualQuaternion> rigid(rigid_.data(), skinning.size());
            const std::span<glm::mat3> stretch(stretch_.data(), skinning.size());
            done = DualQuaternionPaletteJob{skinning, rigid, stretch}.run() &&
                   DualQuaternionSkinningJob{rigid, stretch, part.joints, part.weights, positions, normals, outPositions, outNormals, part.moreJoints, part.moreWeights}.run();
        } else {
            done = SkinningJob{skinning, part.joints, part.weights, positions, normals, outPositions, outNormals, part.moreJoints, part.moreWeights}.run();
        }
        if (!done) throw engine::Error("character: inconsistent skinning data");
    }

    // The local pose of the sample, in pose_.
    void computePose(const MotionSample& sample) const {
        const Motion& m = motion_;
        if (m.clip < 0) {
            pose_ = asset_.skeleton.rest;
            return;
        }
        if (m.blendClip < 0) {
            SamplingJob{&asset_.clips[std::size_t(m.clip)], sample.timeA, asset_.skeleton.rest, pose_}.run();
            return;
        }
        SamplingJob{&asset_.clips[std::size_t(m.clip)], sample.timeA, asset_.skeleton.rest, poseA_}.run();
        SamplingJob{&asset_.clips[std::size_t(m.blendClip)], sample.timeB, asset_.skeleton.rest, poseB_}.run();
        const BlendLayer layers[] = {{poseA_, 1.0f - sample.beta}, {poseB_, sample.beta}};
        BlendingJob{layers, asset_.skeleton.rest, pose_}.run();
    }

    // A mesh's morph weights for the sample, blended like the pose, in weightsA_.
    std::span<const float> morphWeights(const MorphTargets& morph, const MotionSample& sample) const {
        const std::span<float> a(weightsA_.data(), morph.count), b(weightsB_.data(), morph.count);
        const Clip* clipA = motion_.clip >= 0 ? &asset_.clips[std::size_t(motion_.clip)] : nullptr;
        MorphWeightsJob{clipA, sample.timeA, morph.joint, morph.defaultWeights, a}.run();
        if (motion_.blendClip >= 0 && sample.beta > 0.0f) {
            MorphWeightsJob{&asset_.clips[std::size_t(motion_.blendClip)], sample.timeB, morph.joint, morph.defaultWeights, b}.run();
            for (std::uint32_t t = 0; t < morph.count; ++t) a[t] = (1.0f - sample.beta) * a[t] + sample.beta * b[t];
        }
        return a;
    }

    CharacterAsset asset_;
    Motion motion_;
    LayerStack layers_;
    std::vector<std::shared_ptr<const engine::Material>> materials_;
    std::optional<FootPlanting> planting_;
    std::uint64_t topologyId_;
    engine::TriangleMesh template_;
    std::shared_ptr<const CharacterSkin> skin_;  // null: morphed and skinned on the CPU here
    std::optional<subdivision::Subdivider> subdivider_;  // set with a "subdivision" key
    // Scratch buffers of evaluate(), sized once: Geometry::evaluate is called from one thread.
    mutable std::vector<JointTransform> poseA_, poseB_, pose_, planted_;
    mutable std::vector<glm::mat4> models_;
    mutable std::vector<glm::mat4> skinning_;
    mutable std::vector<DualQuaternion> rigid_;  // dual-quaternion skinning's palette
    mutable std::vector<glm::mat3> stretch_;
    mutable std::vector<float> weightsA_, weightsB_;
    mutable std::vector<glm::vec3> morphedPositions_, morphedNormals_;
};

std::string clipList(const CharacterAsset& asset) {
    std::string list;
    for (std::size_t i = 0; i < asset.clips.size(); ++i) list += (i ? ", \"" : "\"") + asset.clips[i].name + "\"";
    return list.empty() ? "none" : list;
}

// A clip key: a clip's name, or its index as a number or a string.
int clipIndex(const engine::Properties& properties, const std::string& key, const CharacterAsset& asset, const std::string& file) {
    const engine::Value* value = properties.getValue(key);
    if (value->isNumber()) {
        const double index = value->asNumber();
        if (index >= 0.0 && index < double(asset.clips.size()) && index == std::floor(index)) return int(index);
        std::ostringstream text;
        text << "no clip " << index << " in " << file << "; its clips: " << clipList(asset);
        throw properties.error(key, text.str());
    }
    if (!value->isString()) throw properties.error(key, "expected a clip name or index");
    const int clip = asset.findClip(value->asString());
    if (clip < 0) throw properties.error(key, "no clip \"" + value->asString() + "\" in " + file + "; its clips: " + clipList(asset));
    return clip;
}

// Each material a "diffuse" one; a base colour texture is a "gltf_texture" of the file.
std::vector<std::shared_ptr<const engine::Material>> createMaterials(const CharacterAsset& asset, const std::filesystem::path& file,
                                                                     const engine::Properties& properties, engine::HostServices& services) {
    const engine::Value* fileValue = properties.getValue("file");
    const engine::FileLoc loc = fileValue ? fileValue->loc() : properties.loc();
    std::vector<std::shared_ptr<const engine::Material>> materials;
    for (const MaterialDescription& description : asset.materials) {
        const glm::vec3& c = description.baseColor;
        engine::Value albedo = engine::Value::makeArray(
            {engine::Value::makeNumber(c.r, loc), engine::Value::makeNumber(c.g, loc), engine::Value::makeNumber(c.b, loc)}, loc);
        if (description.baseColorTexture >= 0) {
            engine::Value texture = engine::Value::makeObject(loc);
            texture.set("type", engine::Value::makeString("gltf_texture", loc), loc);
            texture.set("file", engine::Value::makeString(std::filesystem::absolute(file).string(), loc), loc);
            texture.set("texture", engine::Value::makeNumber(description.baseColorTexture, loc), loc);
            texture.set("factor", std::move(albedo), loc);
            albedo = std::move(texture);
        }
        const engine::Properties parameters =
            engine::Properties(engine::Value::makeObject(loc), properties.keyPath("file") + "#" + description.name, properties.baseDir())
                .with("albedo", std::move(albedo));
        materials.push_back(services.create<engine::Material>("diffuse", parameters));
    }
    return materials;
}

// A mesh for a skeleton without one (a BVH file): a diamond-shaped bone from each joint to each
// of its children, bound rigidly to the joint, of width three tenths of its length.
void addBoneMeshes(CharacterAsset& asset) {
    const Skeleton& skeleton = asset.skeleton;
    std::vector<glm::mat4> rest(skeleton.size());
    LocalToModelJob{&skeleton, skeleton.rest, glm::mat4(1.0f), rest}.run();
    SkinnedMesh bones;
    for (std::size_t child = 0; child < skeleton.size(); ++child) {
        const int parent = skeleton.parents[child];
        if (parent < 0) continue;
        const glm::vec3 head(rest[std::size_t(parent)][3]), tail(rest[child][3]);
        const float length = glm::length(tail - head);
        if (!(length > 0.0f)) continue;
        const glm::vec3 along = (tail - head) / length;
        const glm::vec3 side = glm::normalize(glm::abs(along.y) < 0.9f ? glm::cross(along, glm::vec3(0, 1, 0)) : glm::cross(along, glm::vec3(1, 0, 0)));
        const glm::vec3 up = glm::cross(side, along), waist = head + 0.2f * length * along;
        const float r = 0.15f * length;
        const auto base = std::uint32_t(bones.positions.size());
        bones.positions.insert(bones.positions.end(), {head, waist + r * side, waist + r * up, waist - r * side, waist - r * up, tail});
        for (std::uint32_t k = 0; k < 4; ++k) {
            const std::uint32_t a = base + 1 + k, b = base + 1 + (k + 1) % 4;
            bones.indices.insert(bones.indices.end(), {base, b, a, a, b, base + 5});
        }
        const auto slot = std::uint16_t(bones.palette.size());
        bones.palette.push_back(std::uint32_t(parent));
        bones.inverseBind.push_back(glm::inverse(rest[std::size_t(parent)]));
        bones.joints.insert(bones.joints.end(), 6, glm::u16vec4(slot, 0, 0, 0));
        bones.weights.insert(bones.weights.end(), 6, glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
    }
    asset.materials.push_back({"bones", glm::vec3(0.8f)});
    asset.meshes.push_back(std::move(bones));
}

std::string lowercase(std::string text) {
    for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

// "motion" and "joint_map": the BVH capture retargeted onto the glTF skeleton, added as a clip
// named after the capture file. Returns its index.
int addRetargetedMotion(CharacterAsset& asset, const engine::Properties& properties, const std::filesystem::path& file, float metresPerUnit) {
    const std::filesystem::path motionFile = properties.getPath("motion");
    if (lowercase(motionFile.extension().string()) != ".bvh") throw properties.error("motion", motionFile.string() + ": expected a .bvh motion capture");
    const std::filesystem::path mapFile = properties.getPath("joint_map");
    CharacterAsset capture;
    try {
        capture = importBvh(motionFile, metresPerUnit);
    } catch (const engine::Error& e) {
        throw properties.error("motion", e.what());
    }
    std::vector<JointPair> pairs;
    try {
        pairs = resolveJointMap(readJointMap(mapFile), capture.skeleton, motionFile.filename().string(), asset.skeleton, file.filename().string());
    } catch (const engine::Error& e) {
        throw properties.error("joint_map", e.what());
    }
    Retargeting retargeting;
    try {
        retargeting = alignRestPoses(capture.skeleton, asset.skeleton, std::move(pairs));
    } catch (const engine::Error& e) {
        throw properties.error("joint_map", mapFile.string() + ": " + e.what());
    }
    asset.clips.push_back(retargetClip(retargeting, capture.skeleton, capture.clips.front(), asset.skeleton, motionFile.stem().string()));
    return int(asset.clips.size()) - 1;
}

std::shared_ptr<engine::Geometry> createCharacter(const engine::Properties& properties, engine::HostServices& services) {
    const std::filesystem::path file = properties.getPath("file");
    const bool bvh = lowercase(file.extension().string()) == ".bvh";
    const bool retargeted = properties.has("motion");
    const float metresPerUnit = bvh || retargeted ? properties.get<float>("bvh_unit", kCmuMetresPerUnit, engine::Range::positive()) : 1.0f;
    CharacterAsset asset;
    try {
        asset = bvh ? importBvh(file, metresPerUnit) : importGltf(file);
        if (bvh) addBoneMeshes(asset);
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw properties.error("file", e.what());
    }
    if (asset.meshes.empty()) throw properties.error("file", file.string() + " has no mesh");
    int retargetedClip = -1;
    if (retargeted) {
        if (bvh) throw properties.error("motion", "retargets a capture onto a glTF character; a .bvh \"file\" plays its own capture");
        retargetedClip = addRetargetedMotion(asset, properties, file, metresPerUnit);
    }
    Motion motion;
    if (properties.has("animation")) motion.clip = clipIndex(properties, "animation", asset, file.string());
    else if (retargetedClip >= 0) motion.clip = retargetedClip;
    else if (!asset.clips.empty()) motion.clip = 0;
    motion.playback.speed = properties.get<float>("speed", 1.0f, engine::Range{-1000.0, 1000.0});
    motion.playback.loop = properties.get<bool>("loop", true);
    motion.travel = properties.get<glm::vec3>("travel", glm::vec3(0.0f), engine::Range{-1e4, 1e4});
    if (properties.has("blend_with")) {
        if (motion.clip < 0) throw properties.error("blend_with", "needs an animation to blend with");
        motion.blendClip = clipIndex(properties, "blend_with", asset, file.string());
        motion.blend = properties.get<float>("blend", 0.5f, engine::Range::unit());
        motion.synchronise = properties.get<bool>("sync", true);
        if (const auto fade = properties.getOptional<glm::vec2>("crossfade")) {
            if (properties.has("blend")) throw properties.error("crossfade", "\"crossfade\" sets the blend weight over time: give it or \"blend\", not both");
            if (!(fade->y >= 0.0f)) throw properties.error("crossfade", "the duration (second number) must be >= 0");
            motion.crossFade = std::pair<double, double>(fade->x, fade->y);
        }
    }
    if (properties.getEnum("skinning", "linear", {"linear", "dual_quaternion"}) == "dual_quaternion")
        motion.skinning = SkinningMethod::DualQuaternion;
    std::vector<Layer> layers = parseLayers(properties, asset, file.string(), &clipIndex);
    std::optional<FootPlanting> planting = readFootPlanting(properties, services, asset.skeleton);
    auto materials = createMaterials(asset, file, properties, services);
    try {
        return std::make_shared<CharacterGeometry>(std::move(asset), motion, std::move(layers), std::move(materials), std::move(planting),
                                                   properties);
    } catch (const engine::SceneError&) {
        throw;
    } catch (const engine::Error& e) {
        throw properties.error("subdivision", e.what());  // the Subdivider's refusal of the cage
    }
}

void registerTypes(engine::Registrar& registrar) {
    registrar.uses<engine::RasterSkin>();  // SkinnedShape
    registrar.add<engine::Geometry>(
        "character", "a skinned, animated glTF 2.0 character or BVH skeleton {file, animation, speed, loop, blend_with, blend, sync, crossfade, layers, skinning, bvh_unit, motion, joint_map, subdivision, travel, foot_planting}",
        &createCharacter);
    registrar.add<engine::Texture>("gltf_texture", "a glTF file's texture times a colour, with its sampler's wrap modes {file, texture, factor}",
                                   &createGltfTexture);
    registrar.uses<engine::Ground>();  // foot_planting's ground
}

}  // namespace

}  // namespace character

ENGINE_PLUGIN("character", "Skinned, animated glTF 2.0 characters and BVH motion capture", character::registerTypes)

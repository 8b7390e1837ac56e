#include "skinned_shape.h"

#include "animation_jobs.h"

#include <engine/error.h>

namespace character {

std::shared_ptr<const CharacterSkin> CharacterSkin::make(const CharacterAsset& asset, const engine::TriangleMesh& joined) {
    // Morph targets and influences past the fourth are skinned on the CPU.
    for (const SkinnedMesh& mesh : asset.meshes)
        if (mesh.morph.count > 0 || !mesh.moreJoints.empty()) return nullptr;
    auto rest = std::make_shared<engine::SkinnedMeshRest>();
    rest->mesh = joined;
    auto skin = std::make_shared<CharacterSkin>();
    skin->parents = asset.skeleton.parents;
    for (const SkinnedMesh& mesh : asset.meshes) {
        const auto first = std::uint16_t(rest->paletteSize);
        rest->paletteSize += mesh.palette.size();
        if (rest->paletteSize > 0xFFFF) return nullptr;  // past 16-bit joint indices: the CPU path
        skin->influenceBounds.resize(rest->paletteSize);
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            const glm::u16vec4 joints = mesh.joints[v] + glm::u16vec4(first);
            rest->joints.push_back(joints);
            rest->weights.push_back(mesh.weights[v]);
            for (int i = 0; i < 4; ++i)
                if (mesh.weights[v][i] > 0.0f) skin->influenceBounds[joints[i]].extend(mesh.positions[v]);
        }
    }
    skin->rest = std::move(rest);
    return skin;
}

std::shared_ptr<engine::Shape> CharacterSkin::pose(const CharacterAsset& asset, std::span<const glm::mat4> models, std::uint64_t topologyId) const {
    std::vector<glm::mat4> palette(rest->paletteSize);
    std::size_t first = 0;
    for (const SkinnedMesh& mesh : asset.meshes) {
        computeSkinningMatrices(mesh, models, std::span<glm::mat4>(palette).subspan(first, mesh.palette.size()));
        first += mesh.palette.size();
    }
    std::vector<glm::vec3> joints(models.size());
    for (std::size_t j = 0; j < models.size(); ++j) joints[j] = glm::vec3(models[j][3]);
    return std::make_shared<SkinnedShape>(shared_from_this(), std::move(palette), std::move(joints), topologyId);
}

SkinnedShape::SkinnedShape(std::shared_ptr<const CharacterSkin> skin, std::vector<glm::mat4> palette, std::vector<glm::vec3> joints,
                           std::uint64_t topologyId)
    : skin_(std::move(skin)), palette_(std::move(palette)), joints_(std::move(joints)), topologyId_(topologyId) {
    for (std::size_t k = 0; k < palette_.size(); ++k)
        if (!skin_->influenceBounds[k].empty()) bounds_.extend(skin_->influenceBounds[k].transformed(palette_[k]));
}

const engine::TriangleMesh* SkinnedShape::triangles() const {
    std::call_once(skinned_, [this] {
        const engine::SkinnedMeshRest& rest = *skin_->rest;
        mesh_ = rest.mesh;
        const SkinningJob job{palette_, rest.joints, rest.weights, rest.mesh.positions, rest.mesh.normals, mesh_.positions, mesh_.normals};
        if (!job.run()) throw engine::Error("character: inconsistent skinning data");  // CharacterSkin::make guarantees it
    });
    return &mesh_;
}

}  // namespace character

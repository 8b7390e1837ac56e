#pragma once

// A character's posed shape for backends that can skin on the GPU (engine::RasterSkin): it
// carries the frame's skinning palette and skeleton, and skins its triangles on the CPU only
// when a backend asks for them (the Embree renderer, or a viewer without GPU skinning), by the
// very SkinningJob the plugin always ran. A rasterizer that skins in its vertex shader thus
// costs the CPU only the pose and the palette per frame.

#include "character_asset.h"

#include <engine/geometry.h>
#include <engine/raster.h>

#include <memory>
#include <mutex>
#include <span>
#include <vector>

namespace character {

// What every posed shape of one character shares: the meshes joined into one rest mesh with one
// palette (each mesh's palette entries in turn), and the bind-space bounds of the vertices each
// palette entry moves, from which a pose's bounds follow without skinning.
struct CharacterSkin : std::enable_shared_from_this<CharacterSkin> {
    std::shared_ptr<const engine::SkinnedMeshRest> rest;
    std::vector<engine::Bounds3> influenceBounds;  // by palette entry; empty for entries no vertex uses
    std::vector<int> parents;                      // the skeleton's, for the overlay

    // The skin of the asset's meshes joined in order, whose rest mesh is `joined` (their
    // positions, normals, uvs, indices and face materials in that order). Null when a mesh has
    // morph targets (the geometry then morphs and skins on the CPU itself).
    static std::shared_ptr<const CharacterSkin> make(const CharacterAsset& asset, const engine::TriangleMesh& joined);

    // The shape of the pose whose model-space joint matrices are `models`.
    std::shared_ptr<engine::Shape> pose(const CharacterAsset& asset, std::span<const glm::mat4> models, std::uint64_t topologyId) const;
};

class SkinnedShape final : public engine::Shape, public engine::RasterSkin {
public:
    SkinnedShape(std::shared_ptr<const CharacterSkin> skin, std::vector<glm::mat4> palette, std::vector<glm::vec3> joints,
                 std::uint64_t topologyId);

    // The union of each palette entry's influence bounds under its matrix: every skinned
    // vertex is a convex combination of points inside them. It holds the triangles, and is
    // close around them (within the spread of a joint's vertices).
    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint64_t topologyId() const override { return topologyId_; }
    // Skinned on first call (thread-safe); the same numbers as the GPU's formula.
    const engine::TriangleMesh* triangles() const override;

    std::shared_ptr<const engine::SkinnedMeshRest> skinRest() const override { return skin_->rest; }
    std::span<const glm::mat4> skinPalette() const override { return palette_; }
    std::span<const glm::vec3> jointPositions() const override { return joints_; }
    std::span<const int> jointParents() const override { return skin_->parents; }

private:
    std::shared_ptr<const CharacterSkin> skin_;
    std::vector<glm::mat4> palette_;
    std::vector<glm::vec3> joints_;
    std::uint64_t topologyId_;
    engine::Bounds3 bounds_;
    mutable std::once_flag skinned_;
    mutable engine::TriangleMesh mesh_;
};

}  // namespace character

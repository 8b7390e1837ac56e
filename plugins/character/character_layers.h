#pragma once

// Layers on top of a character's motion, the "layers" key of the character geometry
// (docs/characters.md): clips blended over the pose on some joints (an upper-body wave over a
// walk) or added to it as a difference from their reference pose (a lean, a breath), each with
// a weight and a joint mask.

#include "animation_jobs.h"

#include <engine/properties.h>

#include <string>
#include <vector>

namespace character {

struct Layer {
    int clip = 0;
    float weight = 1.0f;
    bool additive = false;
    std::vector<float> mask;                // one per joint; empty: every joint
    std::vector<JointTransform> reference;  // additive: the clip at its reference time
};

// The clip a key names (a name or an index), or a SceneError at the key listing the clips.
using ClipLookup = int (*)(const engine::Properties& properties, const std::string& key, const CharacterAsset& asset, const std::string& file);

// The "layers" key: an array of {animation, weight, mode, mask, reference}; empty when absent.
// Unknown joint names in a mask are errors at the key.
std::vector<Layer> parseLayers(const engine::Properties& properties, const CharacterAsset& asset, const std::string& file, ClipLookup clipIndex);

// Applies layers to a pose, in order, with scratch buffers sized once (one thread at a time,
// as Geometry::evaluate is called).
class LayerStack {
public:
    LayerStack(std::vector<Layer> layers, std::size_t joints);

    bool animates(const CharacterAsset& asset) const;  // some layer's clip has channels
    // Each layer's clip sampled at its time for scene `time` (the motion's speed and looping),
    // then blended or added onto `pose`.
    void apply(const CharacterAsset& asset, double time, const Playback& playback, std::vector<JointTransform>& pose) const;

private:
    std::vector<Layer> layers_;
    mutable std::vector<JointTransform> sampled_, difference_, result_;
    mutable std::vector<float> complement_;  // 1 - weight * mask, the pose's share under a blended layer
};

}  // namespace character

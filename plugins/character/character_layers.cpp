#include "character_layers.h"

#include <algorithm>

namespace character {

std::vector<Layer> parseLayers(const engine::Properties& properties, const CharacterAsset& asset, const std::string& file, ClipLookup clipIndex) {
    std::vector<Layer> layers;
    for (const engine::Properties& entry : properties.getObjectArray("layers")) {
        Layer layer;
        layer.clip = clipIndex(entry, "animation", asset, file);
        layer.weight = entry.get<float>("weight", 1.0f, engine::Range::unit());
        layer.additive = entry.getEnum("mode", "blend", {"blend", "additive"}) == "additive";
        if (entry.has("mask")) {
            std::vector<std::uint32_t> roots;
            for (const std::string& name : entry.get<std::vector<std::string>>("mask", {})) {
                const auto found = std::find(asset.skeleton.names.begin(), asset.skeleton.names.end(), name);
                if (found == asset.skeleton.names.end()) throw entry.error("mask", "no joint \"" + name + "\" in " + file);
                roots.push_back(std::uint32_t(found - asset.skeleton.names.begin()));
            }
            layer.mask.resize(asset.skeleton.size());
            jointMask(asset.skeleton, roots, layer.mask);
        }
        if (layer.additive) {
            const Clip& clip = asset.clips[std::size_t(layer.clip)];
            const float time = entry.get<float>("reference", clip.start, engine::Range{clip.start, clip.end});
            layer.reference.resize(asset.skeleton.size());
            SamplingJob{&clip, time, asset.skeleton.rest, layer.reference}.run();
            if (!AdditiveDifferenceJob{layer.reference, layer.reference, layer.reference}.validate())
                throw entry.error("reference", "the reference pose scales a joint to zero, so differences from it are undefined");
        }
        layers.push_back(std::move(layer));
    }
    return layers;
}

LayerStack::LayerStack(std::vector<Layer> layers, std::size_t joints) : layers_(std::move(layers)) {
    if (layers_.empty()) return;
    sampled_.resize(joints);
    difference_.resize(joints);
    result_.resize(joints);
    complement_.resize(joints);
}

bool LayerStack::animates(const CharacterAsset& asset) const {
    return std::any_of(layers_.begin(), layers_.end(), [&](const Layer& layer) { return !asset.clips[std::size_t(layer.clip)].channels.empty(); });
}

void LayerStack::apply(const CharacterAsset& asset, double time, const Playback& playback, std::vector<JointTransform>& pose) const {
    for (const Layer& layer : layers_) {
        const Clip& clip = asset.clips[std::size_t(layer.clip)];
        SamplingJob{&clip, clipTime(clip, time, playback), asset.skeleton.rest, sampled_}.run();
        if (layer.additive) {
            AdditiveDifferenceJob{sampled_, layer.reference, difference_}.run();
            const BlendLayer base[] = {{pose, 1.0f}};
            const BlendLayer added[] = {{difference_, layer.weight, layer.mask}};
            BlendingJob{base, asset.skeleton.rest, result_, added}.run();
        } else {
            // The layer's share at joint j is weight * mask[j], the pose's the rest of 1.
            for (std::size_t j = 0; j < complement_.size(); ++j) complement_[j] = 1.0f - layer.weight * (layer.mask.empty() ? 1.0f : layer.mask[j]);
            const BlendLayer blended[] = {{pose, 1.0f, complement_}, {sampled_, layer.weight, layer.mask}};
            BlendingJob{blended, asset.skeleton.rest, result_}.run();
        }
        pose.swap(result_);
    }
}

}  // namespace character

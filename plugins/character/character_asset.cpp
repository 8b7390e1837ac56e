#include "character_asset.h"

#include <charconv>

namespace character {

glm::mat4 toMatrix(const JointTransform& transform) {
    glm::mat4 m = glm::mat4_cast(transform.rotation);
    m[0] *= transform.scale.x;
    m[1] *= transform.scale.y;
    m[2] *= transform.scale.z;
    m[3] = glm::vec4(transform.translation, 1.0f);
    return m;
}

int CharacterAsset::findClip(const std::string& name) const {
    for (std::size_t i = 0; i < clips.size(); ++i)
        if (clips[i].name == name) return int(i);
    int index = -1;
    const char* last = name.data() + name.size();
    if (auto [end, error] = std::from_chars(name.data(), last, index); error == std::errc() && end == last)
        return index >= 0 && std::size_t(index) < clips.size() ? index : -1;
    return -1;
}

std::size_t CharacterAsset::vertexCount() const {
    std::size_t count = 0;
    for (const SkinnedMesh& mesh : meshes) count += mesh.positions.size();
    return count;
}

}  // namespace character

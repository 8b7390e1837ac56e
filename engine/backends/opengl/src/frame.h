#pragma once

// What the passes of one frame share: the camera's matrices, the instance transform every
// program takes, and the eviction rule of the per-frame caches.

#include "engine_gl/scene_renderer.h"
#include "engine_gl/shader.h"

#include <cstdint>

namespace engine::gl {

// The camera of a pass placed in the world.
struct FrameCamera {
    glm::mat4 clipFromWorld{1.0f};
    glm::mat4 worldFromEye{1.0f};
    bool orthographic = false;

    glm::vec3 eye() const { return glm::vec3(worldFromEye[3]); }
    // Clip space from eye space: what a shape's level of detail is chosen for.
    glm::mat4 projection() const { return clipFromWorld * worldFromEye; }
};

// The view's camera, with depth planes that hold the scene's bounds.
FrameCamera frameCamera(const EvaluatedScene& scene, const View& view);

// worldFromLocal and normalMatrix of an instance, and the winding that keeps gl_FrontFacing
// meaning "outside" under mirroring transforms.
void setInstance(const ShaderProgram& program, const Instance& instance);

// Erases the entries of a cache (a map to entries with `lastUsed`) that frame `frame` did
// not use, releasing each.
template <class Cache, class Release>
void dropUnused(Cache& cache, std::uint64_t frame, const Release& release) {
    std::erase_if(cache, [&](const auto& entry) {
        if (entry.second.lastUsed == frame) return false;
        release(entry.second);
        return true;
    });
}

}  // namespace engine::gl

#pragma once

// Coverage at pixel centres, without multisampling, as the renderer's mask (render --mask).

#include "frame.h"
#include "render_target.h"
#include "scene_resources.h"

#include <engine/image.h>

#include <filesystem>

namespace engine::gl {

class MaskPass {
public:
    explicit MaskPass(const std::filesystem::path& shaderFolder);

    // One channel "A": 1 where the camera sees geometry, else 0.
    Image draw(const EvaluatedScene& scene, const View& view, const FrameCamera& camera, SceneResources& resources);

private:
    ShaderProgram program_;
    RenderTarget target_;
};

}  // namespace engine::gl

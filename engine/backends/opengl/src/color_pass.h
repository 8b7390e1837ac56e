#pragma once

// The camera's pass: the environment behind everything, then every instance shaded with its
// material preview and the frame's lights, multisampled, resolved into a linear-radiance
// texture that present() and readColor() show.

#include "frame.h"
#include "render_target.h"
#include "scene_resources.h"
#include "shadow_pass.h"

#include <filesystem>
#include <vector>

namespace engine::gl {

class ColorPass {
public:
    explicit ColorPass(const std::filesystem::path& shaderFolder);

    // Leaves the multisampled target bound with the scene drawn (for the overlays); resolve()
    // then fills resolved().
    void draw(const EvaluatedScene& scene, const View& view, const FrameCamera& camera,
              const std::vector<ShadowLight>& lights, GLuint shadowMaps, const DrawOptions& options, SceneResources& resources);
    void resolve();

    const RenderTarget& resolved() const { return resolved_; }

private:
    // The uniforms every shading program takes this frame, set on each when it is first used.
    struct FrameUniforms {
        const FrameCamera& camera;
        const std::vector<ShadowLight>& lights;
        bool shadows;
        const EnvironmentMap& environment;
        void set(const ShadingProgram& program) const;
    };

    void drawBackground(const FrameCamera& camera, SceneResources& resources);

    ShaderProgram background_;
    int maxSamples_ = 1;
    RenderTarget multisampled_, resolved_;
};

}  // namespace engine::gl

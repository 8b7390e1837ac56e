#pragma once

// The viewer's line overlays over the camera's pass: wireframe, vertex normals, bounding
// boxes and light markers (DrawOptions::wireframe, normals, bounds, lights).

#include "frame.h"
#include "scene_resources.h"
#include "shadow_pass.h"

#include <filesystem>
#include <vector>

namespace engine::gl {

class LinesPass {
public:
    explicit LinesPass(const std::filesystem::path& shaderFolder);
    ~LinesPass();
    LinesPass(const LinesPass&) = delete;
    LinesPass& operator=(const LinesPass&) = delete;

    // Into the framebuffer bound; nothing unless an overlay is on.
    void draw(const EvaluatedScene& scene, const FrameCamera& camera, const std::vector<ShadowLight>& lights,
              const DrawOptions& options, SceneResources& resources);

private:
    void drawWireframe(const EvaluatedScene& scene, const FrameCamera& camera, SceneResources& resources);
    void drawNormals(const EvaluatedScene& scene, const FrameCamera& camera, SceneResources& resources);

    ShaderProgram program_;
    GLuint vao_ = 0, buffer_ = 0;  // world-space lines made each frame
};

}  // namespace engine::gl

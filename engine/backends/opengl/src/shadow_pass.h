#pragma once

// The lights a frame is lit by and their shadow maps: one layer of a depth texture array per
// directional light, six (a cube's faces) per point light, redrawn only when a caster or a
// light changed.

#include "mesh_cache.h"
#include "program_cache.h"
#include "raycast_shapes.h"

#include <engine/light.h>
#include <engine/scene.h>

#include <filesystem>
#include <utility>
#include <vector>

namespace engine::gl {

struct ShadowLight {
    LightPreview preview;
    int firstLayer = -1;
    float texelAngle = 0.0f;      // world size of a texel: this (directional) or this * distance (point)
    glm::mat4 matrix{1.0f};       // directional: clip from world of its layer
    glm::vec2 depthParams{0.0f};  // point: projection[2][2] and [3][2] of its faces
};

// The scene's lights that have a preview, at most kMaxDrawnLights (the rest are counted in
// stats.lightsLeftOut), with shadow layers while there are layers to give.
std::vector<ShadowLight> gatherLights(const EvaluatedScene& scene, const DrawOptions& options, FrameStats& stats);

class ShadowPass {
public:
    ShadowPass(const std::filesystem::path& shaderFolder, FrameStats& stats);
    ~ShadowPass();
    ShadowPass(const ShadowPass&) = delete;
    ShadowPass& operator=(const ShadowPass&) = delete;

    // Places each light's layers (filling their matrix, texelAngle and depthParams) and draws
    // the maps unless they would come out as they are.
    void draw(const EvaluatedScene& scene, std::vector<ShadowLight>& lights, const DrawOptions& options, MeshCache& meshes,
              RaycastShapes& raycast, ProgramCache& programs);

    // The depth texture array (0 before any light had a layer).
    GLuint maps() const { return array_; }

private:
    // What decides the shadow maps: every caster and every light. Equal signatures give equal maps.
    struct Signature {
        std::vector<std::pair<const Shape*, glm::mat4>> casters;
        std::vector<float> lights;
        int size = 0;
        bool operator==(const Signature&) const = default;
    };

    void allocate(int layers, int size);

    ShaderProgram program_;
    FrameStats& stats_;
    GLuint array_ = 0, framebuffer_ = 0;
    int layersAllocated_ = 0, sizeAllocated_ = 0;
    Signature signature_;
};

}  // namespace engine::gl

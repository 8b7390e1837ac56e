#pragma once

// Shared by the OpenGL backend's tests: one headless OSMesa context per test process (made on
// first use, current on the main thread), and drawing a loaded scene at its own settings.

#include <engine/image.h>
#include <engine/scene.h>
#include <engine_gl/scene_renderer.h>

#include <filesystem>

namespace gl_test {

// Creates the OSMesa context on first call.
void ensureContext();

// The shaders of this source tree.
std::filesystem::path shaderFolder();

struct GlFrame {
    engine::Image color;  // linear RGB
    engine::Image mask;
    std::size_t raycastShapes = 0;  // of the colour frame (FrameStats::raycastShapes)
};

// Draws `scene` at `time` with its render settings' size through a fresh SceneRenderer.
GlFrame drawScene(const engine::Scene& scene, double time, const engine::gl::DrawOptions& options = {});

// 1 where the pixel and its 8 neighbours are covered in both masks: pixels whose colour both
// backends compute without silhouette antialiasing.
engine::Image interior(const engine::Image& maskA, const engine::Image& maskB);

// An sRGB-encoded copy (what an 8-bit file holds, as [0, 1] values), clamped like the writer.
engine::Image encodeSrgb(const engine::Image& linear);

}  // namespace gl_test

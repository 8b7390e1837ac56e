#include "gl_support.h"

#include <engine_gl/offscreen_context.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace gl_test {

void ensureContext() {
    static const std::unique_ptr<engine::gl::OffscreenContext> context = std::make_unique<engine::gl::OffscreenContext>();
}

std::filesystem::path shaderFolder() { return ENGINE_SOURCE_SHADER_DIR; }

GlFrame drawScene(const engine::Scene& scene, double time, const engine::gl::DrawOptions& options) {
    ensureContext();
    engine::gl::SceneRenderer renderer(shaderFolder());
    const engine::EvaluatedScene evaluated = scene.evaluate(time);
    const engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, scene.settings.width, scene.settings.height};
    renderer.draw(evaluated, view, options);
    GlFrame frame;
    frame.color = renderer.readColor();
    frame.raycastShapes = renderer.stats().raycastShapes;
    frame.mask = renderer.drawMask(evaluated, view, options);
    return frame;
}

engine::Image interior(const engine::Image& maskA, const engine::Image& maskB) {
    engine::Image result(maskA.width, maskA.height, 1);
    for (int y = 0; y < maskA.height; ++y)
        for (int x = 0; x < maskA.width; ++x) {
            bool inside = true;
            for (int dy = -1; dy <= 1 && inside; ++dy)
                for (int dx = -1; dx <= 1 && inside; ++dx) {
                    const int xx = std::clamp(x + dx, 0, maskA.width - 1), yy = std::clamp(y + dy, 0, maskA.height - 1);
                    inside = maskA.at(xx, yy)[0] > 0.5f && maskB.at(xx, yy)[0] > 0.5f;
                }
            result.at(x, y)[0] = inside ? 1.0f : 0.0f;
        }
    return result;
}

engine::Image encodeSrgb(const engine::Image& linear) {
    engine::Image result = linear;
    for (float& value : result.pixels) {
        const float c = std::clamp(value, 0.0f, 1.0f);
        value = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    }
    return result;
}

}  // namespace gl_test

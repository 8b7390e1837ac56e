// SceneRenderer orchestrates the passes over the shared caches (scene_resources.h): per
// frame the environment bake, the lights and their shadow maps (shadow_pass), the camera's
// pass (color_pass) and its overlays (lines_pass); the mask (mask_pass) on its own.

#include "engine_gl/scene_renderer.h"

#include "color_pass.h"
#include "frame.h"
#include "lines_pass.h"
#include "mask_pass.h"
#include "scene_resources.h"
#include "shadow_pass.h"

#include "engine_gl/gl.h"
#include "engine_gl/shader.h"

#include <algorithm>
#include <vector>

namespace engine::gl {

glm::vec2 depthRange(const Bounds3& worldBounds, const glm::mat4& eyeFromWorld) {
    if (worldBounds.empty()) return {0.01f, 100.0f};
    const Bounds3 eye = worldBounds.transformed(eyeFromWorld);
    // Eye space looks along -z: distances are -z.
    float far = -eye.lower.z;
    float near = -eye.upper.z;
    const float size = glm::length(worldBounds.extent());
    far = std::max(far, 0.0f) + 0.01f * size + 1e-4f;
    near = std::max(near - 0.01f * size, far * 1e-5f);
    return {near, far};
}

float tessellationTolerance(const Bounds3& localBounds) {
    if (localBounds.empty()) return 1e-3f;
    return std::max(5e-4f * glm::length(localBounds.extent()), 1e-7f);
}

FrameCamera frameCamera(const EvaluatedScene& scene, const View& view) {
    const glm::mat4 worldFromEye = view.worldFromCamera * view.camera->parentFromEye();
    const glm::mat4 eyeFromWorld = glm::inverse(worldFromEye);
    const glm::vec2 range = depthRange(scene.bounds, eyeFromWorld);
    const glm::mat4 projection = view.camera->projection(float(view.width) / float(view.height), range.x, range.y);
    return {projection * eyeFromWorld, worldFromEye, projection[3][3] == 1.0f};
}

void setInstance(const ShaderProgram& program, const Instance& instance) {
    const glm::mat3 linear(instance.worldFromLocal);
    program.set("worldFromLocal", instance.worldFromLocal);
    program.set("normalMatrix", glm::transpose(glm::inverse(linear)));
    // Mirroring transforms turn the winding around: keep gl_FrontFacing meaning "outside".
    glFrontFace(glm::determinant(linear) < 0.0f ? GL_CW : GL_CCW);
}

struct SceneRenderer::State {
    explicit State(const std::filesystem::path& folder)
        : resources(folder), shadows(folder, resources.stats), color(folder), lines(folder), mask(folder),
          present(folder, "fullscreen.vert.glsl", "present.frag.glsl") {
        checkErrors("setting up the scene renderer");
    }

    SceneResources resources;
    ShadowPass shadows;
    ColorPass color;
    LinesPass lines;
    MaskPass mask;
    ShaderProgram present;
    GLuint presentTexture = 0;

    ~State() {
        if (presentTexture) glDeleteTextures(1, &presentTexture);
    }

    void draw(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
        FrameStats& stats = resources.stats;
        resources.beginFrame(options, scene.time);
        resources.meshes.setShadowMapSize(options.shadowMapSize);
        stats.instances = scene.instances.size();
        stats.triangles = 0;
        stats.viewPiecesDrawn = stats.viewPiecesCulled = 0;
        resources.environment.bake(scene.environment);
        const FrameCamera camera = frameCamera(scene, view);
        resources.meshes.updateViewMeshes(scene, camera, view.height, options);
        std::vector<ShadowLight> lights = gatherLights(scene, options, stats);
        shadows.draw(scene, lights, options, resources.meshes, resources.raycast, resources.programs);
        color.draw(scene, view, camera, lights, shadows.maps(), options, resources);
        lines.draw(scene, camera, lights, options, resources);
        color.resolve();
        resources.endFrame();
    }

    Image drawMask(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
        resources.beginFrame(options, scene.time);
        const FrameCamera camera = frameCamera(scene, view);
        resources.meshes.updateViewMeshes(scene, camera, view.height, options);
        return mask.draw(scene, view, camera, resources);
    }

    Image readColor() {
        const RenderTarget& resolved = color.resolved();
        if (!resolved.framebuffer) throw Error("readColor() before draw()");
        const int width = resolved.width, height = resolved.height;
        std::vector<float> pixels(std::size_t(width) * std::size_t(height) * 4);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved.framebuffer);
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, pixels.data());
        checkErrors("reading the image back");
        Image result(width, height, 3);
        result.channelNames = {"R", "G", "B"};
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const float* p = &pixels[(std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x)) * 4];
                float* q = result.at(x, y);
                q[0] = p[0], q[1] = p[1], q[2] = p[2];
            }
        return result;
    }

    void presentTextureToWindow(GLuint texture, bool flipY, int width, int height) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, width, height);
        glDisable(GL_DEPTH_TEST);
        present.use();
        present.set("image", 0);
        present.set("flipY", flipY);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, texture);
        glBindVertexArray(resources.emptyVao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        checkErrors("presenting");
    }

    void presentImage(const Image& image, int width, int height) {
        if (!presentTexture) glGenTextures(1, &presentTexture);
        glBindTexture(GL_TEXTURE_2D, presentTexture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        const GLenum format = image.channels == 1 ? GL_RED : image.channels == 3 ? GL_RGB : GL_RGBA;
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, image.width, image.height, 0, format, GL_FLOAT, image.pixels.data());
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        presentTextureToWindow(presentTexture, true, width, height);
    }
};

SceneRenderer::SceneRenderer(const std::filesystem::path& shaderFolder) : state_(std::make_unique<State>(shaderFolder)) {}
SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::draw(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
    if (!view.camera) throw Error("SceneRenderer::draw: the view has no camera");
    checkImageSize(view.width, view.height);
    state_->draw(scene, view, options);
}

Image SceneRenderer::readColor() { return state_->readColor(); }

Image SceneRenderer::drawMask(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
    if (!view.camera) throw Error("SceneRenderer::drawMask: the view has no camera");
    checkImageSize(view.width, view.height);
    return state_->drawMask(scene, view, options);
}

void SceneRenderer::present(int framebufferWidth, int framebufferHeight) {
    const RenderTarget& resolved = state_->color.resolved();
    if (!resolved.framebuffer) throw Error("present() before draw()");
    state_->presentTextureToWindow(resolved.color, false, framebufferWidth, framebufferHeight);
}

void SceneRenderer::presentImage(const Image& image, int framebufferWidth, int framebufferHeight) {
    state_->presentImage(image, framebufferWidth, framebufferHeight);
}

const FrameStats& SceneRenderer::stats() const { return state_->resources.stats; }

}  // namespace engine::gl

#include "mask_pass.h"

#include <vector>

namespace engine::gl {

MaskPass::MaskPass(const std::filesystem::path& shaderFolder) : program_(shaderFolder, "scene.vert.glsl", "mask.frag.glsl") {}

Image MaskPass::draw(const EvaluatedScene& scene, const View& view, const FrameCamera& camera, SceneResources& resources) {
    target_.ensure(view.width, view.height, 1, GL_R8, false);
    glBindFramebuffer(GL_FRAMEBUFFER, target_.framebuffer);
    glViewport(0, 0, view.width, view.height);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_MULTISAMPLE);
    program_.use();
    program_.set("clipFromWorld", camera.clipFromWorld);
    for (std::size_t index = 0; index < scene.instances.size(); ++index) {
        const Instance& instance = scene.instances[index];
        if (resources.raycast.find(instance.shape)) continue;
        setInstance(program_, instance);
        for (GpuMesh* gpu : resources.meshes.instanceMeshes(scene, index, camera)) {
            glBindVertexArray(gpu->vao);
            bindSkin(program_, *gpu);
            gpu->drawAll();
        }
    }
    for (const Instance& instance : scene.instances) {
        RaycastShape* entry = resources.raycast.find(instance.shape);
        if (!entry) continue;
        const ShadingProgram& program = resources.programs.raycast(entry->shader.source);
        program.program.use();
        resources.raycast.draw(program, *entry, instance, camera.clipFromWorld, RaycastMode::Mask);
    }
    glFrontFace(GL_CCW);
    std::vector<unsigned char> pixels(std::size_t(view.width) * std::size_t(view.height));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, view.width, view.height, GL_RED, GL_UNSIGNED_BYTE, pixels.data());
    checkErrors("drawing the mask");
    Image result(view.width, view.height, 1);
    result.channelNames = {"A"};
    for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x)
            result.at(x, y)[0] = pixels[std::size_t(view.height - 1 - y) * std::size_t(view.width) + std::size_t(x)] > 127 ? 1.0f : 0.0f;
    return result;
}

}  // namespace engine::gl

#include "color_pass.h"

#include <algorithm>
#include <optional>

namespace engine::gl {

namespace {

// scene.frag.glsl's reflection models.
enum Model { kDiffuse = 0, kGlossy = 1, kMirror = 2, kGlass = 3, kEmissive = 4, kLightSurface = 5 };

// An area light's surface shows its emission (front and back as the light emits them) and
// reflects nothing, as in the renderer. localFront: a normal on its emitting side.
void setLightSurface(const ShaderProgram& program, const EvaluatedScene& scene, const Instance& instance,
                     const glm::vec3& localFront) {
    const Light* light = scene.lights[std::size_t(instance.lightIndex)];
    const glm::vec3 n = glm::normalize(glm::transpose(glm::inverse(glm::mat3(instance.worldFromLocal))) * localFront);
    program.set("model", int(kLightSurface));
    program.set("emissionFront", light->emitted(n, n));
    program.set("emissionBack", light->emitted(n, -n));
}

void bindMaterial(const ShadingProgram& shading, const MaterialLook& look, TextureCache& textures) {
    const ShaderProgram& program = shading.program;
    const MaterialPreview& preview = look.preview;
    int model = kDiffuse;
    switch (preview.model) {
        case MaterialPreview::Model::Diffuse: model = kDiffuse; break;
        case MaterialPreview::Model::Glossy: model = kGlossy; break;
        case MaterialPreview::Model::Mirror: model = kMirror; break;
        case MaterialPreview::Model::Glass: model = kGlass; break;
        case MaterialPreview::Model::Emissive: model = kEmissive; break;
    }
    program.set("model", model);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures.texture(preview.color));
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, textures.texture(preview.specular));
    program.set("alpha", std::max(preview.roughness * preview.roughness, 1e-3f));
    program.set("ior", preview.ior);
    program.set("emissionScale", preview.emissionScale);
    if (look.shader) {
        const std::vector<float>& parameters = look.shader->parameters;
        if (parameters.size() > MaterialShader::kMaxParameters)
            throw Error("a material's previewShader() has " + std::to_string(parameters.size()) + " parameters; at most " +
                        std::to_string(MaterialShader::kMaxParameters) + " are allowed");
        for (std::size_t i = 0; i < MaterialShader::kMaxParameters; ++i)
            setUniform(shading.materialParameters[i], i < parameters.size() ? parameters[i] : 0.0f);
    }
}

}  // namespace

ColorPass::ColorPass(const std::filesystem::path& shaderFolder)
    : background_(shaderFolder, "fullscreen.vert.glsl", "background.frag.glsl") {
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples_);
}

void ColorPass::FrameUniforms::set(const ShadingProgram& shading) const {
    const ShaderProgram& program = shading.program;
    program.set("clipFromWorld", camera.clipFromWorld);
    program.set("eyePosition", camera.eye());
    program.set("viewDirection", glm::normalize(-glm::vec3(camera.worldFromEye[2])));
    program.set("orthographic", camera.orthographic);
    program.set("colorTexture", 0);
    program.set("specularTexture", 1);
    program.set("shadowMaps", 2);
    program.set("environmentMap", 3);
    program.set("shadowsEnabled", shadows);
    program.set("lightCount", int(lights.size()));
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const LightPreview& p = lights[i].preview;
        const ShadingProgram::Light& at = shading.lights[i];
        const bool point = p.kind == LightPreview::Kind::Point;
        const glm::vec3 axis = glm::dot(p.direction, p.direction) > 0.0f ? glm::normalize(p.direction) : glm::vec3(0.0f);
        setUniform(at.position, point ? glm::vec4(p.position, 1.0f) : glm::vec4(axis, 0.0f));
        setUniform(at.axis, glm::vec4(point ? axis : glm::vec3(0.0f), p.twoSided ? 1.0f : 0.0f));
        setUniform(at.intensity, p.intensity);
        setUniform(at.shadowLayer, lights[i].firstLayer);
        setUniform(at.texel, lights[i].texelAngle);
        setUniform(at.shadowMatrix, lights[i].matrix);
        setUniform(at.depthParams, lights[i].depthParams);
    }
    program.set("hasEnvironment", environment.texture() != 0);
    program.set("environmentLevels", environment.levels());
    for (std::size_t k = 0; k < 9; ++k) setUniform(shading.irradianceSH[k], environment.irradianceSH()[k]);
}

void ColorPass::drawBackground(const FrameCamera& camera, SceneResources& resources) {
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    background_.use();
    background_.set("worldFromClip", glm::inverse(camera.clipFromWorld));
    background_.set("hasEnvironment", resources.environment.texture() != 0);
    background_.set("environmentMap", 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, resources.environment.texture() ? resources.environment.texture() : resources.textures.black());
    glBindVertexArray(resources.emptyVao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void ColorPass::draw(const EvaluatedScene& scene, const View& view, const FrameCamera& camera,
                     const std::vector<ShadowLight>& lights, GLuint shadowMaps, const DrawOptions& options,
                     SceneResources& resources) {
    FrameStats& stats = resources.stats;
    const int samples = std::clamp(options.samples, 1, std::max(maxSamples_, 1));
    multisampled_.ensure(view.width, view.height, samples, GL_RGBA16F, false);
    resolved_.ensure(view.width, view.height, 1, GL_RGBA16F, true);
    glBindFramebuffer(GL_FRAMEBUFFER, multisampled_.framebuffer);
    glViewport(0, 0, view.width, view.height);

    drawBackground(camera, resources);

    glDepthMask(GL_TRUE);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glEnable(GL_MULTISAMPLE);

    const GLuint environment = resources.environment.texture();
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadowMaps);
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_2D, environment ? environment : resources.textures.black());
    const FrameUniforms frameUniforms{camera, lights, options.shadows && shadowMaps != 0, resources.environment};
    // Frame uniforms are set on each program when it is first used this frame.
    std::vector<const ShadingProgram*> prepared;
    const auto useProgram = [&](const ShadingProgram& program) {
        program.program.use();
        if (std::find(prepared.begin(), prepared.end(), &program) == prepared.end()) {
            frameUniforms.set(program);
            prepared.push_back(&program);
        }
    };

    // Ray-cast shapes first, each type's program in turn, and a shape of several material slots
    // once per slot.
    for (const Instance& instance : scene.instances) {
        RaycastShape* entry = resources.raycast.find(instance.shape);
        if (!entry) continue;
        const bool perSlot = instance.lightIndex < 0 && entry->shader.materialSlots > 1;
        for (std::uint32_t slot = 0; slot < (perSlot ? entry->shader.materialSlots : 1u); ++slot) {
            const Material& material = *instance.materialBySlot[std::min<std::size_t>(slot, instance.materialBySlot.size() - 1)];
            const MaterialLook look = instance.lightIndex >= 0 ? MaterialLook{} : MaterialLook(material);
            const ShadingProgram& caster = resources.programs.raycast(entry->shader.source, look.source());
            useProgram(caster);
            if (instance.lightIndex >= 0) {
                // The outside of a ray-cast light is its front: the side its preview's lobe
                // faces, else any (a sphere's every side).
                const std::optional<LightPreview> light = scene.lights[std::size_t(instance.lightIndex)]->preview();
                const glm::vec3 axis = light && glm::dot(light->direction, light->direction) > 0.0f ? light->direction
                                                                                                    : glm::vec3(0.0f, 1.0f, 0.0f);
                setLightSurface(caster.program, scene, instance, glm::transpose(glm::mat3(instance.worldFromLocal)) * axis);
            } else {
                bindMaterial(caster, look, resources.textures);
            }
            caster.program.set("subsamples", samples > 1 ? 4 : 1);
            if (samples > 1) glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
            resources.raycast.draw(caster, *entry, instance, camera.clipFromWorld, RaycastMode::Shade, perSlot ? int(slot) : -1);
            glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
        }
    }
    useWhiteWhereMeshesHaveNoColors();
    for (std::size_t index = 0; index < scene.instances.size(); ++index) {
        const Instance& instance = scene.instances[index];
        if (resources.raycast.find(instance.shape)) continue;
        // Materials are looked up once per instance and slot, not once per piece.
        std::vector<std::optional<MaterialLook>> looks(instance.materialBySlot.size());
        std::uint32_t boundSlot = ~0u;
        const ShadingProgram* slotProgram = nullptr;  // boundSlot's
        for (GpuMesh* gpu : resources.meshes.instanceMeshes(scene, index, camera)) {
            glBindVertexArray(gpu->vao);
            stats.triangles += gpu->triangles;
            if (instance.lightIndex >= 0) {
                const ShadingProgram& program = resources.programs.scene(kDefaultMaterialSource);
                useProgram(program);
                setInstance(program.program, instance);
                setLightSurface(program.program, scene, instance, gpu->firstFaceNormal);
                bindSkin(program.program, *gpu);
                gpu->drawAll();
                continue;
            }
            for (const SlotRange& range : gpu->slots) {
                const std::size_t slot = std::min<std::size_t>(range.slot, instance.materialBySlot.size() - 1);
                if (slot != boundSlot) {
                    if (!looks[slot]) looks[slot].emplace(*instance.materialBySlot[slot]);
                    const ShadingProgram& program = resources.programs.scene(looks[slot]->source());
                    slotProgram = &program;
                    useProgram(program);
                    setInstance(program.program, instance);
                    program.program.set("shadowSlack", resources.meshes.shadowSlack(instance));
                    bindMaterial(program, *looks[slot], resources.textures);
                    boundSlot = std::uint32_t(slot);
                }
                bindSkin(slotProgram->program, *gpu);
                glDrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                               reinterpret_cast<const void*>(std::size_t(range.first) * sizeof(std::uint32_t)));
            }
        }
    }
    glFrontFace(GL_CCW);
    checkErrors("drawing the scene");
}

void ColorPass::resolve() {
    // A box filter over each pixel, in linear radiance.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, multisampled_.framebuffer);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved_.framebuffer);
    glBlitFramebuffer(0, 0, resolved_.width, resolved_.height, 0, 0, resolved_.width, resolved_.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    checkErrors("resolving the multisampled image");
}

}  // namespace engine::gl

#include "shadow_pass.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace engine::gl {

namespace {

constexpr int kMaxShadowLayers = 48;  // 6 per point light, 1 per directional one

// The six faces of a point light's shadow map: view axis, right and up on the face (right x up
// = -axis). scene.frag.glsl's pointFace() projects with the same axes.
struct PointFace {
    glm::vec3 axis, right, up;
};
constexpr PointFace kPointFaces[6] = {
    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},
    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}}, {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
};

glm::mat4 faceView(const glm::vec3& eye, const PointFace& face) {
    glm::mat4 view(1.0f);
    for (int column = 0; column < 3; ++column) {
        view[column][0] = face.right[column];
        view[column][1] = face.up[column];
        view[column][2] = -face.axis[column];
    }
    view[3] = glm::vec4(-glm::dot(face.right, eye), -glm::dot(face.up, eye), glm::dot(face.axis, eye), 1.0f);
    return view;
}

glm::mat4 lookAtDirection(const glm::vec3& eye, const glm::vec3& direction) {
    const glm::vec3 up = std::abs(direction.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    return glm::lookAt(eye, eye + direction, up);
}

// The clip-from-world matrix of each shadow layer.
std::vector<glm::mat4> shadowMatrices(const EvaluatedScene& scene, std::vector<ShadowLight>& lights, int size) {
    std::vector<glm::mat4> matrices;
    const glm::vec3 centre = scene.bounds.empty() ? glm::vec3(0.0f) : scene.bounds.center();
    const float radius = scene.bounds.empty() ? 1.0f : std::max(0.5f * glm::length(scene.bounds.extent()), 1e-4f);
    for (ShadowLight& light : lights) {
        if (light.firstLayer < 0) continue;
        if (light.preview.kind == LightPreview::Kind::Directional) {
            const glm::vec3 d = glm::normalize(light.preview.direction);
            const glm::mat4 view = lookAtDirection(centre - 2.0f * radius * d, d);
            light.matrix = glm::ortho(-radius, radius, -radius, radius, 0.5f * radius, 3.5f * radius) * view;
            matrices.push_back(light.matrix);
            light.texelAngle = 2.0f * radius / float(size);
        } else {
            const glm::vec3 p = light.preview.position;
            const float far = glm::length(p - centre) + radius * 1.01f;
            const glm::mat4 projection = glm::perspective(0.5f * kPi, 1.0f, std::max(far * 1e-4f, 1e-5f), far);
            for (const PointFace& face : kPointFaces) matrices.push_back(projection * faceView(p, face));
            light.depthParams = {projection[2][2], projection[3][2]};
            light.texelAngle = 2.0f / float(size);
        }
    }
    return matrices;
}

}  // namespace

std::vector<ShadowLight> gatherLights(const EvaluatedScene& scene, const DrawOptions& options, FrameStats& stats) {
    std::vector<ShadowLight> result;
    int layers = 0;
    stats.lightsLeftOut = 0;
    for (const Light* light : scene.lights) {
        const std::optional<LightPreview> preview = light->preview();
        if (!preview) continue;
        if (int(result.size()) == kMaxDrawnLights) {
            ++stats.lightsLeftOut;
            continue;
        }
        ShadowLight entry{*preview};
        const int needed = preview->kind == LightPreview::Kind::Point ? 6 : 1;
        if (options.shadows && layers + needed <= kMaxShadowLayers) {
            entry.firstLayer = layers;
            layers += needed;
        }
        result.push_back(entry);
    }
    return result;
}

ShadowPass::ShadowPass(const std::filesystem::path& shaderFolder, FrameStats& stats)
    : program_(shaderFolder, "shadow.vert.glsl", "shadow.frag.glsl"), stats_(stats) {}

ShadowPass::~ShadowPass() {
    if (array_) glDeleteTextures(1, &array_);
    if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
}

void ShadowPass::allocate(int layers, int size) {
    if (array_ && layers <= layersAllocated_ && size == sizeAllocated_) return;
    if (array_) glDeleteTextures(1, &array_);
    glGenTextures(1, &array_);
    glBindTexture(GL_TEXTURE_2D_ARRAY, array_);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT32F, size, size, layers, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    layersAllocated_ = layers;
    sizeAllocated_ = size;
}

void ShadowPass::draw(const EvaluatedScene& scene, std::vector<ShadowLight>& lights, const DrawOptions& options,
                      MeshCache& meshes, RaycastShapes& raycast, ProgramCache& programs) {
    const std::vector<glm::mat4> matrices = shadowMatrices(scene, lights, options.shadowMapSize);
    Signature signature;
    signature.size = options.shadowMapSize;
    for (const Instance& instance : scene.instances)
        if (instance.lightIndex < 0) signature.casters.emplace_back(instance.shape.get(), instance.worldFromLocal);
    for (const glm::mat4& m : matrices)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) signature.lights.push_back(m[c][r]);
    stats_.shadowsRedrawn = false;
    if (matrices.empty() || (signature == signature_ && array_)) return;
    signature_ = std::move(signature);
    stats_.shadowsRedrawn = true;
    stats_.shadowTriangles = 0;

    const int layers = int(matrices.size());
    allocate(layers, options.shadowMapSize);
    if (!framebuffer_) glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    glViewport(0, 0, options.shadowMapSize, options.shadowMapSize);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    // Slope-scaled bias against self-shadowing ("acne").
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 4.0f);
    program_.use();
    for (int layer = 0; layer < layers; ++layer) {
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, array_, 0, layer);
        glClear(GL_DEPTH_BUFFER_BIT);
        program_.set("clipFromWorld", matrices[std::size_t(layer)]);
        for (const Instance& instance : scene.instances) {
            // Area lights' own surfaces do not block their light (nor, here, others').
            if (instance.lightIndex >= 0 || raycast.find(instance.shape)) continue;
            const GpuMesh& gpu = meshes.mesh(instance.shape);
            if (layer == 0) stats_.shadowTriangles += gpu.triangles;
            program_.set("worldFromLocal", instance.worldFromLocal);
            glBindVertexArray(gpu.vao);
            bindSkin(program_, gpu);
            gpu.drawAll();
        }
        for (const Instance& instance : scene.instances) {
            if (instance.lightIndex >= 0) continue;
            if (RaycastShape* entry = raycast.find(instance.shape)) {
                const ShadingProgram& caster = programs.raycast(entry->shader.source);
                caster.program.use();
                raycast.draw(caster, *entry, instance, matrices[std::size_t(layer)], RaycastMode::Shadow);
                program_.use();
            }
        }
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    checkErrors("drawing shadow maps");
}

}  // namespace engine::gl

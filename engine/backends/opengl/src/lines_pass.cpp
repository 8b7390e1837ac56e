#include "lines_pass.h"

namespace engine::gl {

namespace {

void addBoxEdges(const Bounds3& b, std::vector<LineVertex>& world) {
    const glm::vec3 color(1.0f, 0.55f, 0.1f);
    for (int edge = 0; edge < 12; ++edge) {
        // Edge along axis `axis`, at the corner picked by the two other bits.
        const int axis = edge / 4, bits = edge % 4;
        glm::vec3 a, c;
        for (int k = 0, bit = 0; k < 3; ++k) {
            if (k == axis) {
                a[k] = b.lower[k];
                c[k] = b.upper[k];
            } else {
                a[k] = c[k] = (bits >> bit++) & 1 ? b.upper[k] : b.lower[k];
            }
        }
        world.push_back({a, color});
        world.push_back({c, color});
    }
}

void addLightMarkers(const EvaluatedScene& scene, const std::vector<ShadowLight>& lights, std::vector<LineVertex>& world) {
    const float size = scene.bounds.empty() ? 0.1f : 0.04f * glm::length(scene.bounds.extent());
    const glm::vec3 color(1.0f, 0.95f, 0.2f);
    for (const ShadowLight& light : lights) {
        if (light.preview.kind == LightPreview::Kind::Point) {
            const glm::vec3 p = light.preview.position;
            for (int k = 0; k < 3; ++k) {
                glm::vec3 d(0.0f);
                d[k] = size;
                world.push_back({p - d, color});
                world.push_back({p + d, color});
            }
        } else {
            // An arrow into the scene's centre along the light's direction.
            const glm::vec3 d = glm::normalize(light.preview.direction);
            const glm::vec3 centre = scene.bounds.empty() ? glm::vec3(0.0f) : scene.bounds.center();
            const glm::vec3 tail = centre - 12.0f * size * d, head = centre - 6.0f * size * d;
            world.push_back({tail, color});
            world.push_back({head, color});
        }
    }
}

// Each skinned shape's bones (RasterSkin::jointPositions: a line from each joint to its
// parent) and a small cross at every joint, in world space.
void addSkeletons(const EvaluatedScene& scene, std::vector<LineVertex>& world) {
    const float size = scene.bounds.empty() ? 0.01f : 0.004f * glm::length(scene.bounds.extent());
    const glm::vec3 bone(0.1f, 1.0f, 0.3f), joint(1.0f, 0.2f, 0.8f);
    for (const Instance& instance : scene.instances) {
        const RasterSkin* skin = rasterSkin(*instance.shape);
        if (!skin) continue;
        const std::span<const glm::vec3> joints = skin->jointPositions();
        const std::span<const int> parents = skin->jointParents();
        const auto at = [&](std::size_t j) { return glm::vec3(instance.worldFromLocal * glm::vec4(joints[j], 1.0f)); };
        for (std::size_t j = 0; j < joints.size() && j < parents.size(); ++j) {
            const glm::vec3 p = at(j);
            if (parents[j] >= 0 && std::size_t(parents[j]) < joints.size()) {
                world.push_back({at(std::size_t(parents[j])), bone});
                world.push_back({p, bone});
            }
            for (int k = 0; k < 3; ++k) {
                glm::vec3 d(0.0f);
                d[k] = size;
                world.push_back({p - d, joint});
                world.push_back({p + d, joint});
            }
        }
    }
}

}  // namespace

LinesPass::LinesPass(const std::filesystem::path& shaderFolder) : program_(shaderFolder, "lines.vert.glsl", "lines.frag.glsl") {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &buffer_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    lineVertexLayout();
    glBindVertexArray(0);
}

LinesPass::~LinesPass() {
    glDeleteVertexArrays(1, &vao_);
    glDeleteBuffers(1, &buffer_);
}

void LinesPass::drawWireframe(const EvaluatedScene& scene, const FrameCamera& camera, SceneResources& resources) {
    // Pulled towards the viewer so that edges win the depth test against their faces.
    glEnable(GL_POLYGON_OFFSET_LINE);
    glPolygonOffset(-1.0f, -1.0f);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    program_.set("useOverride", true);
    program_.set("colorOverride", glm::vec3(0.05f, 0.05f, 0.05f));
    for (std::size_t index = 0; index < scene.instances.size(); ++index) {
        const Instance& instance = scene.instances[index];
        if (resources.raycast.find(instance.shape)) continue;  // no triangles to outline
        program_.set("worldFromLocal", instance.worldFromLocal);
        for (GpuMesh* gpu : resources.meshes.instanceMeshes(scene, index, camera)) {
            glBindVertexArray(gpu->vao);
            bindSkin(program_, *gpu);
            gpu->drawAll();
        }
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDisable(GL_POLYGON_OFFSET_LINE);
}

void LinesPass::drawNormals(const EvaluatedScene& scene, const FrameCamera& camera, SceneResources& resources) {
    program_.set("skinned", false);  // the lines are made from the posed triangles()
    for (std::size_t index = 0; index < scene.instances.size(); ++index) {
        const Instance& instance = scene.instances[index];
        if (resources.raycast.find(instance.shape)) continue;  // no vertices
        program_.set("worldFromLocal", instance.worldFromLocal);
        for (GpuMesh* gpu : resources.meshes.instanceMeshes(scene, index, camera)) {
            buildNormalLines(*gpu);
            glBindVertexArray(gpu->normalVao);
            glDrawArrays(GL_LINES, 0, gpu->normalVertices);
        }
    }
}

void LinesPass::draw(const EvaluatedScene& scene, const FrameCamera& camera, const std::vector<ShadowLight>& lights,
                     const DrawOptions& options, SceneResources& resources) {
    if (!options.wireframe && !options.normals && !options.bounds && !options.lights && !options.skeletons) return;
    program_.use();
    program_.set("clipFromWorld", camera.clipFromWorld);
    if (options.wireframe) drawWireframe(scene, camera, resources);
    program_.set("useOverride", false);
    if (options.normals) drawNormals(scene, camera, resources);
    std::vector<LineVertex> world;
    if (options.bounds)
        for (const Instance& instance : scene.instances) {
            const Bounds3 b = instance.shape->bounds().transformed(instance.worldFromLocal);
            if (!b.empty()) addBoxEdges(b, world);
        }
    if (options.lights) addLightMarkers(scene, lights, world);
    const std::size_t depthTested = world.size();
    // Skeletons are inside their meshes: drawn over everything.
    if (options.skeletons) addSkeletons(scene, world);
    if (!world.empty()) {
        program_.set("worldFromLocal", glm::mat4(1.0f));
        program_.set("skinned", false);
        glBindVertexArray(vao_);
        glBindBuffer(GL_ARRAY_BUFFER, buffer_);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(world.size() * sizeof(LineVertex)), world.data(), GL_STREAM_DRAW);
        glDrawArrays(GL_LINES, 0, GLsizei(depthTested));
        glDisable(GL_DEPTH_TEST);
        glDrawArrays(GL_LINES, GLint(depthTested), GLsizei(world.size() - depthTested));
        glEnable(GL_DEPTH_TEST);
    }
    checkErrors("drawing overlays");
}

}  // namespace engine::gl

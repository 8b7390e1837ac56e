#include "raycast_shapes.h"

#include "frame.h"

#include <string>

namespace engine::gl {

RaycastShapes::RaycastShapes() {
    const float corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    // Counter-clockwise seen from outside.
    const std::uint32_t indices[36] = {0, 3, 2, 0, 2, 1, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                       3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
    glGenVertexArrays(1, &cubeVao_);
    glBindVertexArray(cubeVao_);
    glGenBuffers(1, &cubeVertices_);
    glBindBuffer(GL_ARRAY_BUFFER, cubeVertices_);
    glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
    glGenBuffers(1, &cubeIndices_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cubeIndices_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof indices, indices, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindVertexArray(0);
}

namespace {

void release(const RaycastShape& entry) {
    glDeleteTextures(1, &entry.dataTexture);
    glDeleteBuffers(1, &entry.dataBuffer);
}

}  // namespace

RaycastShapes::~RaycastShapes() {
    for (const auto& [shape, entry] : shapes_) release(entry);
    glDeleteVertexArrays(1, &cubeVao_);
    glDeleteBuffers(1, &cubeVertices_);
    glDeleteBuffers(1, &cubeIndices_);
}

RaycastShape* RaycastShapes::find(const std::shared_ptr<const Shape>& shape) {
    if (!enabled_) return nullptr;
    auto it = shapes_.find(shape.get());
    if (it == shapes_.end()) {
        // Not triangles(): a shape skinned on the GPU makes them only when asked.
        const RasterShape* raster = rasterShape(*shape);
        if (!raster || shape->triangles()) return nullptr;  // for shapes without either, the mesh cache says why
        std::optional<ShaderShape> shader = raster->shaderShape();
        if (!shader) return nullptr;
        if (shader->parameters.size() > ShaderShape::kMaxParameters)
            throw Error("a shape's shaderShape() has " + std::to_string(shader->parameters.size()) + " parameters; at most " +
                        std::to_string(ShaderShape::kMaxParameters) + " are allowed");
        GLint maxTexels = 0;
        glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
        if (shader->data.size() > std::size_t(maxTexels)) return nullptr;  // too big for this GL: tessellate it
        // Kept even while costly shapes are off, so that the shader is asked for once.
        it = shapes_.emplace(shape.get(), RaycastShape{shape, std::move(*shader), shape->bounds()}).first;
    }
    RaycastShape& entry = it->second;
    entry.lastUsed = frame_;
    if (entry.shader.costly && !costly_) return nullptr;
    if (!entry.shader.data.empty() && entry.dataTexture == 0) {
        glGenBuffers(1, &entry.dataBuffer);
        glBindBuffer(GL_TEXTURE_BUFFER, entry.dataBuffer);
        glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(entry.shader.data.size() * sizeof(float)), entry.shader.data.data(),
                     GL_STATIC_DRAW);
        glGenTextures(1, &entry.dataTexture);
        glBindTexture(GL_TEXTURE_BUFFER, entry.dataTexture);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_R32F, entry.dataBuffer);
        glBindTexture(GL_TEXTURE_BUFFER, 0);
        glBindBuffer(GL_TEXTURE_BUFFER, 0);
    }
    return &entry;
}

void RaycastShapes::draw(const ShadingProgram& shading, const RaycastShape& entry, const Instance& instance,
                         const glm::mat4& clipFromWorld, RaycastMode mode, int materialSlot) const {
    const ShaderProgram& program = shading.program;
    glActiveTexture(GL_TEXTURE0 + kShapeDataUnit);
    glBindTexture(GL_TEXTURE_BUFFER, entry.dataTexture);
    glActiveTexture(GL_TEXTURE0);
    program.set("shapeMaterialSlot", materialSlot);
    for (std::size_t i = 0; i < ShaderShape::kMaxParameters; ++i)
        setUniform(shading.shapeParameters[i], i < entry.shader.parameters.size() ? entry.shader.parameters[i] : 0.0f);
    program.set("boundsLower", entry.bounds.lower);
    program.set("boundsExtent", glm::max(entry.bounds.extent(), glm::vec3(1e-6f)));
    program.set("clipFromWorld", clipFromWorld);
    // The rays' origin, in double precision: a perspective's centre is the point clip space
    // sends to w = 0; an orthographic view's rays run along its depth axis.
    const glm::dmat4 clip(clipFromWorld);
    const glm::dmat4 worldFromClip = glm::inverse(clip);
    const bool perspective = clip[0][3] != 0.0 || clip[1][3] != 0.0 || clip[2][3] != 0.0;
    program.set("rayFromCentre", perspective);
    if (perspective) {
        const glm::dvec4 centre = worldFromClip * glm::dvec4(0.0, 0.0, 1.0, 0.0);
        program.set("rayCentre", glm::vec3(glm::dvec3(centre) / centre.w));
    } else {
        const glm::dvec4 nearPoint = worldFromClip * glm::dvec4(0.0, 0.0, -1.0, 1.0), farPoint = worldFromClip * glm::dvec4(0.0, 0.0, 1.0, 1.0);
        program.set("rayDirection", glm::vec3(glm::dvec3(farPoint) / farPoint.w - glm::dvec3(nearPoint) / nearPoint.w));
    }
    program.set("localFromWorld", glm::inverse(instance.worldFromLocal));
    program.set("mode", int(mode));
    setInstance(program, instance);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);
    glBindVertexArray(cubeVao_);
    glDrawElements(GL_TRIANGLES, 36, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_CULL_FACE);
}

void RaycastShapes::dropUnused() { gl::dropUnused(shapes_, frame_, [](const RaycastShape& entry) { release(entry); }); }

}  // namespace engine::gl

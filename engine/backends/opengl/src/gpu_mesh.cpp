#include "gpu_mesh.h"

#include "engine_gl/scene_renderer.h"

#include <algorithm>
#include <cxxabi.h>
#include <cstddef>
#include <numeric>
#include <span>
#include <string>
#include <typeinfo>

namespace engine::gl {

namespace {

constexpr std::size_t kMaxNormalLines = 200000;

// The C++ type of a shape as its source names it ("shapes::SphereShape").
std::string typeName(const Shape& shape) {
    const char* mangled = typeid(shape).name();
    int status = 0;
    char* demangled = abi::__cxa_demangle(mangled, nullptr, nullptr, &status);
    std::string result = status == 0 && demangled ? demangled : mangled;
    std::free(demangled);
    return result;
}

}  // namespace

const RasterShape& rasterExtension(const Shape& shape) {
    if (const RasterShape* extension = rasterShape(shape)) return *extension;
    throw Error("the OpenGL backend cannot draw a shape of type " + typeName(shape) +
                ": it has no triangles() and does not implement engine::RasterShape (<engine/raster.h>: "
                "tessellate, and optionally ray-casting GLSL or level of detail)");
}

void lineVertexLayout() {
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<const void*>(offsetof(LineVertex, color)));
}

void GpuMesh::release() const {
    glDeleteVertexArrays(1, &vao);
    glDeleteBuffers(1, &surfaceBuffer);
    glDeleteBuffers(1, &uvBuffer);
    if (colorBuffer) glDeleteBuffers(1, &colorBuffer);
    glDeleteBuffers(1, &indexBuffer);
    if (normalVao) {
        glDeleteVertexArrays(1, &normalVao);
        glDeleteBuffers(1, &normalBuffer);
    }
    if (skinRest) {
        glDeleteBuffers(1, &influenceBuffer);
        glDeleteTextures(1, &paletteTexture);
        glDeleteBuffers(1, &paletteBuffer);
    }
}

void useWhiteWhereMeshesHaveNoColors() { glVertexAttrib3f(kColorAttribute, 1.0f, 1.0f, 1.0f); }

void GpuMesh::drawAll() const { glDrawElements(GL_TRIANGLES, GLsizei(3 * triangles), GL_UNSIGNED_INT, nullptr); }

namespace {

// What a deforming shape changes of a vertex, interleaved in the surface buffer.
struct SurfaceVertex {
    glm::vec3 position;
    glm::vec3 normal;
};

// Without vertex normals the renderer shades with the face normal, and without uvs it gives
// each triangle (0,0), (1,0), (0,1): both need a vertex per triangle corner.
bool perCorner(const TriangleMesh& m) { return m.normals.empty() || m.uvs.empty(); }

std::vector<SurfaceVertex> surfaceVertices(const TriangleMesh& m) {
    std::vector<SurfaceVertex> vertices;
    if (perCorner(m)) {
        vertices.reserve(m.indices.size());
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            const std::uint32_t* i = &m.indices[3 * t];
            const glm::vec3 faceNormal = glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
            for (int corner = 0; corner < 3; ++corner)
                vertices.push_back({m.positions[i[corner]], m.normals.empty() ? faceNormal : m.normals[i[corner]]});
        }
    } else {
        vertices.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v) vertices[v] = {m.positions[v], m.normals[v]};
    }
    return vertices;
}

// One colour per vertex of the surface buffer, as surfaceVertices lays them out.
std::vector<glm::vec3> vertexColors(const TriangleMesh& m) {
    if (!perCorner(m)) return m.colors;
    std::vector<glm::vec3> colors;
    colors.reserve(m.indices.size());
    for (const std::uint32_t index : m.indices) colors.push_back(m.colors[index]);
    return colors;
}

std::vector<glm::vec2> vertexUvs(const TriangleMesh& m) {
    if (!perCorner(m)) return m.uvs;
    constexpr glm::vec2 kDefaultUv[3] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
    std::vector<glm::vec2> uvs;
    uvs.reserve(m.indices.size());
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
        for (int corner = 0; corner < 3; ++corner) uvs.push_back(m.uvs.empty() ? kDefaultUv[corner] : m.uvs[m.indices[3 * t + std::size_t(corner)]]);
    return uvs;
}

// What gpu knows of the mesh's shape besides its buffers.
void describe(GpuMesh& gpu, const std::shared_ptr<const Shape>& shape, const TriangleMesh& m) {
    gpu.shape = shape;
    gpu.triangles = m.triangleCount();
    gpu.bounds = m.bounds();
    gpu.diagonal = std::max(glm::length(gpu.bounds.extent()), 1e-6f);
    gpu.firstFaceNormal = glm::vec3(0.0f, 0.0f, 1.0f);
    if (gpu.triangles > 0) {
        const std::uint32_t* i = &m.indices[0];
        const glm::vec3 n = glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
        if (glm::dot(n, n) > 0.0f) gpu.firstFaceNormal = glm::normalize(n);
    }
}

void releaseNormalLines(GpuMesh& gpu) {
    if (!gpu.normalVao) return;
    glDeleteVertexArrays(1, &gpu.normalVao);
    glDeleteBuffers(1, &gpu.normalBuffer);
    gpu.normalVao = gpu.normalBuffer = 0;
    gpu.normalVertices = 0;
}

}  // namespace

GpuMesh uploadMesh(const std::shared_ptr<const Shape>& shape, const TriangleMesh& m) {
    GpuMesh gpu;
    describe(gpu, shape, m);
    const std::vector<SurfaceVertex> surface = surfaceVertices(m);
    const std::vector<glm::vec2> uvs = vertexUvs(m);
    gpu.vertices = surface.size();

    // Triangles ordered by material slot, one draw range per slot.
    std::vector<std::uint32_t> order(gpu.triangles);
    std::iota(order.begin(), order.end(), 0u);
    auto slotOf = [&](std::uint32_t t) { return m.faceMaterials.empty() ? 0u : m.faceMaterials[t]; };
    if (!m.faceMaterials.empty())
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return slotOf(a) < slotOf(b); });
    const bool corners = perCorner(m);
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * gpu.triangles);
    for (std::uint32_t t : order) {
        const std::uint32_t slot = slotOf(t);
        if (gpu.slots.empty() || gpu.slots.back().slot != slot) gpu.slots.push_back({slot, GLsizei(indices.size()), 0});
        for (int corner = 0; corner < 3; ++corner)
            indices.push_back(corners ? std::uint32_t(3 * t + std::uint32_t(corner)) : m.indices[3 * t + std::size_t(corner)]);
        gpu.slots.back().count += 3;
    }

    glGenVertexArrays(1, &gpu.vao);
    glBindVertexArray(gpu.vao);
    glGenBuffers(1, &gpu.surfaceBuffer);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.surfaceBuffer);
    // Deforming shapes rewrite it (updateMeshVertices); the driver may place it accordingly.
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(surface.size() * sizeof(SurfaceVertex)), surface.data(),
                 shape->topologyId() != 0 ? GL_DYNAMIC_DRAW : GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(SurfaceVertex), reinterpret_cast<const void*>(offsetof(SurfaceVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(SurfaceVertex), reinterpret_cast<const void*>(offsetof(SurfaceVertex, normal)));
    glGenBuffers(1, &gpu.uvBuffer);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.uvBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(uvs.size() * sizeof(glm::vec2)), uvs.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(glm::vec2), nullptr);
    if (!m.colors.empty()) {
        const std::vector<glm::vec3> colors = vertexColors(m);
        glGenBuffers(1, &gpu.colorBuffer);
        glBindBuffer(GL_ARRAY_BUFFER, gpu.colorBuffer);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(colors.size() * sizeof(glm::vec3)), colors.data(), GL_STATIC_DRAW);
        glEnableVertexAttribArray(kColorAttribute);
        glVertexAttribPointer(kColorAttribute, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    }
    glGenBuffers(1, &gpu.indexBuffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indexBuffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)), indices.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
    checkErrors("uploading a shape");
    return gpu;
}

bool updateMeshVertices(GpuMesh& gpu, const std::shared_ptr<const Shape>& shape, const TriangleMesh& m) {
    const std::vector<SurfaceVertex> surface = surfaceVertices(m);
    if (surface.size() != gpu.vertices || m.triangleCount() != gpu.triangles) return false;
    describe(gpu, shape, m);
    releaseNormalLines(gpu);  // of the old positions; made again when next shown
    glBindBuffer(GL_ARRAY_BUFFER, gpu.surfaceBuffer);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(surface.size() * sizeof(SurfaceVertex)), surface.data());
    checkErrors("updating a deforming shape's vertices");
    return true;
}

namespace {

// What attributes 3 and 4 of a skinned vertex hold.
struct Influence {
    glm::u16vec4 joints;
    glm::vec4 weights;
};

std::vector<Influence> vertexInfluences(const SkinnedMeshRest& rest) {
    const TriangleMesh& m = rest.mesh;
    std::vector<Influence> influences;
    if (perCorner(m)) {
        influences.reserve(m.indices.size());
        for (std::uint32_t v : m.indices) influences.push_back({rest.joints[v], rest.weights[v]});
    } else {
        influences.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v) influences[v] = {rest.joints[v], rest.weights[v]};
    }
    return influences;
}

void checkSkin(const SkinnedMeshRest& rest, std::span<const glm::mat4> palette) {
    const std::size_t vertices = rest.mesh.positions.size();
    if (rest.joints.size() != vertices || rest.weights.size() != vertices)
        throw Error("a skinned shape's rest mesh has " + std::to_string(vertices) + " vertices but " + std::to_string(rest.joints.size()) +
                    " joint and " + std::to_string(rest.weights.size()) + " weight entries (engine::SkinnedMeshRest)");
    if (palette.size() != rest.paletteSize)
        throw Error("a skinned shape's palette has " + std::to_string(palette.size()) + " matrices, its rest mesh " +
                    std::to_string(rest.paletteSize) + " (engine::RasterSkin::skinPalette)");
    for (const glm::u16vec4& joints : rest.joints)
        if (glm::any(glm::greaterThanEqual(glm::uvec4(joints), glm::uvec4(rest.paletteSize))))
            throw Error("a skinned shape's joint index is past its palette of " + std::to_string(rest.paletteSize) + " (engine::SkinnedMeshRest)");
    GLint maxTexels = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
    if (4 * rest.paletteSize > std::size_t(maxTexels))
        throw Error("a skinned shape's palette of " + std::to_string(rest.paletteSize) + " matrices is past this context's " +
                    std::to_string(maxTexels / 4) + " (GL_MAX_TEXTURE_BUFFER_SIZE / 4)");
}

}  // namespace

GpuMesh uploadSkinnedMesh(const std::shared_ptr<const Shape>& shape, const RasterSkin& skin) {
    const std::shared_ptr<const SkinnedMeshRest> rest = skin.skinRest();
    const std::span<const glm::mat4> palette = skin.skinPalette();
    checkSkin(*rest, palette);
    GpuMesh gpu = uploadMesh(shape, rest->mesh);
    // The pose's bounds, not the rest mesh's: culling and the normal lines' length go by them.
    gpu.bounds = shape->bounds();
    gpu.diagonal = std::max(glm::length(gpu.bounds.extent()), 1e-6f);
    gpu.skinRest = rest;
    const std::vector<Influence> influences = vertexInfluences(*rest);
    glBindVertexArray(gpu.vao);
    glGenBuffers(1, &gpu.influenceBuffer);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.influenceBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(influences.size() * sizeof(Influence)), influences.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, sizeof(Influence), reinterpret_cast<const void*>(offsetof(Influence, joints)));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, sizeof(Influence), reinterpret_cast<const void*>(offsetof(Influence, weights)));
    glBindVertexArray(0);
    glGenBuffers(1, &gpu.paletteBuffer);
    glBindBuffer(GL_TEXTURE_BUFFER, gpu.paletteBuffer);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(palette.size_bytes()), palette.data(), GL_DYNAMIC_DRAW);
    glGenTextures(1, &gpu.paletteTexture);
    glBindTexture(GL_TEXTURE_BUFFER, gpu.paletteTexture);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, gpu.paletteBuffer);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    checkErrors("uploading a skinned shape");
    return gpu;
}

bool updateSkinPalette(GpuMesh& gpu, const std::shared_ptr<const Shape>& shape, const RasterSkin& skin) {
    if (!gpu.skinRest || skin.skinRest() != gpu.skinRest) return false;
    const std::span<const glm::mat4> palette = skin.skinPalette();
    if (palette.size() != gpu.skinRest->paletteSize)
        throw Error("a skinned shape's palette has " + std::to_string(palette.size()) + " matrices, its rest mesh " +
                    std::to_string(gpu.skinRest->paletteSize) + " (engine::RasterSkin::skinPalette)");
    gpu.shape = shape;
    gpu.bounds = shape->bounds();
    gpu.diagonal = std::max(glm::length(gpu.bounds.extent()), 1e-6f);
    releaseNormalLines(gpu);  // of the old pose; made again when next shown
    glBindBuffer(GL_TEXTURE_BUFFER, gpu.paletteBuffer);
    glBufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(palette.size_bytes()), palette.data());
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    checkErrors("updating a skinned shape's palette");
    return true;
}

void bindSkin(const ShaderProgram& program, const GpuMesh& gpu) {
    program.set("skinned", gpu.skinRest != nullptr);
    program.set("faceNormals", gpu.skinRest && gpu.skinRest->mesh.normals.empty());
    program.set("skinPalette", kSkinPaletteUnit);
    if (!gpu.skinRest) return;
    glActiveTexture(GL_TEXTURE0 + kSkinPaletteUnit);
    glBindTexture(GL_TEXTURE_BUFFER, gpu.paletteTexture);
    glActiveTexture(GL_TEXTURE0);  // where the passes bind their own textures
}

void buildNormalLines(GpuMesh& gpu) {
    if (gpu.normalVao) return;
    // From the shape again rather than a kept copy: normals are shown rarely, and a copy
    // would double the memory of every mesh.
    TriangleMesh tessellated;
    const TriangleMesh* m = gpu.piece ? gpu.piece.get() : gpu.shape->triangles();
    if (!m) {
        tessellated = rasterExtension(*gpu.shape).tessellate(tessellationTolerance(gpu.shape->bounds()));
        m = &tessellated;
    }
    std::vector<LineVertex> lineVertices;
    const float length = 0.02f * gpu.diagonal;
    const glm::vec3 color(0.2f, 0.6f, 1.0f);
    auto addLine = [&](const glm::vec3& p, const glm::vec3& n) {
        const float l = glm::length(n);
        if (!(l > 0.0f)) return;
        lineVertices.push_back({p, color});
        lineVertices.push_back({p + (length / l) * n, color});
    };
    if (!m->normals.empty()) {
        const std::size_t stride = std::max<std::size_t>(1, m->positions.size() / kMaxNormalLines);
        for (std::size_t v = 0; v < m->positions.size(); v += stride) addLine(m->positions[v], m->normals[v]);
    } else {
        // Flat meshes: the face normal at each face's centre.
        const std::size_t triangles = m->triangleCount();
        const std::size_t stride = std::max<std::size_t>(1, triangles / kMaxNormalLines);
        for (std::size_t t = 0; t < triangles; t += stride) {
            const glm::vec3 &a = m->positions[m->indices[3 * t]], &b = m->positions[m->indices[3 * t + 1]],
                            &c = m->positions[m->indices[3 * t + 2]];
            addLine((a + b + c) / 3.0f, glm::cross(b - a, c - a));
        }
    }
    glGenVertexArrays(1, &gpu.normalVao);
    glBindVertexArray(gpu.normalVao);
    glGenBuffers(1, &gpu.normalBuffer);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.normalBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(lineVertices.size() * sizeof(LineVertex)), lineVertices.data(), GL_STATIC_DRAW);
    lineVertexLayout();
    glBindVertexArray(0);
    gpu.normalVertices = GLsizei(lineVertices.size());
}

}  // namespace engine::gl

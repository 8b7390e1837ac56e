#include "gpu_mesh.h"

#include "engine_gl/scene_renderer.h"

#include <algorithm>
#include <cstddef>
#include <numeric>

namespace engine::gl {

namespace {

constexpr std::size_t kMaxNormalLines = 200000;

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};

}  // namespace

void lineVertexLayout() {
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<const void*>(offsetof(LineVertex, color)));
}

void GpuMesh::release() const {
    glDeleteVertexArrays(1, &vao);
    glDeleteBuffers(1, &vertexBuffer);
    glDeleteBuffers(1, &indexBuffer);
    if (normalVao) {
        glDeleteVertexArrays(1, &normalVao);
        glDeleteBuffers(1, &normalBuffer);
    }
}

void GpuMesh::drawAll() const { glDrawElements(GL_TRIANGLES, GLsizei(3 * triangles), GL_UNSIGNED_INT, nullptr); }

GpuMesh uploadMesh(const std::shared_ptr<const Shape>& shape, const TriangleMesh& m) {
    GpuMesh gpu;
    gpu.shape = shape;
    gpu.triangles = m.triangleCount();
    gpu.bounds = m.bounds();
    gpu.diagonal = std::max(glm::length(gpu.bounds.extent()), 1e-6f);

    // Without vertex normals the renderer shades with the face normal, and without uvs it
    // gives each triangle (0,0), (1,0), (0,1): both need a vertex per triangle corner.
    const bool perCorner = m.normals.empty() || m.uvs.empty();
    std::vector<Vertex> vertices;
    if (perCorner) {
        vertices.reserve(m.indices.size());
        constexpr glm::vec2 kDefaultUv[3] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
        for (std::size_t t = 0; t < gpu.triangles; ++t) {
            const std::uint32_t* i = &m.indices[3 * t];
            const glm::vec3 faceNormal = glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
            for (int corner = 0; corner < 3; ++corner) {
                Vertex v;
                v.position = m.positions[i[corner]];
                v.normal = m.normals.empty() ? faceNormal : m.normals[i[corner]];
                v.uv = m.uvs.empty() ? kDefaultUv[corner] : m.uvs[i[corner]];
                vertices.push_back(v);
            }
        }
    } else {
        vertices.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v) vertices[v] = {m.positions[v], m.normals[v], m.uvs[v]};
    }
    if (gpu.triangles > 0) {
        const std::uint32_t* i = &m.indices[0];
        const glm::vec3 n = glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
        if (glm::dot(n, n) > 0.0f) gpu.firstFaceNormal = glm::normalize(n);
    }

    // Triangles ordered by material slot, one draw range per slot.
    std::vector<std::uint32_t> order(gpu.triangles);
    std::iota(order.begin(), order.end(), 0u);
    auto slotOf = [&](std::uint32_t t) { return m.faceMaterials.empty() ? 0u : m.faceMaterials[t]; };
    if (!m.faceMaterials.empty())
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return slotOf(a) < slotOf(b); });
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * gpu.triangles);
    for (std::uint32_t t : order) {
        const std::uint32_t slot = slotOf(t);
        if (gpu.slots.empty() || gpu.slots.back().slot != slot) gpu.slots.push_back({slot, GLsizei(indices.size()), 0});
        for (int corner = 0; corner < 3; ++corner)
            indices.push_back(perCorner ? std::uint32_t(3 * t + std::uint32_t(corner)) : m.indices[3 * t + std::size_t(corner)]);
        gpu.slots.back().count += 3;
    }

    glGenVertexArrays(1, &gpu.vao);
    glBindVertexArray(gpu.vao);
    glGenBuffers(1, &gpu.vertexBuffer);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vertexBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &gpu.indexBuffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indexBuffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)), indices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, uv)));
    glBindVertexArray(0);
    checkErrors("uploading a shape");
    return gpu;
}

void buildNormalLines(GpuMesh& gpu) {
    if (gpu.normalVao) return;
    // From the shape again rather than a kept copy: normals are shown rarely, and a copy
    // would double the memory of every mesh.
    TriangleMesh tessellated;
    const TriangleMesh* m = gpu.piece ? gpu.piece.get() : gpu.shape->triangles();
    if (!m) {
        tessellated = gpu.shape->tessellate(tessellationTolerance(gpu.shape->bounds()));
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

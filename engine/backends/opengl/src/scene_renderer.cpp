#include "engine_gl/scene_renderer.h"

#include "engine_gl/gl.h"
#include "engine_gl/shader.h"

#include <engine/geometry.h>
#include <engine/light.h>
#include <engine/material.h>
#include <engine/texture.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <unordered_map>

namespace engine::gl {

namespace {

constexpr int kMaxShadowLayers = 48;  // 6 per point light, 1 per directional one
constexpr int kProceduralTextureSize = 512;
constexpr int kEnvironmentWidth = 256, kEnvironmentHeight = 128;
constexpr std::size_t kMaxNormalLines = 200000;
constexpr std::size_t kMaxShadowCasterTriangles = 1000000;

// The <material> of scene.frag.glsl and raycast.frag.glsl for materials without their own
// MaterialPreview::shader: the texture's colour as it is.
const char* const kDefaultMaterialSource =
    "vec3 materialColor(vec3 worldPosition, vec3 shadingNormal, vec2 uv, vec3 textureColor) { return textureColor; }\n";

// The GLSL a material preview colours with.
const std::string& materialSource(const MaterialPreview& preview) {
    static const std::string defaultSource = kDefaultMaterialSource;
    return preview.shader ? preview.shader->source : defaultSource;
}

enum Model { kDiffuse = 0, kGlossy = 1, kMirror = 2, kGlass = 3, kEmissive = 4, kLightSurface = 5 };

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};

struct LineVertex {
    glm::vec3 position;
    glm::vec3 color;
};

// The faces of one material slot: a range of the index buffer.
struct SlotRange {
    std::uint32_t slot = 0;
    GLsizei first = 0;
    GLsizei count = 0;
};

// A shape's buffers on the GPU. Holding the Shape keeps its address from being reused by a
// different shape while the cache is keyed by it.
struct GpuMesh {
    std::shared_ptr<const Shape> shape;
    GLuint vao = 0, vertexBuffer = 0, indexBuffer = 0;
    std::vector<SlotRange> slots;
    std::size_t triangles = 0;
    glm::vec3 firstFaceNormal{0.0f, 0.0f, 1.0f};  // local; the front of area-light surfaces
    // Normal lines, made when first shown.
    GLuint normalVao = 0, normalBuffer = 0;
    GLsizei normalVertices = 0;
    std::uint64_t lastUsed = 0;
    float diagonal = 1.0f;
    Bounds3 bounds;  // local
    // A view piece (Shape::viewTessellation): the mesh these buffers hold, kept alive so that
    // the cache keyed by its address stays right.
    std::shared_ptr<const TriangleMesh> piece;
    // The shadow caster of a shape with level of detail: its tolerance, local units.
    float casterTolerance = 0.0f;

    void release() const {
        glDeleteVertexArrays(1, &vao);
        glDeleteBuffers(1, &vertexBuffer);
        glDeleteBuffers(1, &indexBuffer);
        if (normalVao) {
            glDeleteVertexArrays(1, &normalVao);
            glDeleteBuffers(1, &normalBuffer);
        }
    }
};

// One instance's view of a shape with a view-dependent form and the pieces it was given
// (buffers in `State::pieces`).
struct InstanceView {
    ShapeView view;
    std::vector<GpuMesh*> pieces;
    std::uint64_t lastUsed = 0;
};

// A shape with a view-dependent form (Shape::viewTessellation), or that turned out to have none.
struct ViewShape {
    std::shared_ptr<const Shape> shape;
    bool hasViewForm = false;  // false: the shape returned no pieces, draw it as any other
    std::map<std::size_t, InstanceView> instances;  // by index in EvaluatedScene::instances
    std::uint64_t lastUsed = 0;
};

// A shape drawn by ray-casting its GLSL (Shape::shaderShape) over its bounding box.
struct RaycastShape {
    std::shared_ptr<const Shape> shape;
    ShaderShape shader;
    Bounds3 bounds;  // local
    std::uint64_t lastUsed = 0;
};

// A framebuffer with a colour and a depth attachment, multisampled or not.
struct Target {
    GLuint framebuffer = 0, color = 0, depth = 0;
    int width = 0, height = 0, samples = 0;
    GLenum colorFormat = GL_RGBA16F;
    bool colorIsTexture = false;

    void release() {
        if (!framebuffer) return;
        glDeleteFramebuffers(1, &framebuffer);
        if (colorIsTexture) glDeleteTextures(1, &color);
        else glDeleteRenderbuffers(1, &color);
        glDeleteRenderbuffers(1, &depth);
        framebuffer = color = depth = 0;
    }

    // (Re)allocates for the size; a texture colour attachment is single-sampled.
    void ensure(int w, int h, int s, GLenum format, bool texture) {
        if (framebuffer && w == width && h == height && s == samples && format == colorFormat) return;
        release();
        width = w, height = h, samples = s, colorFormat = format, colorIsTexture = texture;
        glGenFramebuffers(1, &framebuffer);
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        if (texture) {
            glGenTextures(1, &color);
            glBindTexture(GL_TEXTURE_2D, color);
            glTexImage2D(GL_TEXTURE_2D, 0, GLint(format), w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
        } else {
            glGenRenderbuffers(1, &color);
            glBindRenderbuffer(GL_RENDERBUFFER, color);
            glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, format, w, h);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
        }
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw Error("the OpenGL framebuffer of " + std::to_string(w) + "x" + std::to_string(h) + " with " +
                        std::to_string(s) + " samples is incomplete");
    }
};

GLuint makeTexture(int width, int height, const std::vector<glm::vec3>& texels, bool mipmaps, GLenum wrapS, GLenum wrapT) {
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB16F, width, height, 0, GL_RGB, GL_FLOAT, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(wrapS));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(wrapT));
    if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
    return texture;
}

// The direction of lat-long coordinates (s, t) as scene.frag.glsl reads them.
glm::vec3 latLongDirection(float s, float t) {
    const float theta = kPi * t, phi = 2.0f * kPi * s;
    const float sinTheta = std::sin(theta);
    return {-sinTheta * std::sin(phi), std::cos(theta), sinTheta * std::cos(phi)};
}

// Order-2 spherical-harmonic basis in the order scene.frag.glsl combines it, without the
// normalisation constants (those go into the coefficients).
std::array<float, 9> shBasis(const glm::vec3& n) {
    return {1.0f, n.y, n.z, n.x, n.x * n.y, n.y * n.z, 3.0f * n.z * n.z - 1.0f, n.x * n.z, n.x * n.x - n.y * n.y};
}

// The constant of each basis function (Y_lm = k * basis) and the band's convolution with the
// clamped cosine (Ramamoorthi and Hanrahan 2001), divided by pi: irradiance / pi.
constexpr std::array<float, 9> kShConstant = {0.282095f, 0.488603f, 0.488603f, 0.488603f, 1.092548f,
                                              1.092548f, 0.315392f, 1.092548f, 0.546274f};
constexpr std::array<float, 9> kShBand = {1.0f, 2.0f / 3.0f, 2.0f / 3.0f, 2.0f / 3.0f, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f};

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

// "name[index]", the uniform of an array element. Appending (rather than operator+ on
// temporaries) also keeps GCC 12 at -O3 from a false -Wrestrict (its bug 105329).
std::string element(const char* name, std::size_t index) {
    std::string result(name);
    result += '[';
    result += std::to_string(index);
    result += ']';
    return result;
}

glm::mat4 lookAtDirection(const glm::vec3& eye, const glm::vec3& direction) {
    const glm::vec3 up = std::abs(direction.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    return glm::lookAt(eye, eye + direction, up);
}

// What decides the shadow maps: every caster and every light. Equal signatures give equal maps.
struct ShadowSignature {
    std::vector<std::pair<const Shape*, glm::mat4>> casters;
    std::vector<float> lights;
    int size = 0;
    bool operator==(const ShadowSignature&) const = default;
};

}  // namespace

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

struct SceneRenderer::State {
    ShaderProgram mask, shadow, lines, background, present;
    // One scene program per distinct material source (MaterialPreview::shader): scene.frag.glsl
    // with it at <material>; kDefaultMaterialSource's is made first.
    std::unordered_map<std::string, ShaderProgram> scenePrograms;
    GLuint emptyVao = 0;  // full-screen passes make their vertices in the shader

    std::unordered_map<const Shape*, GpuMesh> meshes;
    // Shapes with level of detail, and the buffers of their pieces by piece.
    std::unordered_map<const Shape*, ViewShape> viewShapes;
    std::unordered_map<const TriangleMesh*, GpuMesh> pieces;
    std::vector<GpuMesh*> drawList;  // scratch of instanceMeshes()
    std::unordered_map<const Shape*, RaycastShape> raycastShapes;
    // One program per distinct shaderShape() source and material source: raycast.frag.glsl
    // with them at <shape> and <material>. Keyed by the two joined with a NUL.
    std::unordered_map<std::string, ShaderProgram> raycastPrograms;
    std::filesystem::path shaderFolder;
    GLuint cubeVao = 0, cubeVertices = 0, cubeIndices = 0;  // the unit cube, outward winding
    bool raycastEnabled = true;  // the current frame's DrawOptions::raycast
    int shadowMapSize = 1024;    // and its DrawOptions::shadowMapSize
    // Baked textures by texture, holding it so that its address is not reused while cached.
    struct GpuTexture {
        std::shared_ptr<const Texture> source;
        GLuint id = 0;
        std::uint64_t lastUsed = 0;
    };
    std::unordered_map<const Texture*, GpuTexture> textures;
    std::uint64_t frame = 0;
    FrameStats stats;

    const Light* bakedEnvironment = nullptr;
    GLuint environmentTexture = 0;
    float environmentLevels = 1.0f;
    std::array<glm::vec3, 9> irradianceSH{};
    GLuint blackTexture = 0;  // bound where a sampler must have something

    Target multisampled, resolved, maskTarget;
    GLuint presentTexture = 0;
    int maxSamples = 1;

    GLuint shadowArray = 0, shadowFramebuffer = 0;
    int shadowLayersAllocated = 0, shadowSizeAllocated = 0;
    ShadowSignature shadowSignature;

    GLuint lineVao = 0, lineBuffer = 0;

    explicit State(const std::filesystem::path& folder)
        : mask(folder, "scene.vert.glsl", "mask.frag.glsl"),
          shadow(folder, "shadow.vert.glsl", "shadow.frag.glsl"), lines(folder, "lines.vert.glsl", "lines.frag.glsl"),
          background(folder, "fullscreen.vert.glsl", "background.frag.glsl"),
          present(folder, "fullscreen.vert.glsl", "present.frag.glsl"), shaderFolder(folder) {
        sceneProgram(kDefaultMaterialSource);
        glGenVertexArrays(1, &emptyVao);
        glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
        blackTexture = makeTexture(1, 1, {glm::vec3(0.0f)}, false, GL_REPEAT, GL_REPEAT);
        glGenVertexArrays(1, &lineVao);
        glGenBuffers(1, &lineBuffer);
        glBindVertexArray(lineVao);
        glBindBuffer(GL_ARRAY_BUFFER, lineBuffer);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                              reinterpret_cast<const void*>(offsetof(LineVertex, color)));
        glBindVertexArray(0);
        makeCube();
        checkErrors("setting up the scene renderer");
    }

    void makeCube() {
        const float corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
        // Counter-clockwise seen from outside.
        const std::uint32_t indices[36] = {0, 3, 2, 0, 2, 1, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                           3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
        glGenVertexArrays(1, &cubeVao);
        glBindVertexArray(cubeVao);
        glGenBuffers(1, &cubeVertices);
        glBindBuffer(GL_ARRAY_BUFFER, cubeVertices);
        glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
        glGenBuffers(1, &cubeIndices);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cubeIndices);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof indices, indices, GL_STATIC_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
        glBindVertexArray(0);
    }

    ~State() {
        for (auto& [shape, mesh] : meshes) mesh.release();
        for (auto& [piece, mesh] : pieces) mesh.release();
        for (auto& [texture, entry] : textures) glDeleteTextures(1, &entry.id);
        if (environmentTexture) glDeleteTextures(1, &environmentTexture);
        glDeleteTextures(1, &blackTexture);
        if (presentTexture) glDeleteTextures(1, &presentTexture);
        multisampled.release();
        resolved.release();
        maskTarget.release();
        if (shadowArray) glDeleteTextures(1, &shadowArray);
        if (shadowFramebuffer) glDeleteFramebuffers(1, &shadowFramebuffer);
        glDeleteVertexArrays(1, &lineVao);
        glDeleteBuffers(1, &lineBuffer);
        glDeleteVertexArrays(1, &emptyVao);
        glDeleteVertexArrays(1, &cubeVao);
        glDeleteBuffers(1, &cubeVertices);
        glDeleteBuffers(1, &cubeIndices);
    }

    // -----------------------------------------------------------------------------------------
    // Geometry

    // The ray-cast form of a shape, or null if it has none (or ray-casting is off this frame).
    RaycastShape* raycast(const std::shared_ptr<const Shape>& shape) {
        if (!raycastEnabled) return nullptr;
        auto it = raycastShapes.find(shape.get());
        if (it == raycastShapes.end()) {
            if (shape->triangles()) return nullptr;
            std::optional<ShaderShape> shader = shape->shaderShape();
            if (!shader) return nullptr;
            if (shader->parameters.size() > ShaderShape::kMaxParameters)
                throw Error("a shape's shaderShape() has " + std::to_string(shader->parameters.size()) + " parameters; at most " +
                            std::to_string(ShaderShape::kMaxParameters) + " are allowed");
            it = raycastShapes.emplace(shape.get(), RaycastShape{shape, std::move(*shader), shape->bounds()}).first;
        }
        it->second.lastUsed = frame;
        return &it->second;
    }

    // Samplers of different types must never share a unit, even in passes that sample none of
    // them (the shadow pass): give each its unit once, when the program is made.
    static void assignSamplerUnits(const ShaderProgram& program) {
        program.use();
        program.set("colorTexture", 0);
        program.set("specularTexture", 1);
        program.set("shadowMaps", 2);
        program.set("environmentMap", 3);
    }

    const ShaderProgram& sceneProgram(const std::string& material) {
        auto it = scenePrograms.find(material);
        if (it == scenePrograms.end()) {
            it = scenePrograms
                     .emplace(material, ShaderProgram(shaderFolder, "scene.vert.glsl", "scene.frag.glsl",
                                                      {{"material", "MaterialPreview::shader source", material}}))
                     .first;
            assignSamplerUnits(it->second);
        }
        return it->second;
    }

    // The mask and shadow passes shade nothing: any material source does, the default one.
    ShaderProgram& raycastProgram(const RaycastShape& entry, const std::string& material = kDefaultMaterialSource) {
        std::string key = entry.shader.source;
        key += '\0';
        key += material;
        auto it = raycastPrograms.find(key);
        if (it == raycastPrograms.end()) {
            it = raycastPrograms
                     .emplace(std::move(key),
                              ShaderProgram(shaderFolder, "raycast.vert.glsl", "raycast.frag.glsl",
                                            {{"shape", "Shape::shaderShape() source", entry.shader.source},
                                             {"material", "MaterialPreview::shader source", material}}))
                     .first;
            assignSamplerUnits(it->second);
        }
        return it->second;
    }

    // Draws a ray-cast shape's bounding box with its program (already in use, with the
    // camera's or the light's uniforms set): back faces only, so that the box also covers the
    // view when the eye is inside it.
    void drawRaycast(const ShaderProgram& program, const RaycastShape& entry, const Instance& instance,
                     const glm::mat4& clipFromWorld, glm::vec2 viewport, int mode) {
        for (std::size_t i = 0; i < ShaderShape::kMaxParameters; ++i)
            program.set(element("shapeParameters", i),
                        i < entry.shader.parameters.size() ? entry.shader.parameters[i] : 0.0f);
        program.set("boundsLower", entry.bounds.lower);
        program.set("boundsExtent", glm::max(entry.bounds.extent(), glm::vec3(1e-6f)));
        program.set("clipFromWorld", clipFromWorld);
        program.set("worldFromClip", glm::inverse(clipFromWorld));
        program.set("localFromWorld", glm::inverse(instance.worldFromLocal));
        program.set("viewportSize", viewport);
        program.set("mode", mode);
        setInstance(program, instance);
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        glBindVertexArray(cubeVao);
        glDrawElements(GL_TRIANGLES, 36, GL_UNSIGNED_INT, nullptr);
        glDisable(GL_CULL_FACE);
    }

    GpuMesh& mesh(const std::shared_ptr<const Shape>& shape) {
        auto it = meshes.find(shape.get());
        if (it == meshes.end()) it = meshes.emplace(shape.get(), upload(shape)).first;
        it->second.lastUsed = frame;
        return it->second;
    }

    GpuMesh upload(const std::shared_ptr<const Shape>& shape) {
        const TriangleMesh* triangles = shape->triangles();
        if (triangles) return upload(shape, *triangles);
        const auto view = viewShapes.find(shape.get());
        if (view != viewShapes.end() && view->second.hasViewForm) return uploadShadowCaster(shape);
        return upload(shape, shape->tessellate(tessellationTolerance(shape->bounds())));
    }

    // A shape with level of detail shows the camera its view pieces: its one mesh is drawn only
    // into the shadow maps. There a texel (about the diagonal over the map's size for a
    // directional light) is all the detail that shows, and the mesh must stay small enough to
    // redraw into every layer when a light moves: the finest tolerance, halving from a coarse
    // one, whose mesh has at most kMaxShadowCasterTriangles. Surfaces that receive shadows from
    // it look their shadow up that tolerance further off the surface (shadowSlack).
    GpuMesh uploadShadowCaster(const std::shared_ptr<const Shape>& shape) {
        const Bounds3 bounds = shape->bounds();
        const float diagonal = bounds.empty() ? 1.0f : glm::length(bounds.extent());
        const float finest = std::max(tessellationTolerance(bounds), diagonal / float(std::max(shadowMapSize, 1)));
        float tolerance = std::max(finest, diagonal / 16.0f);
        TriangleMesh caster = shape->tessellate(tolerance);
        while (tolerance > finest) {
            const float finer = std::max(0.5f * tolerance, finest);
            TriangleMesh candidate = shape->tessellate(finer);
            if (candidate.triangleCount() > kMaxShadowCasterTriangles) break;
            caster = std::move(candidate);
            tolerance = finer;
        }
        GpuMesh gpu = upload(shape, caster);
        gpu.casterTolerance = tolerance;
        return gpu;
    }

    // The view for a shape's level of detail: the eye in its local space, the pixels per
    // local unit (the instance's scale included) and the frustum.
    static ShapeView shapeView(const Instance& instance, const glm::mat4& worldFromEye, const glm::mat4& clipFromWorld,
                               const glm::mat4& projection, int viewportHeight, const DrawOptions& options) {
        ShapeView result;
        const glm::mat4 localFromWorld = glm::inverse(instance.worldFromLocal);
        result.eye = glm::vec3(localFromWorld * worldFromEye[3]);
        const float scale = std::cbrt(std::abs(glm::determinant(glm::mat3(instance.worldFromLocal))));
        result.pixelsPerUnit = 0.5f * float(viewportHeight) * std::abs(projection[1][1]) * scale;
        result.orthographic = projection[3][3] == 1.0f;
        result.pixelError = options.pixelError;
        result.clipFromLocal = clipFromWorld * instance.worldFromLocal;
        result.triangleBudget = options.triangleBudget;
        return result;
    }

    // Asks shapes with a view-dependent form for each instance's view of them and uploads the
    // pieces not yet on the GPU (Shape::viewTessellation).
    void updateViewMeshes(const EvaluatedScene& scene, const glm::mat4& worldFromEye, const glm::mat4& clipFromWorld,
                          const glm::mat4& projection, int viewportHeight, const DrawOptions& options) {
        for (std::size_t index = 0; index < scene.instances.size(); ++index) {
            const Instance& instance = scene.instances[index];
            const Shape* shape = instance.shape.get();
            if (raycast(instance.shape) || shape->triangles()) continue;
            auto [it, isNew] = viewShapes.try_emplace(shape);
            ViewShape& entry = it->second;
            entry.lastUsed = frame;
            if (isNew) entry.shape = instance.shape;
            else if (!entry.hasViewForm) continue;
            const ShapeView view = State::shapeView(instance, worldFromEye, clipFromWorld, projection, viewportHeight, options);
            auto [seen, firstTime] = entry.instances.try_emplace(index);
            InstanceView& instanceView = seen->second;
            if (firstTime || !(instanceView.view == view)) {
                const ViewPieces viewPieces = shape->viewTessellation(view);
                if (isNew && viewPieces.empty()) {
                    entry.instances.clear();  // no view-dependent form: drawn as any shape
                    continue;
                }
                entry.hasViewForm = true;
                instanceView.view = view;
                std::vector<GpuMesh*> resident;
                resident.reserve(viewPieces.size());
                for (const std::shared_ptr<const TriangleMesh>& piece : viewPieces) {
                    auto found = pieces.find(piece.get());
                    if (found == pieces.end()) {
                        GpuMesh gpu = upload(instance.shape, *piece);
                        gpu.piece = piece;
                        found = pieces.emplace(piece.get(), std::move(gpu)).first;
                    }
                    resident.push_back(&found->second);
                }
                if (resident != instanceView.pieces) ++stats.viewMeshUpdates;
                instanceView.pieces = std::move(resident);
            }
            instanceView.lastUsed = frame;
            for (GpuMesh* piece : instanceView.pieces) piece->lastUsed = frame;
            // Its view-independent mesh, drawn into the shadow maps, stays while the shape does.
            if (const auto caster = meshes.find(shape); caster != meshes.end()) caster->second.lastUsed = frame;
        }
    }

    // What instance number `index` draws in the camera's passes: its view pieces inside the
    // frustum, nearest first (so that early depth tests spare the shading of what is hidden),
    // or its shape's one mesh. Valid until the next call.
    const std::vector<GpuMesh*>& instanceMeshes(const EvaluatedScene& scene, std::size_t index, const glm::mat4& clipFromWorld,
                                                const glm::vec3& eye) {
        const Instance& instance = scene.instances[index];
        drawList.clear();
        const InstanceView* view = nullptr;
        if (const auto shape = viewShapes.find(instance.shape.get()); shape != viewShapes.end() && shape->second.hasViewForm)
            if (const auto found = shape->second.instances.find(index); found != shape->second.instances.end()) view = &found->second;
        if (!view) {
            drawList.push_back(&mesh(instance.shape));
            return drawList;
        }
        const glm::mat4 clipFromLocal = clipFromWorld * instance.worldFromLocal;
        const glm::vec3 localEye = glm::vec3(glm::inverse(instance.worldFromLocal) * glm::vec4(eye, 1.0f));
        std::vector<std::pair<float, GpuMesh*>> visible;
        for (GpuMesh* piece : view->pieces) {
            if (outsideClipVolume(piece->bounds, clipFromLocal)) {
                ++stats.viewPiecesCulled;
                continue;
            }
            const glm::vec3 nearest = glm::clamp(localEye, piece->bounds.lower, piece->bounds.upper);
            visible.emplace_back(glm::length(nearest - localEye), piece);
        }
        std::stable_sort(visible.begin(), visible.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& entry : visible) drawList.push_back(entry.second);
        stats.viewPiecesDrawn += visible.size();
        return drawList;
    }

    GpuMesh upload(const std::shared_ptr<const Shape>& shape, const TriangleMesh& m) {
        GpuMesh gpu;
        gpu.shape = shape;
        gpu.triangles = m.triangleCount();
        gpu.bounds = m.bounds();
        gpu.diagonal = std::max(glm::length(gpu.bounds.extent()), 1e-6f);

        // Without vertex normals the renderer shades with the face normal, and without uvs it
        // gives each triangle (0,0), (1,0), (0,1): both need a vertex per triangle corner.
        const bool perCorner = m.normals.empty() || m.uvs.empty();
        std::vector<Vertex> vertices;
        std::vector<std::uint32_t> cornerIndex;  // per triangle corner: its vertex
        if (perCorner) {
            vertices.reserve(m.indices.size());
            constexpr glm::vec2 kDefaultUv[3] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
            for (std::size_t t = 0; t < gpu.triangles; ++t) {
                const std::uint32_t* i = &m.indices[3 * t];
                const glm::vec3 faceNormal =
                    glm::cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]);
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
            if (gpu.slots.empty() || gpu.slots.back().slot != slot)
                gpu.slots.push_back({slot, GLsizei(indices.size()), 0});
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
        ++stats.meshUploads;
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
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<const void*>(offsetof(LineVertex, color)));
        glBindVertexArray(0);
        gpu.normalVertices = GLsizei(lineVertices.size());
    }

    // Erases the entries of a cache the current frame did not use, releasing each.
    template <class Cache, class Release>
    void dropUnused(Cache& cache, const Release& release) {
        std::erase_if(cache, [&](const auto& entry) {
            if (entry.second.lastUsed == frame) return false;
            release(entry.second);
            return true;
        });
    }

    // Drops the buffers of shapes the last drawn scene no longer uses (animated geometry's
    // old shapes), and of pieces and textures it no longer shows.
    void evictUnused() {
        const auto nothing = [](const auto&) {};
        dropUnused(meshes, [](const GpuMesh& gpu) { gpu.release(); });
        dropUnused(raycastShapes, nothing);
        dropUnused(viewShapes, nothing);
        // Views of instances gone (their pieces may be released below).
        for (auto& [shape, entry] : viewShapes) dropUnused(entry.instances, nothing);
        // A piece stays while a selection holds it; the shape caches dropped ones itself.
        dropUnused(pieces, [](const GpuMesh& gpu) { gpu.release(); });
        // A material may give a new texture with every preview() (the default
        // Material::preview() does): those must not pile up while the scene animates.
        dropUnused(textures, [](const GpuTexture& texture) { glDeleteTextures(1, &texture.id); });
        stats.residentMeshes = meshes.size();
        stats.residentPieces = pieces.size();
        stats.residentTextures = textures.size();
        stats.raycastShapes = raycastShapes.size();
    }

    // -----------------------------------------------------------------------------------------
    // Textures and the environment

    GLuint texture(const std::shared_ptr<const Texture>& source) {
        if (!source) return blackTexture;
        auto it = textures.find(source.get());
        if (it != textures.end()) {
            it->second.lastUsed = frame;
            return it->second.id;
        }
        glm::ivec2 size = source->resolution();
        if (size.x <= 0 || size.y <= 0) size = {kProceduralTextureSize, kProceduralTextureSize};
        size = glm::min(size, glm::ivec2(kMaxImageSide));
        // Texel centres in uv, row 0 at v near 0 (OpenGL's first row is the bottom one).
        std::vector<glm::vec3> texels(std::size_t(size.x) * std::size_t(size.y));
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                TextureCoord coord;
                coord.uv = {(float(x) + 0.5f) / float(size.x), (float(y) + 0.5f) / float(size.y)};
                texels[std::size_t(y) * std::size_t(size.x) + std::size_t(x)] = source->eval(coord);
            }
        const GLuint id = makeTexture(size.x, size.y, texels, size.x > 1 || size.y > 1, GL_REPEAT, GL_REPEAT);
        textures.emplace(source.get(), GpuTexture{source, id, frame});
        return id;
    }

    void bakeEnvironment(const Light* environment) {
        if (environment == bakedEnvironment) return;
        bakedEnvironment = environment;
        if (environmentTexture) glDeleteTextures(1, &environmentTexture);
        environmentTexture = 0;
        irradianceSH.fill(glm::vec3(0.0f));
        if (!environment) return;
        std::vector<glm::vec3> texels(std::size_t(kEnvironmentWidth) * kEnvironmentHeight);
        std::array<glm::dvec3, 9> projection{};
        for (int y = 0; y < kEnvironmentHeight; ++y) {
            const float t = (float(y) + 0.5f) / float(kEnvironmentHeight);
            // Solid angle of a texel: sin(theta) dtheta dphi.
            const double solidAngle = std::sin(kPi * t) * (kPi / kEnvironmentHeight) * (2.0 * kPi / kEnvironmentWidth);
            for (int x = 0; x < kEnvironmentWidth; ++x) {
                const glm::vec3 d = latLongDirection((float(x) + 0.5f) / float(kEnvironmentWidth), t);
                glm::vec3 radiance = environment->environment(d);
                if (!std::isfinite(radiance.x) || !std::isfinite(radiance.y) || !std::isfinite(radiance.z)) radiance = glm::vec3(0.0f);
                texels[std::size_t(y) * kEnvironmentWidth + std::size_t(x)] = radiance;
                const std::array<float, 9> basis = shBasis(d);
                for (int k = 0; k < 9; ++k)
                    projection[std::size_t(k)] += glm::dvec3(radiance) * double(basis[std::size_t(k)] * kShConstant[std::size_t(k)]) * solidAngle;
            }
        }
        for (int k = 0; k < 9; ++k)
            irradianceSH[std::size_t(k)] = glm::vec3(projection[std::size_t(k)]) * (kShBand[std::size_t(k)] * kShConstant[std::size_t(k)]);
        // Row 0 is t = 0 (+y): the lat-long lookup's t runs down from the top as texture t does.
        environmentTexture = makeTexture(kEnvironmentWidth, kEnvironmentHeight, texels, true, GL_REPEAT, GL_CLAMP_TO_EDGE);
        environmentLevels = std::floor(std::log2(float(kEnvironmentWidth))) + 1.0f;
    }

    // -----------------------------------------------------------------------------------------
    // Shadows

    struct ShadowLight {
        LightPreview preview;
        int firstLayer = -1;
        float texelAngle = 0.0f;  // world size of a texel: this (directional) or this * distance (point)
        glm::mat4 matrix{1.0f};   // directional: clip from world of its layer
        glm::vec2 depthParams{0.0f};  // point: projection[2][2] and [3][2] of its faces
    };

    std::vector<ShadowLight> gatherLights(const EvaluatedScene& scene, const DrawOptions& options) {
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

    void drawShadows(const EvaluatedScene& scene, const std::vector<glm::mat4>& matrices, const DrawOptions& options) {
        ShadowSignature signature;
        signature.size = options.shadowMapSize;
        for (const Instance& instance : scene.instances)
            if (instance.lightIndex < 0) signature.casters.emplace_back(instance.shape.get(), instance.worldFromLocal);
        for (const glm::mat4& m : matrices)
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) signature.lights.push_back(m[c][r]);
        stats.shadowsRedrawn = false;
        if (matrices.empty() || (signature == shadowSignature && shadowArray)) return;
        shadowSignature = std::move(signature);
        stats.shadowsRedrawn = true;
        stats.shadowTriangles = 0;

        const int layers = int(matrices.size());
        if (!shadowArray || layers > shadowLayersAllocated || options.shadowMapSize != shadowSizeAllocated) {
            if (shadowArray) glDeleteTextures(1, &shadowArray);
            glGenTextures(1, &shadowArray);
            glBindTexture(GL_TEXTURE_2D_ARRAY, shadowArray);
            glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT32F, options.shadowMapSize, options.shadowMapSize, layers, 0,
                         GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
            shadowLayersAllocated = layers;
            shadowSizeAllocated = options.shadowMapSize;
        }
        if (!shadowFramebuffer) glGenFramebuffers(1, &shadowFramebuffer);
        glBindFramebuffer(GL_FRAMEBUFFER, shadowFramebuffer);
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
        glViewport(0, 0, options.shadowMapSize, options.shadowMapSize);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        // Slope-scaled bias against self-shadowing ("acne").
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(2.0f, 4.0f);
        shadow.use();
        for (int layer = 0; layer < layers; ++layer) {
            glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, shadowArray, 0, layer);
            glClear(GL_DEPTH_BUFFER_BIT);
            shadow.set("clipFromWorld", matrices[std::size_t(layer)]);
            for (const Instance& instance : scene.instances) {
                // Area lights' own surfaces do not block their light (nor, here, others').
                if (instance.lightIndex >= 0 || raycast(instance.shape)) continue;
                const GpuMesh& gpu = mesh(instance.shape);
                if (layer == 0) stats.shadowTriangles += gpu.triangles;
                shadow.set("worldFromLocal", instance.worldFromLocal);
                glBindVertexArray(gpu.vao);
                glDrawElements(GL_TRIANGLES, GLsizei(3 * gpu.triangles), GL_UNSIGNED_INT, nullptr);
            }
            const glm::vec2 viewport(float(options.shadowMapSize));
            for (const Instance& instance : scene.instances) {
                if (instance.lightIndex >= 0) continue;
                if (RaycastShape* entry = raycast(instance.shape)) {
                    const ShaderProgram& program = raycastProgram(*entry);
                    program.use();
                    drawRaycast(program, *entry, instance, matrices[std::size_t(layer)], viewport, 2);
                    shadow.use();
                }
            }
        }
        glDisable(GL_POLYGON_OFFSET_FILL);
        checkErrors("drawing shadow maps");
    }

    // -----------------------------------------------------------------------------------------
    // Passes

    struct Camera3 {
        glm::mat4 clipFromWorld, worldFromEye;
        bool orthographic;
    };

    Camera3 cameraMatrices(const EvaluatedScene& scene, const View& view) {
        const glm::mat4 worldFromEye = view.worldFromCamera * view.camera->parentFromEye();
        const glm::mat4 eyeFromWorld = glm::inverse(worldFromEye);
        const glm::vec2 range = depthRange(scene.bounds, eyeFromWorld);
        const glm::mat4 projection = view.camera->projection(float(view.width) / float(view.height), range.x, range.y);
        return {projection * eyeFromWorld, worldFromEye, projection[3][3] == 1.0f};
    }

    // How much further off the surface an instance looks its shadows up: its own shadow
    // caster's tolerance (world units) when it has one apart from what the camera sees.
    float shadowSlack(const Instance& instance) const {
        const auto it = meshes.find(instance.shape.get());
        if (it == meshes.end() || it->second.casterTolerance == 0.0f) return 0.0f;
        return it->second.casterTolerance * std::cbrt(std::abs(glm::determinant(glm::mat3(instance.worldFromLocal))));
    }

    void setInstance(const ShaderProgram& program, const Instance& instance) {
        const glm::mat3 linear(instance.worldFromLocal);
        program.set("worldFromLocal", instance.worldFromLocal);
        program.set("normalMatrix", glm::transpose(glm::inverse(linear)));
        // Mirroring transforms turn the winding around: keep gl_FrontFacing meaning "outside".
        glFrontFace(glm::determinant(linear) < 0.0f ? GL_CW : GL_CCW);
    }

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

    void bindMaterial(const ShaderProgram& scene, const MaterialPreview& preview) {
        int model = kDiffuse;
        switch (preview.model) {
            case MaterialPreview::Model::Diffuse: model = kDiffuse; break;
            case MaterialPreview::Model::Glossy: model = kGlossy; break;
            case MaterialPreview::Model::Mirror: model = kMirror; break;
            case MaterialPreview::Model::Glass: model = kGlass; break;
            case MaterialPreview::Model::Emissive: model = kEmissive; break;
        }
        scene.set("model", model);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, texture(preview.color));
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, texture(preview.specular));
        scene.set("alpha", std::max(preview.roughness * preview.roughness, 1e-3f));
        scene.set("ior", preview.ior);
        scene.set("emissionScale", preview.emissionScale);
        if (preview.shader) {
            const std::vector<float>& parameters = preview.shader->parameters;
            if (parameters.size() > MaterialShader::kMaxParameters)
                throw Error("a material's preview() shader has " + std::to_string(parameters.size()) +
                            " parameters; at most " + std::to_string(MaterialShader::kMaxParameters) + " are allowed");
            for (std::size_t i = 0; i < MaterialShader::kMaxParameters; ++i)
                scene.set(element("materialParameters", i), i < parameters.size() ? parameters[i] : 0.0f);
        }
    }

    void drawScene(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
        ++frame;
        raycastEnabled = options.raycast;
        shadowMapSize = options.shadowMapSize;
        stats.instances = scene.instances.size();
        stats.triangles = 0;
        stats.viewPiecesDrawn = stats.viewPiecesCulled = 0;
        bakeEnvironment(scene.environment);
        const Camera3 camera = cameraMatrices(scene, view);
        updateViewMeshes(scene, camera.worldFromEye, camera.clipFromWorld, camera.clipFromWorld * camera.worldFromEye, view.height, options);
        std::vector<ShadowLight> lights = gatherLights(scene, options);
        const std::vector<glm::mat4> matrices = shadowMatrices(scene, lights, options.shadowMapSize);
        drawShadows(scene, matrices, options);

        const int samples = std::clamp(options.samples, 1, std::max(maxSamples, 1));
        multisampled.ensure(view.width, view.height, samples, GL_RGBA16F, false);
        resolved.ensure(view.width, view.height, 1, GL_RGBA16F, true);
        glBindFramebuffer(GL_FRAMEBUFFER, multisampled.framebuffer);
        glViewport(0, 0, view.width, view.height);

        // The environment behind everything.
        glDisable(GL_DEPTH_TEST);
        glDepthMask(GL_FALSE);
        background.use();
        background.set("worldFromClip", glm::inverse(camera.clipFromWorld));
        background.set("hasEnvironment", environmentTexture != 0);
        background.set("environmentMap", 0);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, environmentTexture ? environmentTexture : blackTexture);
        glBindVertexArray(emptyVao);
        glDrawArrays(GL_TRIANGLES, 0, 3);

        glDepthMask(GL_TRUE);
        glClear(GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        glEnable(GL_MULTISAMPLE);

        // What every shading program needs this frame; set on each when it is first used.
        const auto setFrameUniforms = [&](const ShaderProgram& program) {
        program.set("clipFromWorld", camera.clipFromWorld);
        program.set("eyePosition", glm::vec3(camera.worldFromEye[3]));
        program.set("viewDirection", glm::normalize(-glm::vec3(camera.worldFromEye[2])));
        program.set("orthographic", camera.orthographic);
        program.set("colorTexture", 0);
        program.set("specularTexture", 1);
        program.set("shadowMaps", 2);
        program.set("environmentMap", 3);
        program.set("shadowsEnabled", options.shadows && shadowArray != 0);
        program.set("lightCount", int(lights.size()));
        for (std::size_t i = 0; i < lights.size(); ++i) {
            const LightPreview& p = lights[i].preview;
            const bool point = p.kind == LightPreview::Kind::Point;
            const glm::vec3 axis = glm::dot(p.direction, p.direction) > 0.0f ? glm::normalize(p.direction) : glm::vec3(0.0f);
            program.set(element("lightPosition", i), point ? glm::vec4(p.position, 1.0f) : glm::vec4(axis, 0.0f));
            program.set(element("lightAxis", i), glm::vec4(point ? axis : glm::vec3(0.0f), p.twoSided ? 1.0f : 0.0f));
            program.set(element("lightIntensity", i), p.intensity);
            program.set(element("lightShadowLayer", i), lights[i].firstLayer);
            program.set(element("lightTexel", i), lights[i].texelAngle);
            program.set(element("lightShadowMatrix", i), lights[i].matrix);
            program.set(element("lightDepthParams", i), lights[i].depthParams);
        }
        program.set("hasEnvironment", environmentTexture != 0);
        program.set("environmentLevels", environmentLevels);
        for (std::size_t k = 0; k < 9; ++k) program.set(element("irradianceSH", k), irradianceSH[k]);
        };
        glActiveTexture(GL_TEXTURE2);
        glBindTexture(GL_TEXTURE_2D_ARRAY, shadowArray);
        glActiveTexture(GL_TEXTURE3);
        glBindTexture(GL_TEXTURE_2D, environmentTexture ? environmentTexture : blackTexture);
        // Frame uniforms are set on each program when it is first used this frame.
        std::vector<const ShaderProgram*> prepared;
        const auto useProgram = [&](const ShaderProgram& program) {
            program.use();
            if (std::find(prepared.begin(), prepared.end(), &program) == prepared.end()) {
                setFrameUniforms(program);
                prepared.push_back(&program);
            }
        };

        // Ray-cast shapes first, each type's program in turn.
        for (const Instance& instance : scene.instances) {
            RaycastShape* entry = raycast(instance.shape);
            if (!entry) continue;
            const MaterialPreview preview = instance.lightIndex >= 0 ? MaterialPreview{} : instance.materialBySlot[0]->preview();
            const ShaderProgram& caster = raycastProgram(*entry, materialSource(preview));
            useProgram(caster);
            if (instance.lightIndex >= 0) {
                // The outside of a ray-cast light is its front: the side its preview's lobe
                // faces, else any (a sphere's every side).
                const std::optional<LightPreview> preview = scene.lights[std::size_t(instance.lightIndex)]->preview();
                const glm::vec3 axis = preview && glm::dot(preview->direction, preview->direction) > 0.0f ? preview->direction
                                                                                                         : glm::vec3(0.0f, 1.0f, 0.0f);
                setLightSurface(caster, scene, instance, glm::transpose(glm::mat3(instance.worldFromLocal)) * axis);
            } else {
                bindMaterial(caster, preview);
            }
            caster.set("subsamples", samples > 1 ? 4 : 1);
            if (samples > 1) glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
            drawRaycast(caster, *entry, instance, camera.clipFromWorld, glm::vec2(view.width, view.height), 0);
            glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
        }
        const glm::vec3 eye(camera.worldFromEye[3]);
        for (std::size_t index = 0; index < scene.instances.size(); ++index) {
            const Instance& instance = scene.instances[index];
            if (raycast(instance.shape)) continue;
            // Materials are looked up once per instance and slot, not once per piece.
            std::vector<std::optional<MaterialPreview>> previews(instance.materialBySlot.size());
            std::uint32_t boundSlot = ~0u;
            for (GpuMesh* gpu : instanceMeshes(scene, index, camera.clipFromWorld, eye)) {
                glBindVertexArray(gpu->vao);
                stats.triangles += gpu->triangles;
                if (instance.lightIndex >= 0) {
                    const ShaderProgram& program = sceneProgram(kDefaultMaterialSource);
                    useProgram(program);
                    setInstance(program, instance);
                    setLightSurface(program, scene, instance, gpu->firstFaceNormal);
                    glDrawElements(GL_TRIANGLES, GLsizei(3 * gpu->triangles), GL_UNSIGNED_INT, nullptr);
                    continue;
                }
                for (const SlotRange& range : gpu->slots) {
                    const std::size_t slot = std::min<std::size_t>(range.slot, instance.materialBySlot.size() - 1);
                    if (slot != boundSlot) {
                        if (!previews[slot]) previews[slot] = instance.materialBySlot[slot]->preview();
                        const ShaderProgram& program = sceneProgram(materialSource(*previews[slot]));
                        useProgram(program);
                        setInstance(program, instance);
                        program.set("shadowSlack", shadowSlack(instance));
                        bindMaterial(program, *previews[slot]);
                        boundSlot = std::uint32_t(slot);
                    }
                    glDrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                                   reinterpret_cast<const void*>(std::size_t(range.first) * sizeof(std::uint32_t)));
                }
            }
        }
        glFrontFace(GL_CCW);
        checkErrors("drawing the scene");
        drawOverlays(scene, camera, lights, options);

        // Resolve the samples (a box filter over each pixel, in linear radiance).
        glBindFramebuffer(GL_READ_FRAMEBUFFER, multisampled.framebuffer);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved.framebuffer);
        glBlitFramebuffer(0, 0, view.width, view.height, 0, 0, view.width, view.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        checkErrors("resolving the multisampled image");
        evictUnused();
    }

    void drawOverlays(const EvaluatedScene& scene, const Camera3& camera, const std::vector<ShadowLight>& lights,
                      const DrawOptions& options) {
        if (!options.wireframe && !options.normals && !options.bounds && !options.lights) return;
        const glm::vec3 eye(camera.worldFromEye[3]);
        lines.use();
        lines.set("clipFromWorld", camera.clipFromWorld);
        if (options.wireframe) {
            // Pulled towards the viewer so that edges win the depth test against their faces.
            glEnable(GL_POLYGON_OFFSET_LINE);
            glPolygonOffset(-1.0f, -1.0f);
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
            lines.set("useOverride", true);
            lines.set("colorOverride", glm::vec3(0.05f, 0.05f, 0.05f));
            for (std::size_t index = 0; index < scene.instances.size(); ++index) {
                const Instance& instance = scene.instances[index];
                if (raycast(instance.shape)) continue;  // no triangles to outline
                lines.set("worldFromLocal", instance.worldFromLocal);
                for (GpuMesh* gpu : instanceMeshes(scene, index, camera.clipFromWorld, eye)) {
                    glBindVertexArray(gpu->vao);
                    glDrawElements(GL_TRIANGLES, GLsizei(3 * gpu->triangles), GL_UNSIGNED_INT, nullptr);
                }
            }
            glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
            glDisable(GL_POLYGON_OFFSET_LINE);
        }
        lines.set("useOverride", false);
        if (options.normals) {
            for (std::size_t index = 0; index < scene.instances.size(); ++index) {
                const Instance& instance = scene.instances[index];
                if (raycast(instance.shape)) continue;  // no vertices
                lines.set("worldFromLocal", instance.worldFromLocal);
                for (GpuMesh* gpu : instanceMeshes(scene, index, camera.clipFromWorld, eye)) {
                    buildNormalLines(*gpu);
                    glBindVertexArray(gpu->normalVao);
                    glDrawArrays(GL_LINES, 0, gpu->normalVertices);
                }
            }
        }
        std::vector<LineVertex> world;
        if (options.bounds) {
            for (const Instance& instance : scene.instances) {
                const Bounds3 b = instance.shape->bounds().transformed(instance.worldFromLocal);
                if (b.empty()) continue;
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
        }
        if (options.lights) {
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
        if (!world.empty()) {
            lines.set("worldFromLocal", glm::mat4(1.0f));
            glBindVertexArray(lineVao);
            glBindBuffer(GL_ARRAY_BUFFER, lineBuffer);
            glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(world.size() * sizeof(LineVertex)), world.data(), GL_STREAM_DRAW);
            glDrawArrays(GL_LINES, 0, GLsizei(world.size()));
        }
        checkErrors("drawing overlays");
    }

    Image drawMask(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
        ++frame;
        raycastEnabled = options.raycast;
        maskTarget.ensure(view.width, view.height, 1, GL_R8, false);
        glBindFramebuffer(GL_FRAMEBUFFER, maskTarget.framebuffer);
        glViewport(0, 0, view.width, view.height);
        glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glDisable(GL_MULTISAMPLE);
        const Camera3 camera = cameraMatrices(scene, view);
        updateViewMeshes(scene, camera.worldFromEye, camera.clipFromWorld, camera.clipFromWorld * camera.worldFromEye, view.height, options);
        mask.use();
        mask.set("clipFromWorld", camera.clipFromWorld);
        const glm::vec3 eye(camera.worldFromEye[3]);
        for (std::size_t index = 0; index < scene.instances.size(); ++index) {
            const Instance& instance = scene.instances[index];
            if (raycast(instance.shape)) continue;
            setInstance(mask, instance);
            for (GpuMesh* gpu : instanceMeshes(scene, index, camera.clipFromWorld, eye)) {
                glBindVertexArray(gpu->vao);
                glDrawElements(GL_TRIANGLES, GLsizei(3 * gpu->triangles), GL_UNSIGNED_INT, nullptr);
            }
        }
        for (const Instance& instance : scene.instances) {
            RaycastShape* entry = raycast(instance.shape);
            if (!entry) continue;
            const ShaderProgram& program = raycastProgram(*entry);
            program.use();
            drawRaycast(program, *entry, instance, camera.clipFromWorld, glm::vec2(view.width, view.height), 1);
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

    Image readColor() {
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
        glBindVertexArray(emptyVao);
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
    state_->drawScene(scene, view, options);
}

Image SceneRenderer::readColor() { return state_->readColor(); }

Image SceneRenderer::drawMask(const EvaluatedScene& scene, const View& view, const DrawOptions& options) {
    if (!view.camera) throw Error("SceneRenderer::drawMask: the view has no camera");
    checkImageSize(view.width, view.height);
    return state_->drawMask(scene, view, options);
}

void SceneRenderer::present(int framebufferWidth, int framebufferHeight) {
    if (!state_->resolved.framebuffer) throw Error("present() before draw()");
    state_->presentTextureToWindow(state_->resolved.color, false, framebufferWidth, framebufferHeight);
}

void SceneRenderer::presentImage(const Image& image, int framebufferWidth, int framebufferHeight) {
    state_->presentImage(image, framebufferWidth, framebufferHeight);
}

const FrameStats& SceneRenderer::stats() const { return state_->stats; }

}  // namespace engine::gl

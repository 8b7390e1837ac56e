#pragma once

// Draws an EvaluatedScene with OpenGL: the viewer's backend, fed exactly as the Embree
// renderer is (scene->evaluate(t)). Geometry comes from each Shape's triangles() or, for
// procedural shapes, their rasterizer extension (engine::RasterShape: GLSL ray-cast per
// fragment over the shape's bounding box, or else tessellate(); a procedural shape without
// it is an error naming its type, the first time a frame meets it); materials from
// Material::preview() and their RasterMaterial's GLSL, lights from Light::preview() and the
// environment through Light::environment(). Shape buffers are
// uploaded once per Shape and kept while the evaluated scene still uses that Shape, so static
// geometry is uploaded once and animated geometry whenever its evaluate() gives a new Shape; a
// deforming one (the same non-zero Shape::topologyId()) re-uploads only positions and normals,
// or, skinned on the GPU (engine::RasterSkin), only its palette.
//
// Needs a current OpenGL 3.3 core context with the functions loaded (gl.h).

#include <engine/camera.h>
#include <engine/image.h>
#include <engine/scene.h>

#include <cstddef>
#include <filesystem>
#include <memory>

namespace engine::gl {

// Where and how large: the camera (the scene's or an interactive one) placed in the world.
struct View {
    const Camera* camera = nullptr;
    glm::mat4 worldFromCamera{1.0f};
    int width = 640;
    int height = 480;
};

struct DrawOptions {
    int samples = 4;          // MSAA samples per pixel (1: none), clamped to what the context allows
    bool shadows = true;      // shadow maps for point, directional and area lights
    bool wireframe = false;   // triangle edges over the shaded surfaces
    bool normals = false;     // a short line along each vertex normal
    bool bounds = false;      // each instance's world-space bounding box
    bool lights = false;      // markers at the lights
    bool raycast = true;      // ray-cast shapes that offer RasterShape::shaderShape() (else tessellate them)
    bool raycastCostly = false;  // with raycast: also shapes whose ShaderShape is costly (CSG solids)
    bool gpuSkinning = true;  // skin shapes that offer engine::RasterSkin in the vertex shader (else draw their triangles())
    bool skeletons = false;   // each skinned shape's skeleton (RasterSkin::jointPositions), over the scene
    int shadowMapSize = 1024; // texels per side of each shadow-map layer
    // Shapes with level of detail (RasterShape::viewTessellation): the screen-space error wanted, in
    // pixels, and the most triangles each may give (0: no limit), past which it coarsens
    // where that shows least.
    float pixelError = 1.0f;
    std::size_t triangleBudget = 0;
};

// The most lights a frame is lit by (shading.glsl's MAX_LIGHTS); further ones are left
// out and counted in FrameStats::lightsLeftOut.
inline constexpr int kMaxDrawnLights = 8;

struct FrameStats {
    std::size_t instances = 0;
    std::size_t triangles = 0;        // drawn this frame
    std::size_t meshUploads = 0;      // shapes uploaded since the renderer was made (new buffers)
    // Deforming shapes (the same Shape::topologyId() as one drawn before) whose positions and
    // normals were re-uploaded into that one's buffers instead, since the renderer was made.
    std::size_t meshVertexUpdates = 0;
    // Shapes skinned on the GPU whose pose was uploaded as their palette alone, into the buffers
    // of an earlier pose of theirs, since the renderer was made.
    std::size_t skinPaletteUpdates = 0;
    std::size_t residentMeshes = 0;   // shapes with buffers on the GPU now
    std::size_t raycastShapes = 0;    // shapes drawn by ray-casting their GLSL
    std::size_t viewMeshUpdates = 0;  // times a shape's view pieces (RasterShape::viewTessellation) changed since the renderer was made
    std::size_t viewPiecesDrawn = 0;  // this frame: view pieces inside the frustum, drawn
    std::size_t viewPiecesCulled = 0; // this frame: view pieces outside it, not drawn
    std::size_t residentPieces = 0;   // view pieces with buffers on the GPU now
    std::size_t residentTextures = 0; // material textures on the GPU now
    // Material textures baked since the renderer was made: each once, and one that changes
    // over time (Texture::changesOverTime()) again in every frame whose scene time differs.
    std::size_t textureBakes = 0;
    bool shadowsRedrawn = false;      // this frame redrew the shadow maps (the lit scene changed)
    std::size_t shadowTriangles = 0;  // triangles in each shadow-map layer, as last redrawn
    std::size_t lightsLeftOut = 0;    // this frame: lights beyond kMaxDrawnLights, not drawn
};

class SceneRenderer {
public:
    // Builds the shader programs from shaderFolder; throws ShaderError naming file and line.
    explicit SceneRenderer(const std::filesystem::path& shaderFolder);
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // Draws the scene into the renderer's own linear-radiance target of the view's size.
    void draw(const EvaluatedScene& scene, const View& view, const DrawOptions& options = {});
    // The last draw(), RGB linear float, rows top to bottom (as engine::Image holds them).
    Image readColor();
    // Coverage at pixel centres, without multisampling: 1 where the camera sees geometry, else
    // 0, as the renderer's mask (render --mask) from its pixel-centre rays. Of the options only
    // `raycast` and `raycastCostly` matter.
    Image drawMask(const EvaluatedScene& scene, const View& view, const DrawOptions& options = {});

    // Shows the last draw() on framebuffer 0 (the window), sRGB-encoded, over the viewport.
    void present(int framebufferWidth, int framebufferHeight);
    // Shows a linear image (rows top to bottom) the same way: the offline renderer's view.
    void presentImage(const Image& image, int framebufferWidth, int framebufferHeight);

    const FrameStats& stats() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

// The near and far planes that hold every point of `worldBounds` seen from the eye frame
// `eyeFromWorld`, with margins; near > 0 and near / far no smaller than 1e-5.
glm::vec2 depthRange(const Bounds3& worldBounds, const glm::mat4& eyeFromWorld);

// The tolerance the backend tessellates a procedural shape with: 5e-4 of its bounds'
// diagonal, so that silhouettes stay within a fraction of a pixel at common sizes.
float tessellationTolerance(const Bounds3& localBounds);

}  // namespace engine::gl

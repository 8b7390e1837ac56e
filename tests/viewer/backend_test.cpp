// The OpenGL backend's contracts: cameras project where they trace, buffers are uploaded once
// per Shape, shadow maps are redrawn only when the lit scene changes, shader logs name file
// and line, the preview hooks of the built-in types, the interactive camera and the viewer's
// command line.

#include "camera_controller.h"
#include "gl_support.h"
#include "navigation_quality.h"
#include "options.h"
#include "progressive.h"
#include "render_support.h"

#include <engine/document.h>
#include <engine/light.h>
#include <engine/material.h>
#include <engine/properties.h>
#include <engine/raster.h>
#include <engine/scene_loader.h>
#include <engine_gl/overlay.h>
#include <engine_gl/shader.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <thread>

namespace {

namespace fs = std::filesystem;

std::shared_ptr<engine::SceneObject> create(engine::Category category, const std::string& json) {
    engine::Value value = engine::parseJson(json, "test.json");
    engine::BasicHostServices services(engine_test::fullRegistry());
    return engine_test::fullRegistry().create(category, engine::Properties(std::move(value), "test", {}), services);
}

std::shared_ptr<const engine::Camera> makeCamera(const std::string& json) {
    return std::static_pointer_cast<const engine::Camera>(create(engine::Category::Camera, json));
}

// A camera that only traces: Camera's default parentFromEye() and projection() apply.
class TracingOnlyCamera final : public engine::Camera {
public:
    explicit TracingOnlyCamera(std::shared_ptr<const engine::Camera> inner) : inner_(std::move(inner)) {}
    engine::Ray generateRay(const engine::CameraSample& sample, float aspect) const override {
        return inner_->generateRay(sample, aspect);
    }
    float pixelSpreadAngle(int width, int height) const override { return inner_->pixelSpreadAngle(width, height); }

private:
    std::shared_ptr<const engine::Camera> inner_;
};

// Where a point generateRay sees at `film` lands in NDC.
glm::vec2 projectedFilmPoint(const engine::Camera& camera, glm::vec2 film, float aspect) {
    const engine::Ray ray = camera.generateRay({film, glm::vec2(0.5f)}, aspect);
    const glm::vec3 point = ray.at(3.0f);
    const glm::vec4 clip = camera.projection(aspect, 0.1f, 100.0f) * glm::inverse(camera.parentFromEye()) * glm::vec4(point, 1.0f);
    return glm::vec2(clip) / clip.w;
}

const std::vector<std::string> kCameras = {
    R"({"type": "perspective", "from": [1, 2, 5], "to": [0, 0.5, 0], "fov": 50})",
    R"({"type": "perspective", "from": [1, 2, 5], "to": [0, 0.5, 0], "fov": 70, "fov_axis": "x"})",
    R"({"type": "perspective", "from": [-2, 1, 3], "to": [0, 0, 0], "fov": 60, "fov_axis": "diagonal", "up": [0.2, 1, 0]})",
    R"({"type": "perspective", "from": [0, 0, 4], "to": [0, 0, 0], "aperture_radius": 0.1})",
    R"({"type": "orthographic", "from": [3, 3, 3], "to": [0, 0, 0], "height": 2.5})",
};

TEST(CameraProjection, PointsLandWhereTheCameraTracesThem) {
    for (const std::string& json : kCameras) {
        const auto camera = makeCamera(json);
        for (const float aspect : {1.0f, 1.5f, 0.6f})
            for (const glm::vec2 film : {glm::vec2(0.5f), glm::vec2(0.1f, 0.2f), glm::vec2(0.9f, 0.75f), glm::vec2(0.0f, 1.0f)}) {
                const glm::vec2 ndc = projectedFilmPoint(*camera, film, aspect);
                EXPECT_NEAR(ndc.x, 2.0f * film.x - 1.0f, 1e-4f) << json << " aspect " << aspect;
                EXPECT_NEAR(ndc.y, 1.0f - 2.0f * film.y, 1e-4f) << json << " aspect " << aspect;
            }
    }
}

TEST(CameraProjection, TheDefaultsDerivedFromRaysMatchTheBuiltInCameras) {
    for (const std::string& json : kCameras) {
        const auto camera = makeCamera(json);
        const TracingOnlyCamera generic(camera);
        const glm::mat4 a = camera->parentFromEye(), b = generic.parentFromEye();
        const glm::mat4 pa = camera->projection(1.5f, 0.1f, 50.0f), pb = generic.projection(1.5f, 0.1f, 50.0f);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                EXPECT_NEAR(a[c][r], b[c][r], 1e-4f) << json;
                EXPECT_NEAR(pa[c][r], pb[c][r], 1e-3f * std::max(1.0f, std::abs(pa[c][r]))) << json;
            }
    }
}

TEST(DepthRange, HoldsTheBoundsInFront) {
    engine::Bounds3 bounds;
    bounds.extend(glm::vec3(-1.0f, -1.0f, -7.0f));
    bounds.extend(glm::vec3(1.0f, 1.0f, -3.0f));
    const glm::vec2 range = engine::gl::depthRange(bounds, glm::mat4(1.0f));
    EXPECT_GT(range.x, 0.0f);
    EXPECT_LT(range.x, 3.0f);
    EXPECT_GT(range.y, 7.0f);
    EXPECT_LT(range.y, 7.5f);
}

// -----------------------------------------------------------------------------------------
// Uploads and shadow caching

// Geometry whose shape changes with time: a quad scaled by 1 + t, a new Shape per time.
class GrowingQuad final : public engine::Geometry {
public:
    bool isAnimated() const override { return true; }
    std::shared_ptr<const engine::Shape> evaluate(double time) const override {
        auto& shape = shapes_[time];
        if (!shape) {
            const float s = 1.0f + float(time);
            engine::TriangleMesh mesh;
            mesh.positions = {{-s, -s, 0.0f}, {s, -s, 0.0f}, {s, s, 0.0f}, {-s, s, 0.0f}};
            mesh.indices = {0, 1, 2, 0, 2, 3};
            shape = std::make_shared<engine::MeshShape>(std::move(mesh));
        }
        return shape;
    }

private:
    mutable std::map<double, std::shared_ptr<const engine::Shape>> shapes_;
};

const fs::path kAnimated = fs::path(ENGINE_SOURCE_DIR) / "scenes" / "animated.json";

TEST(SceneRenderer, StaticShapesAreUploadedOnceAcrossFrames) {
    gl_test::ensureContext();
    const auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    std::size_t firstUploads = 0;
    for (int frame = 0; frame < 4; ++frame) {
        const engine::EvaluatedScene evaluated = scene->evaluate(scene->frameTime(frame));
        renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 64, 48});
        if (frame == 0) firstUploads = renderer.stats().meshUploads;
    }
    // The sphere is ray-cast (RasterShape::shaderShape): it has no buffers of its own.
    EXPECT_EQ(renderer.stats().raycastShapes, 1u);
    EXPECT_EQ(firstUploads, scene->geometries.size() - 1) << "one upload per distinct triangle shape";
    EXPECT_EQ(renderer.stats().meshUploads, firstUploads) << "animated transforms must not re-upload geometry";
    EXPECT_GT(renderer.stats().triangles, 0u);
}

TEST(SceneRenderer, GeometryIsUploadedAgainOnlyWhenItsShapeChanges) {
    gl_test::ensureContext();
    auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    scene->geometries[0] = std::make_shared<GrowingQuad>();
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    auto drawAt = [&](double time) {
        const engine::EvaluatedScene evaluated = scene->evaluate(time);
        renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 32, 24});
        return renderer.stats().meshUploads;
    };
    const std::size_t first = drawAt(0.0);
    EXPECT_EQ(drawAt(0.0), first) << "the same Shape again: no upload";
    EXPECT_EQ(drawAt(0.5), first + 1) << "a new Shape: one upload";
    EXPECT_EQ(renderer.stats().residentMeshes, scene->geometries.size()) << "the old shape's buffers are released";
}

// Shapes with level of detail (RasterShape::viewTessellation, here the height-field terrain's
// quadtree): the backend asks for the view's pieces, uploads only pieces it does not hold,
// culls those outside the frustum, draws more triangles near the terrain than far from it,
// keeps within a triangle budget, and does not redraw the shadow maps because the camera moved
// (they hold the shape's view-independent tessellation).
TEST(SceneRenderer, ViewDependentShapesFollowTheCamera) {
    gl_test::ensureContext();
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/viewer/data/terrain-lod.json",
                                         engine_test::fullRegistry());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::gl::View nearView{evaluated.camera, evaluated.worldFromCamera, 160, 90};
    renderer.draw(evaluated, nearView);
    EXPECT_EQ(renderer.stats().viewMeshUpdates, 1u);
    EXPECT_TRUE(renderer.stats().shadowsRedrawn);
    const std::size_t nearTriangles = renderer.stats().triangles;
    const std::size_t nearPieces = renderer.stats().residentPieces;
    EXPECT_GT(nearPieces, 4u);
    EXPECT_EQ(renderer.stats().viewPiecesDrawn + renderer.stats().viewPiecesCulled, nearPieces);
    const std::size_t uploads = renderer.stats().meshUploads;
    renderer.draw(evaluated, nearView);
    renderer.drawMask(evaluated, nearView);
    EXPECT_EQ(renderer.stats().viewMeshUpdates, 1u) << "the same view: no new pieces";
    EXPECT_EQ(renderer.stats().meshUploads, uploads) << "the same view: nothing uploaded";

    // Ten times as far along the same line of sight.
    engine::gl::View farView = nearView;
    const glm::vec3 eye(evaluated.worldFromCamera * evaluated.camera->parentFromEye()[3]);
    farView.worldFromCamera = glm::translate(glm::mat4(1.0f), 9.0f * eye) * evaluated.worldFromCamera;
    renderer.draw(evaluated, farView);
    EXPECT_EQ(renderer.stats().viewMeshUpdates, 2u);
    EXPECT_FALSE(renderer.stats().shadowsRedrawn) << "the camera moved, the lit scene did not";
    EXPECT_LT(4 * renderer.stats().triangles, nearTriangles) << "far away the terrain is coarser";
    EXPECT_EQ(renderer.stats().residentPieces, renderer.stats().viewPiecesDrawn + renderer.stats().viewPiecesCulled)
        << "the near pieces' buffers are released";
    EXPECT_EQ(renderer.stats().residentMeshes, 1u) << "one mesh: the terrain's shadow caster";

    // Turned away from the terrain (looking up): every piece is outside the frustum.
    engine::gl::View skyView = nearView;
    const glm::vec3 forward = glm::normalize(glm::vec3(-eye));  // the camera looks at the origin
    const glm::vec3 right = glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f));
    skyView.worldFromCamera = glm::translate(glm::mat4(1.0f), eye) * glm::rotate(glm::mat4(1.0f), glm::radians(100.0f), right) *
                              glm::translate(glm::mat4(1.0f), -eye) * evaluated.worldFromCamera;
    renderer.draw(evaluated, skyView);
    EXPECT_GT(renderer.stats().viewPiecesCulled, 0u);
    EXPECT_EQ(renderer.stats().viewPiecesDrawn, 0u) << "the sky view sees no terrain";
    EXPECT_EQ(renderer.stats().triangles, 0u);

    // A finer pixel error asks for more triangles at the same view, a budget for fewer.
    engine::gl::DrawOptions fine;
    fine.pixelError = 0.25f;
    renderer.draw(evaluated, nearView, fine);
    const std::size_t fineTriangles = renderer.stats().triangles;
    EXPECT_GT(fineTriangles, nearTriangles);
    engine::gl::DrawOptions budgeted = fine;
    budgeted.triangleBudget = fineTriangles / 3;
    renderer.draw(evaluated, nearView, budgeted);
    EXPECT_LE(renderer.stats().triangles, budgeted.triangleBudget + budgeted.triangleBudget / 10);
    EXPECT_GT(3 * renderer.stats().triangles, budgeted.triangleBudget) << "the budget is used, not wasted";
}

// Two instances of one terrain shape, one near the camera and one 20 terrain-widths away: each
// gets the level of detail of its own view, and the far one draws far fewer triangles.
TEST(SceneRenderer, InstancesOfOneViewDependentShapeEachGetTheirOwnView) {
    gl_test::ensureContext();
    const std::string land = R"("land": {"type": "terrain.fractal", "size": 513, "extent": 256, "H": 1.6, "d": 20, "seed": 4,
                                         "representation": "heightfield"})";
    const std::string head = R"({"version": 1, "render": {"width": 160, "height": 90}, "geometries": {)" + land +
                             R"(}, "cameras": [{"name": "low", "type": "perspective", "from": [-110, 35, -110], "to": [0, 0, 0], "fov": 45}],)";
    const auto near = engine_test::loadSceneText(head + R"("nodes": [{"name": "a", "geometry": "land"}]})", "near-only");
    const auto far = engine_test::loadSceneText(
        head + R"("nodes": [{"name": "b", "geometry": "land", "translate": [3500, 0, 3500]}]})", "far-only");
    const auto both = engine_test::loadSceneText(
        head + R"("nodes": [{"name": "a", "geometry": "land"}, {"name": "b", "geometry": "land", "translate": [3500, 0, 3500]}]})",
        "both");
    const auto trianglesOf = [](const engine::Scene& scene) {
        engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
        const engine::EvaluatedScene evaluated = scene.evaluate(0.0);
        renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 160, 90});
        return renderer.stats().triangles;
    };
    const std::size_t nearTriangles = trianglesOf(*near), farTriangles = trianglesOf(*far);
    EXPECT_LT(4 * farTriangles, nearTriangles);
    EXPECT_EQ(trianglesOf(*both), nearTriangles + farTriangles) << "each instance draws its own selection";
}

// The OpenGL view draws at most kMaxDrawnLights lights and counts the ones it leaves out.
TEST(SceneRenderer, LightsBeyondTheLimitAreCounted) {
    gl_test::ensureContext();
    std::string lights;
    for (int i = 0; i < engine::gl::kMaxDrawnLights + 2; ++i)
        lights += std::string(i ? ", " : "") + R"({"type": "point", "position": [)" + std::to_string(i - 4) + R"(, 3, 2], "intensity": 1})";
    const auto scene = engine_test::loadSceneText(R"({"version": 1, "render": {"width": 32, "height": 24},
      "geometries": {"floor": {"type": "quad", "size": [10, 10]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 4, 6], "to": [0, 0, 0]}],
      "lights": [)" + lights + R"(],
      "nodes": [{"name": "floor", "geometry": "floor", "rotate": [-90, 0, 0]}]})",
                                                  "many-lights");
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 32, 24});
    EXPECT_EQ(renderer.stats().lightsLeftOut, 2u);
}

// A point cloud (the mesh plugin) is drawn as an octahedron per point: seen along an axis, each
// is a square of diagonal 2r, area 2r^2.
TEST(SceneRenderer, PointCloudsAreDrawnAsOctahedra) {
    gl_test::ensureContext();
    const fs::path folder = engine_test::testOutputFolder("scenes");
    std::ofstream(folder / "gl_points.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                               "property float y\nproperty float z\nend_header\n-1 0 0\n0 0 0\n1 0 0\n";
    const auto scene = engine_test::loadSceneText(R"({"version": 1, "render": {"width": 200, "height": 200},
      "geometries": {"cloud": {"type": "mesh", "file": "gl_points.ply", "point_radius": 0.3}},
      "cameras": [{"name": "c", "type": "orthographic", "from": [0, 0, 10], "to": [0, 0, 0], "height": 4}],
      "nodes": [{"name": "cloud", "geometry": "cloud"}]})",
                                                  "gl-point-cloud");
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    const engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, 200, 200};
    renderer.draw(evaluated, view);
    EXPECT_EQ(renderer.stats().triangles, 3u * 8u);
    const engine::Image mask = renderer.drawMask(evaluated, view);
    double covered = 0.0;
    for (const float value : mask.pixels) covered += value > 0.5f ? 1.0 : 0.0;
    const double expected = 3.0 * 2.0 * 0.3 * 0.3 / ((4.0 / 200.0) * (4.0 / 200.0));
    EXPECT_NEAR(covered, expected, 0.03 * expected);
}

// A material that keeps the default preview(), which makes a new constant texture per call.
class PlainGrey final : public engine::Material {
public:
    glm::vec3 eval(const engine::SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0.5f * engine::kInvPi); }
    float pdf(const engine::SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
    std::optional<engine::BsdfSample> sample(const engine::SurfaceInteraction&, const glm::vec3&, glm::vec2, float) const override {
        return std::nullopt;
    }
    glm::vec3 albedo(const engine::SurfaceInteraction&) const override { return glm::vec3(0.5f); }
};

// Textures of materials the scene no longer shows are released: a new texture per preview()
// must not pile up frame after frame.
TEST(SceneRenderer, TexturesDoNotAccumulateAcrossFrames) {
    gl_test::ensureContext();
    auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    const auto grey = std::make_shared<PlainGrey>();
    for (engine::SceneNode& node : scene->nodes)
        if (!node.materials.empty()) node.materials = {grey};
    scene->defaultMaterial = grey;
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    std::size_t resident = 0;
    for (int frame = 0; frame < 6; ++frame) {
        const engine::EvaluatedScene evaluated = scene->evaluate(scene->frameTime(frame));
        renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 32, 24});
        if (frame == 0) resident = renderer.stats().residentTextures;
        EXPECT_EQ(renderer.stats().residentTextures, resident) << "frame " << frame;
    }
    EXPECT_GT(resident, 0u);
}

// -----------------------------------------------------------------------------------------
// Rasterizer extensions (engine/raster.h) and deforming shapes

// A procedural shape for ray tracers only: no triangles, no RasterShape.
class RayTracedOnlyShape final : public engine::Shape {
public:
    engine::Bounds3 bounds() const override { return {glm::vec3(-1.0f), glm::vec3(1.0f)}; }
    std::uint32_t primitiveCount() const override { return 1; }
    bool intersect(const engine::Ray&, std::uint32_t, engine::ShapeHit&) const override { return false; }
};

// A procedural shape that a rasterizer draws through its extension's tessellate(): a quad.
class TessellatedQuadShape final : public engine::Shape, public engine::RasterShape {
public:
    engine::Bounds3 bounds() const override { return {glm::vec3(-1.0f, -1.0f, 0.0f), glm::vec3(1.0f, 1.0f, 0.0f)}; }
    std::uint32_t primitiveCount() const override { return 1; }
    bool intersect(const engine::Ray&, std::uint32_t, engine::ShapeHit&) const override { return false; }
    engine::TriangleMesh tessellate(float) const override {
        engine::TriangleMesh mesh;
        mesh.positions = {{-1.0f, -1.0f, 0.0f}, {1.0f, -1.0f, 0.0f}, {1.0f, 1.0f, 0.0f}, {-1.0f, 1.0f, 0.0f}};
        mesh.indices = {0, 1, 2, 0, 2, 3};
        return mesh;
    }
};

// A shape no backend extension draws is an error naming its type and the backend, in both the
// camera's pass and the mask, instead of a silent blank.
TEST(RasterExtensions, AShapeTheBackendCannotDrawIsAnErrorNamingItsType) {
    gl_test::ensureContext();
    auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    scene->geometries[0] = std::make_shared<engine::StaticGeometry>(std::make_shared<RayTracedOnlyShape>());
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    const engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, 32, 24};
    for (const bool mask : {false, true}) {
        try {
            if (mask) renderer.drawMask(evaluated, view);
            else renderer.draw(evaluated, view);
            ADD_FAILURE() << "an undrawable shape was drawn (mask: " << mask << ")";
        } catch (const engine::Error& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("RayTracedOnlyShape"), std::string::npos) << message;
            EXPECT_NE(message.find("OpenGL backend"), std::string::npos) << message;
            EXPECT_NE(message.find("engine::RasterShape"), std::string::npos) << message;
        }
    }
}

TEST(RasterExtensions, AProceduralShapeIsDrawnFromItsExtensionsTessellation) {
    gl_test::ensureContext();
    const TessellatedQuadShape quad;
    const engine::Shape& shape = quad;
    EXPECT_EQ(engine::rasterShape(shape), &quad);
    EXPECT_EQ(engine::rasterShape(engine::MeshShape(quad.tessellate(0.0f))), nullptr) << "triangle shapes need no extension";
    auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    scene->geometries[0] = std::make_shared<engine::StaticGeometry>(std::make_shared<TessellatedQuadShape>());
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 32, 24});
    // The quad, in the ray-cast ball's place, is uploaded with the two triangle shapes.
    EXPECT_EQ(renderer.stats().meshUploads, scene->geometries.size()) << "the quad's tessellation is drawn";
    EXPECT_GT(renderer.stats().triangles, 0u);
}

// A material whose rasterizer extension colours it red in GLSL, with a parameter.
class RedInGlsl final : public engine::Material, public engine::RasterMaterial {
public:
    glm::vec3 eval(const engine::SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return glm::vec3(0.5f * engine::kInvPi); }
    float pdf(const engine::SurfaceInteraction&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
    std::optional<engine::BsdfSample> sample(const engine::SurfaceInteraction&, const glm::vec3&, glm::vec2, float) const override {
        return std::nullopt;
    }
    glm::vec3 albedo(const engine::SurfaceInteraction&) const override { return glm::vec3(0.5f); }
    engine::MaterialPreview preview() const override { return {engine::MaterialPreview::Model::Diffuse, white_}; }
    engine::MaterialShader previewShader() const override {
        return {"vec3 materialColor(vec3 worldPosition, vec3 shadingNormal, vec2 uv, vec3 textureColor) {\n"
                "    return vec3(materialParameters[0], 0.0, 0.0);\n"
                "}\n",
                {0.8f}};
    }

private:
    std::shared_ptr<const engine::Texture> white_ = std::make_shared<engine::ConstantTexture>(glm::vec3(1.0f));
};

TEST(RasterExtensions, AMaterialsPreviewShaderColoursItsSurface) {
    gl_test::ensureContext();
    auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    scene->nodes[std::size_t(scene->findNode("floor"))].materials = {std::make_shared<RedInGlsl>()};
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.0);
    renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 32, 24});
    const engine::Image image = renderer.readColor();
    const float* floor = image.at(16, 22);  // bottom centre: the floor
    EXPECT_GT(floor[0], 0.01f);
    EXPECT_EQ(floor[1], 0.0f) << "the white preview texture, not the shader's red";
    EXPECT_EQ(floor[2], 0.0f);
}

// Geometry that deforms: a quad whose corners move with time, one topology throughout.
class WavingQuad final : public engine::Geometry {
public:
    bool isAnimated() const override { return true; }
    std::shared_ptr<const engine::Shape> evaluate(double time) const override {
        const float lift = 0.5f * float(time);
        engine::TriangleMesh mesh;
        mesh.positions = {{-1.0f, -1.0f, 0.0f}, {1.0f, -1.0f, lift}, {1.0f, 1.0f, 0.0f}, {-1.0f, 1.0f, -lift}};
        mesh.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
        mesh.uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
        mesh.indices = {0, 1, 2, 0, 2, 3};
        return std::make_shared<engine::MeshShape>(std::move(mesh), topology_);
    }

private:
    std::uint64_t topology_ = engine::newTopologyId();
};

// A deforming shape's new Shape every frame re-uploads its positions and normals into the
// buffers it has, and draws as a fresh upload of the same shape would.
TEST(SceneRenderer, ADeformingShapeReuploadsItsVerticesInsteadOfNewBuffers) {
    gl_test::ensureContext();
    auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    scene->geometries[0] = std::make_shared<WavingQuad>();
    const engine::gl::DrawOptions options;
    auto drawAt = [&](engine::gl::SceneRenderer& renderer, double time) {
        const engine::EvaluatedScene evaluated = scene->evaluate(time);
        renderer.draw(evaluated, {evaluated.camera, evaluated.worldFromCamera, 32, 24}, options);
        return renderer.readColor();
    };
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    drawAt(renderer, 0.0);
    const std::size_t uploads = renderer.stats().meshUploads;
    drawAt(renderer, 0.5);
    const engine::Image deformed = drawAt(renderer, 1.0);
    EXPECT_EQ(renderer.stats().meshUploads, uploads) << "no new buffers for the deformed quad";
    EXPECT_EQ(renderer.stats().meshVertexUpdates, 2u);
    EXPECT_EQ(renderer.stats().residentMeshes, scene->geometries.size()) << "one set of buffers per shape";

    engine::gl::SceneRenderer fresh(gl_test::shaderFolder());
    const engine::Image uploaded = drawAt(fresh, 1.0);
    EXPECT_EQ(fresh.stats().meshVertexUpdates, 0u);
    EXPECT_EQ(deformed.pixels, uploaded.pixels) << "the re-uploaded vertices are the deformed ones";
}

TEST(SceneRenderer, ShadowMapsAreRedrawnOnlyWhenTheLitSceneChanges) {
    gl_test::ensureContext();
    const auto scene = engine::loadScene(kAnimated, engine_test::fullRegistry());
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const engine::EvaluatedScene first = scene->evaluate(0.0);
    const engine::gl::View view{first.camera, first.worldFromCamera, 32, 24};
    renderer.draw(first, view);
    EXPECT_TRUE(renderer.stats().shadowsRedrawn);
    renderer.draw(first, view);
    EXPECT_FALSE(renderer.stats().shadowsRedrawn) << "nothing moved";
    const engine::EvaluatedScene later = scene->evaluate(scene->frameTime(3));
    renderer.draw(later, view);
    EXPECT_TRUE(renderer.stats().shadowsRedrawn) << "the carousel turned";
}

TEST(SceneRenderer, RayCastAndTessellatedShapesAgree) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/golden/materials.json", engine_test::fullRegistry());
    engine::gl::DrawOptions tessellated;
    tessellated.raycast = false;
    const gl_test::GlFrame exact = gl_test::drawScene(*scene, 0.0), triangles = gl_test::drawScene(*scene, 0.0, tessellated);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < exact.mask.pixels.size(); ++i) differing += exact.mask.pixels[i] != triangles.mask.pixels[i] ? 1 : 0;
    EXPECT_LE(differing, exact.mask.pixels.size() / 500) << "silhouettes differ in " << differing << " pixels";
    const engine::ImageComparison colours =
        engine::compareImages(gl_test::encodeSrgb(exact.color), gl_test::encodeSrgb(triangles.color), 0.05f);
    EXPECT_LE(colours.meanError, 0.01) << "ray-cast and tessellated spheres shade alike";
    EXPECT_LE(colours.failingFraction(), 0.01);
}

TEST(SceneRenderer, ShadowsDarkenWhatTheyFallOn) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/golden/cornell-whitted.json", engine_test::fullRegistry());
    engine::gl::DrawOptions withShadows, without;
    without.shadows = false;
    const double lit = engine_test::channelMean(gl_test::drawScene(*scene, 0.0, without).color, 1);
    const double shadowed = engine_test::channelMean(gl_test::drawScene(*scene, 0.0, withShadows).color, 1);
    EXPECT_LT(shadowed, 0.97 * lit);
}

TEST(SceneRenderer, OverlaysDrawOverTheImage) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/golden/cornell-whitted.json", engine_test::fullRegistry());
    const engine::Image plain = gl_test::drawScene(*scene, 0.0).color;
    for (int which = 0; which < 4; ++which) {
        engine::gl::DrawOptions options;
        (which == 0 ? options.wireframe : which == 1 ? options.normals : which == 2 ? options.bounds : options.lights) = true;
        const engine::Image overlaid = gl_test::drawScene(*scene, 0.0, options).color;
        EXPECT_GT(engine::compareImages(overlaid, plain, 0.02f).failingPixels, 0u) << "overlay " << which << " drew nothing";
    }
}

// -----------------------------------------------------------------------------------------
// Shaders and text

TEST(ShaderLog, NamesFileLineAndColumn) {
    EXPECT_EQ(engine::gl::describeShaderLog("0:12(5): error: `foo' undeclared\n", {"shaders/a.glsl"}),
              "shaders/a.glsl:12:5: error: `foo' undeclared");
    EXPECT_EQ(engine::gl::describeShaderLog("0(7) : error C1008: undefined variable \"x\"", {"b.glsl"}),
              "b.glsl:7: error C1008: undefined variable \"x\"");
    EXPECT_EQ(engine::gl::describeShaderLog("link failed\n\n", {"c.glsl"}), "c.glsl: link failed");
    // Source string 1 is the first included file.
    EXPECT_EQ(engine::gl::describeShaderLog("1:4(2): error: x", {"main.glsl", "shading.glsl"}), "shading.glsl:4:2: error: x");
}

TEST(ShaderProgram, CompileErrorsThrowShaderErrorNamingTheFile) {
    gl_test::ensureContext();
    const fs::path folder = engine_test::testOutputFolder("shader-program");
    std::ofstream(folder / "ok.vert.glsl") << "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n";
    std::ofstream(folder / "bad.frag.glsl") << "#version 330 core\nout vec4 c;\nvoid main() { c = undefinedThing; }\n";
    try {
        engine::gl::ShaderProgram program(folder, "ok.vert.glsl", "bad.frag.glsl");
        FAIL() << "a broken shader compiled";
    } catch (const engine::gl::ShaderError& e) {
        EXPECT_NE(std::string(e.what()).find((folder / "bad.frag.glsl").string() + ":3:"), std::string::npos) << e.what();
    }
}

TEST(ShaderProgram, ErrorsInIncludedAndInjectedSourcesNameTheirOwnLines) {
    gl_test::ensureContext();
    const fs::path folder = engine_test::testOutputFolder("shader-include");
    std::ofstream(folder / "ok.vert.glsl") << "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n";
    std::ofstream(folder / "main.frag.glsl") << "#version 330 core\nout vec4 c;\n#include \"lib.glsl\"\n#include <plugin>\n"
                                                "void main() { c = vec4(f() + g()); }\n";
    std::ofstream(folder / "lib.glsl") << "float f() { return 1.0; }\n";
    const engine::gl::InjectedSource good{"plugin", "my plugin", "float g() { return 2.0; }\n"};
    EXPECT_NO_THROW(engine::gl::ShaderProgram(folder, "ok.vert.glsl", "main.frag.glsl", {good}));
    const engine::gl::InjectedSource bad{"plugin", "my plugin", "float g() {\n  return nope;\n}\n"};
    try {
        engine::gl::ShaderProgram program(folder, "ok.vert.glsl", "main.frag.glsl", {bad});
        FAIL() << "a broken injected source compiled";
    } catch (const engine::gl::ShaderError& e) {
        EXPECT_NE(std::string(e.what()).find("my plugin:2:"), std::string::npos) << e.what();
    }
    std::ofstream(folder / "lib.glsl") << "float f() { return 1.0; }\nfloat broken() { return x; }\n";
    try {
        engine::gl::ShaderProgram program(folder, "ok.vert.glsl", "main.frag.glsl", {good});
        FAIL() << "a broken included file compiled";
    } catch (const engine::gl::ShaderError& e) {
        EXPECT_NE(std::string(e.what()).find((folder / "lib.glsl").string() + ":2:"), std::string::npos) << e.what();
    }
}

TEST(Font, EveryPrintableCharacterHasAGlyph) {
    const unsigned char* question = engine::gl::glyphRows('?');
    for (char c = ' '; c < '~'; ++c) {
        const bool isLower = c >= 'a' && c <= 'z';
        if (c == '?' || isLower) continue;
        const unsigned char* rows = engine::gl::glyphRows(c);
        EXPECT_NE(rows, question) << "no glyph for '" << c << "'";
    }
    EXPECT_EQ(engine::gl::glyphRows('a'), engine::gl::glyphRows('A'));
}

// -----------------------------------------------------------------------------------------
// Preview hooks of the built-in types

TEST(Previews, MaterialsDescribeTheirModels) {
    auto preview = [](const std::string& json) {
        return std::static_pointer_cast<const engine::Material>(create(engine::Category::Material, json))->preview();
    };
    const engine::MaterialPreview glossy = preview(R"({"type": "glossy", "albedo": [0.2, 0.3, 0.4], "roughness": 0.6})");
    EXPECT_EQ(glossy.model, engine::MaterialPreview::Model::Glossy);
    EXPECT_FLOAT_EQ(glossy.roughness, 0.6f);
    ASSERT_TRUE(glossy.specular);
    EXPECT_NEAR(glossy.color->average().z, 0.4f, 1e-6f);
    EXPECT_EQ(preview(R"({"type": "mirror"})").model, engine::MaterialPreview::Model::Mirror);
    EXPECT_FLOAT_EQ(preview(R"({"type": "dielectric", "ior": 1.33})").ior, 1.33f);
    const engine::MaterialPreview emissive = preview(R"({"type": "emissive", "radiance": 2, "scale": 3})");
    EXPECT_EQ(emissive.model, engine::MaterialPreview::Model::Emissive);
    EXPECT_FLOAT_EQ(emissive.emissionScale, 3.0f);
}

TEST(Previews, LightsAreSeenFromAfarAsPointsAndDirections) {
    auto preview = [](const std::string& json) {
        return std::static_pointer_cast<const engine::Light>(create(engine::Category::Light, json))->preview();
    };
    const auto quad = preview(R"({"type": "quad", "center": [0, 2, 0], "u": [0.5, 0, 0], "v": [0, 0, 0.4], "radiance": 10})");
    ASSERT_TRUE(quad);
    EXPECT_EQ(quad->kind, engine::LightPreview::Kind::Point);
    EXPECT_NEAR(quad->intensity.x, 10.0f * 0.2f, 1e-5f);  // L * area
    EXPECT_NEAR(quad->direction.y, -1.0f, 1e-6f);          // cross(u, v) points down
    const auto sphere = preview(R"({"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "radiance": 4})");
    ASSERT_TRUE(sphere);
    EXPECT_NEAR(sphere->intensity.x, 4.0f * engine::kPi * 0.25f, 1e-5f);
    EXPECT_EQ(sphere->direction, glm::vec3(0.0f));
    const auto sun = preview(R"({"type": "directional", "direction": [0, -2, 0], "irradiance": 3})");
    ASSERT_TRUE(sun);
    EXPECT_EQ(sun->kind, engine::LightPreview::Kind::Directional);
    EXPECT_NEAR(sun->direction.y, -1.0f, 1e-6f);
}

TEST(Previews, ImageTexturesReportTheirResolution) {
    const auto texture = std::static_pointer_cast<const engine::Texture>(create(
        engine::Category::Texture, R"({"type": "image", "file": ")" + (fs::path(ENGINE_SOURCE_DIR) / "scenes/textures/coffee_256.png").string() + "\"}"));
    EXPECT_EQ(texture->resolution(), glm::ivec2(256, 256));
    EXPECT_EQ(engine::ConstantTexture(glm::vec3(1.0f)).resolution(), glm::ivec2(1, 1));
}

// -----------------------------------------------------------------------------------------
// The interactive camera

TEST(CameraController, StartsAsTheSceneCameraAndDetachesWhenMoved) {
    const auto camera = makeCamera(kCameras[0]);
    engine::Bounds3 bounds;
    bounds.extend(glm::vec3(-1.0f));
    bounds.extend(glm::vec3(1.0f));
    viewer::CameraController controller(engine_test::fullRegistry());
    controller.reset(camera, glm::mat4(1.0f), 1.5f, bounds);
    EXPECT_FALSE(controller.detached());
    EXPECT_EQ(controller.camera(), camera);
    // The controller's own camera at the same state looks the same way.
    const glm::vec3 eye = controller.eye();
    EXPECT_NEAR(glm::distance(eye, glm::vec3(1.0f, 2.0f, 5.0f)), 0.0f, 1e-4f);

    controller.orbit({30.0f, 0.0f}, 300.0f);
    EXPECT_TRUE(controller.detached());
    EXPECT_NE(controller.camera(), camera);
    EXPECT_NEAR(glm::distance(controller.eye(), controller.target()), glm::distance(eye, controller.target()), 1e-4f)
        << "orbiting keeps the distance";
}

TEST(CameraController, FramingPutsTheBoundsInView) {
    engine::Bounds3 bounds;
    bounds.extend(glm::vec3(10.0f, -2.0f, 3.0f));
    bounds.extend(glm::vec3(14.0f, 1.0f, 6.0f));
    viewer::CameraController controller(engine_test::fullRegistry());
    controller.reset(makeCamera(kCameras[0]), glm::mat4(1.0f), 1.0f, bounds);
    controller.frame(bounds);
    const auto camera = controller.camera();
    const glm::mat4 clipFromWorld = camera->projection(1.0f, 0.01f, 100.0f) * glm::inverse(camera->parentFromEye());
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? bounds.upper.x : bounds.lower.x, (corner & 2) ? bounds.upper.y : bounds.lower.y,
                          (corner & 4) ? bounds.upper.z : bounds.lower.z);
        const glm::vec4 clip = clipFromWorld * glm::vec4(p, 1.0f);
        EXPECT_GT(clip.w, 0.0f);
        EXPECT_LE(std::abs(clip.x / clip.w), 1.0f) << corner;
        EXPECT_LE(std::abs(clip.y / clip.w), 1.0f) << corner;
    }
}

// -----------------------------------------------------------------------------------------
// Navigation quality

// A view whose frames cost 30 ms plus 370 ms at full scale for the pixels (about the 4097^2
// terrain's on llvmpipe): moving, the scale settles where frames meet a 100 ms target, not
// far below it; at rest the frame is full scale again.
TEST(NavigationQuality, MovingFramesSettleWithinTheTargetAndRestingOnesAreFull) {
    viewer::NavigationQuality quality(100.0);
    const auto frameMs = [](double scale) { return 30.0 + 370.0 * scale * scale; };
    EXPECT_EQ(quality.scale(true), 1.0);
    for (int frame = 0; frame < 40; ++frame) quality.record(frameMs(quality.scale(true)));
    const double settled = quality.scale(true);
    EXPECT_LE(frameMs(settled), 100.0 * 1.15);
    EXPECT_GE(frameMs(settled), 50.0) << "no smaller than it needs to be";
    EXPECT_EQ(quality.scale(false), 1.0);

    // Hopelessly slow frames stop at the smallest scale; fast ones climb back to full.
    for (int frame = 0; frame < 20; ++frame) quality.record(1e6);
    EXPECT_EQ(quality.scale(true), viewer::NavigationQuality::kMinScale);
    for (int frame = 0; frame < 40; ++frame) quality.record(1.0);
    EXPECT_EQ(quality.scale(true), 1.0);

    // The full-quality frame waits until the view has rested kRestDelay after a smaller frame.
    using Clock = std::chrono::steady_clock;
    const Clock::time_point stopped = Clock::now();
    quality.moved(stopped);
    EXPECT_GT(quality.restWait(stopped, 0.5), Clock::duration::zero());
    EXPECT_EQ(quality.restWait(stopped + viewer::NavigationQuality::kRestDelay, 0.5), Clock::duration::zero());
    EXPECT_EQ(quality.restWait(stopped, 1.0), Clock::duration::zero()) << "the last frame was full: nothing to wait for";

    viewer::NavigationQuality off(0.0);
    off.record(1e6);
    EXPECT_EQ(off.scale(true), 1.0) << "a target of 0 keeps full quality";

    engine::gl::DrawOptions options;
    options.samples = 4;
    options.triangleBudget = 1000000;

    // At rest: MSAA stays until a frame with it takes more than kRestFactor targets.
    viewer::NavigationQuality rest(100.0);
    rest.recordRest(900.0, 4);
    EXPECT_EQ(rest.options(options, 1.0).samples, 4);
    rest.recordRest(1500.0, 1);
    EXPECT_EQ(rest.options(options, 1.0).samples, 4) << "a slow frame without MSAA says nothing about MSAA";
    rest.recordRest(1500.0, 4);
    EXPECT_EQ(rest.options(options, 1.0).samples, 1);
    EXPECT_EQ(rest.options(options, 1.0).triangleBudget, options.triangleBudget) << "at rest: the full budget";
    rest.resetRest();
    EXPECT_EQ(rest.options(options, 1.0).samples, 4);

    const engine::gl::DrawOptions half = viewer::NavigationQuality::reduced(options, 0.5);
    EXPECT_EQ(half.samples, 1);
    EXPECT_EQ(half.triangleBudget, 250000u);
    EXPECT_EQ(viewer::NavigationQuality::reduced(options, 1.0).samples, 4);
}

// -----------------------------------------------------------------------------------------
// The command line

viewer::Options parse(std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), "viewer");
    return viewer::parseOptions(arguments);
}

TEST(ViewerOptions, ReadsEveryFlag) {
    const viewer::Options o = parse({"s.json", "--headless", "-o", "x.png", "--mask", "m.png", "--width", "30", "--height",
                                     "20", "--frames", "2-4", "--camera", "side", "--samples", "8", "--no-shadows",
                                     "--shader-dir", "sh", "--plugin-path", "a:b", "-q", "--pixel-error", "2.5",
                                     "--triangle-budget", "0", "--cache", "sim", "--strict-import", "--skeletons", "--cpu-skinning"});
    EXPECT_TRUE(o.headless);
    EXPECT_EQ(o.output, "x.png");
    EXPECT_EQ(o.mask, fs::path("m.png"));
    EXPECT_EQ(o.width, 30);
    EXPECT_EQ(o.height, 20);
    ASSERT_TRUE(o.frames);
    EXPECT_EQ(o.frames->frames(), (std::vector<int>{2, 3, 4}));
    EXPECT_EQ(o.camera, std::string("side"));
    EXPECT_EQ(o.samples, 8);
    EXPECT_FALSE(o.shadows);
    EXPECT_EQ(o.shaderDir, fs::path("sh"));
    EXPECT_EQ(o.pluginPaths, (std::vector<fs::path>{"a", "b"}));
    EXPECT_EQ(o.cache, fs::path("sim"));
    EXPECT_TRUE(o.quiet);
    EXPECT_TRUE(o.raycast);
    EXPECT_EQ(o.pixelError, 2.5f);
    EXPECT_EQ(o.triangleBudget, 0);
    EXPECT_TRUE(o.strictImport);
    EXPECT_TRUE(o.skeletons);
    EXPECT_FALSE(o.gpuSkinning);
    EXPECT_EQ(o.frameTimeTargetMs, viewer::kDefaultFrameTimeTargetMs);
    const viewer::Options defaults = parse({"s.json"});
    EXPECT_EQ(defaults.pixelError, 1.0f);
    EXPECT_EQ(defaults.triangleBudget, viewer::kDefaultTriangleBudget);
    EXPECT_EQ(parse({"s.json", "--frame-time", "40"}).frameTimeTargetMs, 40.0);
    const viewer::Options w = parse({"s.json", "--exit-after", "5", "--screenshot", "shot.png", "--screenshot-window",
                                     "--offline", "--tessellate"});
    EXPECT_EQ(w.exitAfter, 5);
    EXPECT_TRUE(w.screenshotWindow);
    EXPECT_TRUE(w.offline);
    EXPECT_FALSE(w.raycast);
}

TEST(ViewerOptions, RefusesContradictions) {
    EXPECT_THROW(parse({}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--headless"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--mask", "m.png"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--headless", "-o", "x.png", "--screenshot", "y.png"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--screenshot-window"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--headless", "-o", "x.png", "--offline"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--samples", "33"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--width", "-1"}), viewer::UsageError);
    EXPECT_THROW(parse({"a.json", "b.json"}), viewer::UsageError);
    for (const char* bad : {"0", "-1", "nan", "inf", "1e9", "2px", ""})
        EXPECT_THROW(parse({"s.json", "--pixel-error", bad}), viewer::UsageError) << bad;
    EXPECT_THROW(parse({"s.json", "--triangle-budget", "-5"}), viewer::UsageError);
    EXPECT_THROW(parse({"s.json", "--frame-time", "-1"}), viewer::UsageError);
}

}  // namespace

// -----------------------------------------------------------------------------------------
// The offline view

namespace {

// Waits until the view has at least `samples` samples; false after 20 s.
bool waitForSamples(viewer::ProgressiveView& view, int samples, engine::Image& image) {
    for (int tries = 0; tries < 2000; ++tries) {
        int done = 0;
        if (view.takeImage(image, done) && done >= samples) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

}  // namespace

TEST(ProgressiveView, PassesAverageToTheSingleRenderAndRestartOnANewView) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / "tests/golden/cornell-whitted.json", engine_test::fullRegistry());
    viewer::ProgressiveView view(*scene, engine_test::fullRegistry());
    viewer::ProgressiveJob job;
    job.settings = scene->settings;
    job.settings.width = 32;
    job.settings.height = 32;
    job.settings.samplesPerPixel = 4;  // the cap: the view rests at 4 samples
    view.start(job);
    engine::Image image;
    ASSERT_TRUE(waitForSamples(view, 4, image)) << "the offline view made no progress";
    EXPECT_EQ(view.samples(), 4);

    engine::RenderSettings once = job.settings;
    const engine::RenderResult reference = engine_test::renderScene(*scene, once);
    const engine::ImageComparison comparison = engine::compareImages(image, reference.color, 1e-4f);
    EXPECT_EQ(comparison.failingPixels, 0u) << "4 passes of 1 sample must give the 4-sample image (max error "
                                            << comparison.maxError << ")";

    // Another view starts again from the first sample: its 4-sample image is exactly the
    // renderer's for that camera (sums carried over from the old view would show).
    job.camera = makeCamera(R"({"type": "perspective", "from": [0, 1, 3], "to": [0, 1, 0], "fov": 60})");
    view.start(job);
    ASSERT_TRUE(waitForSamples(view, 4, image));
    engine::Renderer renderer(*scene, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = job.settings;
    request.camera = job.camera;
    const engine::RenderResult moved = renderer.render(request);
    EXPECT_EQ(engine::compareImages(image, moved.color, 1e-4f).failingPixels, 0u);
    EXPECT_GT(engine::compareImages(moved.color, reference.color, 0.05f).failingPixels, 0u) << "the two views must differ";
    view.stop();
    EXPECT_TRUE(view.error().empty()) << view.error();
}

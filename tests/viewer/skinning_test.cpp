// GPU skinning in the OpenGL backend (engine::RasterSkin): a character skinned in the vertex
// shader covers the pixels and has the colours of the same frame drawn from its CPU-skinned
// triangles() (the path the Embree renderer takes), a new pose uploads only its palette, and
// the skeleton overlay draws at the joints' projected positions.

#include "gl_support.h"
#include "render_support.h"

#include <engine/raster.h>
#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace {

namespace fs = std::filesystem;

const fs::path kCesiumMan = fs::path(ENGINE_SOURCE_DIR) / "scenes" / "cesium-man.json";

struct Frame {
    engine::Image color;  // linear RGB
    engine::Image mask;
};

Frame drawAt(engine::gl::SceneRenderer& renderer, const engine::Scene& scene, double time, const engine::gl::DrawOptions& options) {
    const engine::EvaluatedScene evaluated = scene.evaluate(time);
    const engine::gl::View view{evaluated.camera, evaluated.worldFromCamera, scene.settings.width, scene.settings.height};
    renderer.draw(evaluated, view, options);
    Frame frame{renderer.readColor(), {}};
    frame.mask = renderer.drawMask(evaluated, view, options);
    return frame;
}

Frame drawFresh(const engine::Scene& scene, double time, const engine::gl::DrawOptions& options) {
    gl_test::ensureContext();
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    return drawAt(renderer, scene, time, options);
}

std::size_t differingMaskPixels(const engine::Image& a, const engine::Image& b) {
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) differing += (a.pixels[i] > 0.5f) != (b.pixels[i] > 0.5f) ? 1 : 0;
    return differing;
}

// How the sRGB-encoded images differ over the pixels both cover inside (gl_support.h).
struct Difference {
    std::size_t pixels = 0;
    std::size_t over = 0;  // pixels with a channel more than kLevels apart
    double mean = 0.0;     // per channel
};

constexpr float kLevels = 2.5f / 255.0f;

Difference interiorDifference(const Frame& a, const Frame& b) {
    const engine::Image inside = gl_test::interior(a.mask, b.mask);
    const engine::Image ea = gl_test::encodeSrgb(a.color), eb = gl_test::encodeSrgb(b.color);
    Difference d;
    double sum = 0.0;
    for (int y = 0; y < inside.height; ++y)
        for (int x = 0; x < inside.width; ++x) {
            if (inside.at(x, y)[0] < 0.5f) continue;
            ++d.pixels;
            float worst = 0.0f;
            for (int c = 0; c < 3; ++c) {
                const float channel = std::abs(ea.at(x, y)[c] - eb.at(x, y)[c]);
                sum += channel;
                worst = std::max(worst, channel);
            }
            d.over += worst > kLevels ? 1 : 0;
        }
    d.mean = d.pixels ? sum / double(3 * d.pixels) : 0.0;
    return d;
}

std::size_t covered(const engine::Image& mask) {
    return std::size_t(std::count_if(mask.pixels.begin(), mask.pixels.end(), [](float v) { return v > 0.5f; }));
}

engine::gl::DrawOptions cpuSkinning() {
    engine::gl::DrawOptions options;
    options.gpuSkinning = false;
    return options;
}

// The same frame of a character, skinned in the vertex shader and from its triangles():
// CesiumMan (vertex normals, skinned by their cofactors), the Fox (no normals: face normals
// of the posed triangles) and a BVH figure (scenes/bvh-walk.json: bones bound rigidly). The GPU evaluates the same blended matrix in float arithmetic, in
// another order, so the two differ by rounding alone. That leaves the masks equal but for a
// few silhouette pixels, and colours within 2.5 levels but for a handful of pixels where
// rounding moves a shadow-map depth test or the nearer of two touching triangles (measured,
// CesiumMan: 0 mask pixels, 5 of 37,000 interior pixels over 2.5 levels, mean 0.00001). A
// pose the GPU got wrong (a joint index off by one, a stale palette, normals left in the rest
// pose) moves whole limbs or their shading: thousands of pixels (measured: 3,835 and 2,532).
class GpuSkinningAgreement : public testing::TestWithParam<const char*> {};

TEST_P(GpuSkinningAgreement, MatchesTheCpuSkinnedFrame) {
    const auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / GetParam(), engine_test::fullRegistry());
    const double time = 0.7;  // mid-stride: legs far from the bind pose
    const Frame gpu = drawFresh(*scene, time, {});
    const Frame cpu = drawFresh(*scene, time, cpuSkinning());
    const engine::Image rest = drawFresh(*scene, 0.0, {}).mask;
    ASSERT_GT(covered(cpu.mask), 2000u);
    EXPECT_GT(differingMaskPixels(rest, cpu.mask), 200u) << "the pose at 0.7 s must differ from the one at 0 s, or this proves nothing";
    const std::size_t differing = differingMaskPixels(gpu.mask, cpu.mask);
    EXPECT_LE(differing, 8u) << "mask pixels differ";
    const Difference d = interiorDifference(gpu, cpu);
    ASSERT_GT(d.pixels, 10000u);
    EXPECT_LE(double(d.over) / double(d.pixels), 5e-4) << d.over << " of " << d.pixels << " interior pixels differ by over 2.5 levels";
    EXPECT_LE(d.mean, 2e-4);
    std::printf("%s: GPU vs CPU skinning: %zu mask pixels, %zu of %zu interior pixels over 2.5 levels, mean %g\n", GetParam(), differing,
                d.over, d.pixels, d.mean);
}

// The GPU-skinned frame covers the pixels the Embree renderer's pixel-centre rays hit on the
// same frame's triangles, within the 0.5% of pixels the issue allows masks of any frame
// (measured: no pixel differs for the first two, one for the BVH figure). The shutter is closed: the viewer draws the
// frame's own pose, the renderer would blur across the shutter.
TEST_P(GpuSkinningAgreement, CoversWhatTheRendererSees) {
    auto scene = engine::loadScene(fs::path(ENGINE_SOURCE_DIR) / GetParam(), engine_test::fullRegistry());
    scene->settings.shutter = {};
    const double time = 0.7;
    engine::RenderSettings settings = scene->settings;
    settings.samplesPerPixel = 1;
    const engine::RenderResult embree = engine_test::renderScene(*scene, settings, {}, true, 0, time);
    const Frame gpu = drawFresh(*scene, time, {});
    ASSERT_EQ(gpu.mask.pixels.size(), embree.mask.pixels.size());
    ASSERT_GT(covered(embree.mask), 2000u);
    const std::size_t differing = differingMaskPixels(gpu.mask, embree.mask);
    std::printf("%s: GPU-skinned mask vs Embree: %zu of %zu pixels differ\n", GetParam(), differing, gpu.mask.pixels.size());
    EXPECT_LE(double(differing) / double(gpu.mask.pixels.size()), 0.005);
}

INSTANTIATE_TEST_SUITE_P(Characters, GpuSkinningAgreement, testing::Values("scenes/cesium-man.json", "tests/viewer/data/fox-skinned.json",
                                                                                "scenes/bvh-walk.json"));

// A renderer that draws two poses uploads the second as its palette alone, and draws what a
// fresh renderer draws at that time: a palette left from the first pose fails both checks.
TEST(GpuSkinning, ANewPoseUploadsOnlyItsPalette) {
    const auto scene = engine::loadScene(kCesiumMan, engine_test::fullRegistry());
    gl_test::ensureContext();
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    const Frame first = drawAt(renderer, *scene, 0.3, {});
    const std::size_t uploads = renderer.stats().meshUploads;
    const Frame second = drawAt(renderer, *scene, 1.1, {});
    EXPECT_EQ(renderer.stats().meshUploads, uploads) << "no new buffers for the new pose";
    EXPECT_EQ(renderer.stats().skinPaletteUpdates, 1u);
    EXPECT_EQ(renderer.stats().meshVertexUpdates, 0u) << "no vertices uploaded: the GPU skins them";
    const Frame fresh = drawFresh(*scene, 1.1, {});
    EXPECT_GT(differingMaskPixels(first.mask, fresh.mask), 200u) << "the two poses must differ, or this proves nothing";
    EXPECT_EQ(differingMaskPixels(second.mask, fresh.mask), 0u);
    EXPECT_EQ(second.color.pixels, fresh.color.pixels) << "the second frame shows the second pose";
}

// Without GPU skinning the same renderer re-uploads vertices instead: the option is honoured.
TEST(GpuSkinning, TurnedOffTheTrianglesAreUploaded) {
    const auto scene = engine::loadScene(kCesiumMan, engine_test::fullRegistry());
    gl_test::ensureContext();
    engine::gl::SceneRenderer renderer(gl_test::shaderFolder());
    drawAt(renderer, *scene, 0.3, cpuSkinning());
    drawAt(renderer, *scene, 1.1, cpuSkinning());
    EXPECT_EQ(renderer.stats().skinPaletteUpdates, 0u);
    EXPECT_EQ(renderer.stats().meshVertexUpdates, 1u);
}

// The character's shape offers the extension, and its conservative bounds hold every
// skinned vertex.
TEST(GpuSkinning, TheCharactersShapeHoldsItsTrianglesInItsBounds) {
    const auto scene = engine::loadScene(kCesiumMan, engine_test::fullRegistry());
    const engine::EvaluatedScene evaluated = scene->evaluate(0.7);
    const engine::RasterSkin* skin = nullptr;
    const engine::Shape* shape = nullptr;
    for (const engine::Instance& instance : evaluated.instances)
        if ((skin = engine::rasterSkin(*instance.shape))) {
            shape = instance.shape.get();
            break;
        }
    ASSERT_NE(skin, nullptr) << "CesiumMan's shape implements engine::RasterSkin";
    ASSERT_NE(skin->skinRest(), nullptr);
    EXPECT_EQ(skin->skinPalette().size(), skin->skinRest()->paletteSize);
    EXPECT_EQ(skin->jointPositions().size(), skin->jointParents().size());
    const engine::Bounds3 bounds = shape->bounds();
    const engine::TriangleMesh* mesh = shape->triangles();
    ASSERT_NE(mesh, nullptr);
    for (const glm::vec3& p : mesh->positions)
        ASSERT_TRUE(glm::all(glm::lessThanEqual(bounds.lower, p)) && glm::all(glm::lessThanEqual(p, bounds.upper)));
    engine::Bounds3 exact;
    for (const glm::vec3& p : mesh->positions) exact.extend(p);
    EXPECT_LE(glm::length(bounds.extent()), 1.5f * glm::length(exact.extent())) << "close around the triangles";
}

// A quad of two joints whose right edge joint 1 moves by (time, 0, 0): the extension's contract
// from the backend's side, independent of the character plugin. Its triangles() are the
// closed form, counted each time a backend asks for them.
class StretchingQuadShape final : public engine::Shape, public engine::RasterSkin {
public:
    StretchingQuadShape(std::shared_ptr<const engine::SkinnedMeshRest> rest, float stretch, std::uint64_t topology, int& trianglesCalls)
        : rest_(std::move(rest)), topology_(topology), calls_(trianglesCalls) {
        palette_ = {glm::mat4(1.0f), glm::mat4(1.0f)};
        palette_[1][3] = glm::vec4(stretch, 0.0f, 0.0f, 1.0f);
        mesh_ = rest_->mesh;
        for (std::size_t v = 0; v < mesh_.positions.size(); ++v)
            if (rest_->joints[v].x == 1) mesh_.positions[v].x += stretch;
        for (const glm::vec3& p : mesh_.positions) bounds_.extend(p);
    }
    engine::Bounds3 bounds() const override { return bounds_; }
    std::uint64_t topologyId() const override { return topology_; }
    const engine::TriangleMesh* triangles() const override {
        ++calls_;
        return &mesh_;
    }
    std::shared_ptr<const engine::SkinnedMeshRest> skinRest() const override { return rest_; }
    std::span<const glm::mat4> skinPalette() const override { return palette_; }
    std::span<const glm::vec3> jointPositions() const override { return joints_; }
    std::span<const int> jointParents() const override { return parents_; }

private:
    std::shared_ptr<const engine::SkinnedMeshRest> rest_;
    std::vector<glm::mat4> palette_;
    std::vector<glm::vec3> joints_{{-0.5f, 0.0f, 0.0f}, {0.5f, 0.0f, 0.0f}};
    std::vector<int> parents_{-1, 0};
    engine::TriangleMesh mesh_;
    engine::Bounds3 bounds_;
    std::uint64_t topology_;
    int& calls_;
};

class StretchingQuad final : public engine::Geometry {
public:
    StretchingQuad() {
        auto rest = std::make_shared<engine::SkinnedMeshRest>();
        rest->mesh.positions = {{-0.5f, 0.2f, 0.0f}, {0.5f, 0.2f, 0.0f}, {0.5f, 1.2f, 0.0f}, {-0.5f, 1.2f, 0.0f}};
        rest->mesh.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
        rest->mesh.uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
        rest->mesh.indices = {0, 1, 2, 0, 2, 3};
        rest->joints = {glm::u16vec4(0), glm::u16vec4(1), glm::u16vec4(1), glm::u16vec4(0)};
        rest->weights.assign(4, glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
        rest->paletteSize = 2;
        rest_ = std::move(rest);
    }
    bool isAnimated() const override { return true; }
    std::shared_ptr<const engine::Shape> evaluate(double time) const override {
        return std::make_shared<StretchingQuadShape>(rest_, float(time), topology_, trianglesCalls);
    }
    mutable int trianglesCalls = 0;

private:
    std::shared_ptr<const engine::SkinnedMeshRest> rest_;
    std::uint64_t topology_ = engine::newTopologyId();
};

// With GPU skinning the backend never asks a RasterSkin shape for its triangles (the CPU's
// share of a frame is the palette), and covers what those triangles cover; without it, it
// draws them. A backend that still called triangles() would cost the CPU the skinning it is
// meant to save.
TEST(GpuSkinning, AShapeSkinnedOnTheGpuIsNotAskedForItsTriangles) {
    auto scene = engine::loadScene(kCesiumMan, engine_test::fullRegistry());
    scene->settings.shutter = {};
    const auto man = std::find(scene->geometryNames.begin(), scene->geometryNames.end(), "man");
    ASSERT_NE(man, scene->geometryNames.end());
    auto quad = std::make_shared<StretchingQuad>();
    scene->geometries[std::size_t(man - scene->geometryNames.begin())] = quad;
    const Frame rest = drawFresh(*scene, 0.0, {});
    const Frame gpu = drawFresh(*scene, 0.6, {});
    EXPECT_EQ(quad->trianglesCalls, 0);
    const Frame cpu = drawFresh(*scene, 0.6, cpuSkinning());
    EXPECT_GT(quad->trianglesCalls, 0);
    EXPECT_GT(differingMaskPixels(rest.mask, cpu.mask), 1000u) << "the stretch must show, or this proves nothing";
    EXPECT_LE(differingMaskPixels(gpu.mask, cpu.mask), 4u);
}

// The skeleton overlay draws its bones over the mesh: at the middle of every bone seen on
// screen the frame with the overlay has the bone colour (green, over everything else; or the
// magenta of a joint's cross that lies over it), and far
// from all bones it leaves the frame as it was. The bones' screen positions come from the
// shape's joint positions projected here by the scene camera, independently of the backend.
TEST(SkeletonOverlay, DrawsBonesAtTheJointsProjectedPositions) {
    const auto scene = engine::loadScene(kCesiumMan, engine_test::fullRegistry());
    const double time = 0.7;
    engine::gl::DrawOptions overlay;
    overlay.skeletons = true;
    const Frame plain = drawFresh(*scene, time, {});
    const Frame drawn = drawFresh(*scene, time, overlay);

    const engine::EvaluatedScene evaluated = scene->evaluate(time);
    const int width = scene->settings.width, height = scene->settings.height;
    const glm::mat4 worldFromEye = evaluated.worldFromCamera * evaluated.camera->parentFromEye();
    const glm::mat4 clipFromWorld = evaluated.camera->projection(float(width) / float(height), 0.01f, 100.0f) * glm::inverse(worldFromEye);
    const auto pixelOf = [&](const glm::vec3& world) {
        const glm::vec4 clip = clipFromWorld * glm::vec4(world, 1.0f);
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        return glm::vec2((ndc.x + 1.0f) * 0.5f * float(width), (1.0f - ndc.y) * 0.5f * float(height));  // rows top to bottom
    };
    std::vector<std::pair<glm::vec2, glm::vec2>> bones;
    for (const engine::Instance& instance : evaluated.instances) {
        const engine::RasterSkin* skin = engine::rasterSkin(*instance.shape);
        if (!skin) continue;
        const auto joints = skin->jointPositions();
        const auto parents = skin->jointParents();
        for (std::size_t j = 0; j < joints.size(); ++j) {
            if (parents[j] < 0) continue;
            const auto world = [&](std::size_t k) { return glm::vec3(instance.worldFromLocal * glm::vec4(joints[k], 1.0f)); };
            bones.emplace_back(pixelOf(world(std::size_t(parents[j]))), pixelOf(world(j)));
        }
    }
    ASSERT_GT(bones.size(), 10u);
    const auto greenAt = [&](int x, int y) {
        // Within a pixel of the line: rasterized lines land on the nearest pixel centres.
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int xx = std::clamp(x + dx, 0, width - 1), yy = std::clamp(y + dy, 0, height - 1);
                const float* c = drawn.color.at(xx, yy);
                const bool bone = c[1] > 0.5f && c[1] > 2.0f * c[0] && c[1] > 2.0f * c[2];
                const bool joint = c[0] > 0.5f && c[2] > 0.4f && c[0] > 2.0f * c[1];  // a cross drawn over the bone
                if (bone || joint) return true;
            }
        return false;
    };
    std::size_t checked = 0, green = 0;
    for (const auto& [a, b] : bones) {
        if (glm::length(b - a) < 6.0f) continue;  // joints' crosses cover short bones' middles
        const glm::vec2 middle = 0.5f * (a + b);
        if (middle.x < 1 || middle.y < 1 || middle.x > float(width - 2) || middle.y > float(height - 2)) continue;
        ++checked;
        green += greenAt(int(middle.x), int(middle.y)) ? 1 : 0;
    }
    ASSERT_GT(checked, 8u);
    EXPECT_EQ(green, checked) << "bone middles drawn in the overlay's colours";
    // Far from every bone (over 8 pixels from each line segment) nothing changed.
    const auto distanceToSegment = [](glm::vec2 p, glm::vec2 a, glm::vec2 b) {
        const glm::vec2 ab = b - a;
        const float t = glm::dot(ab, ab) > 0.0f ? std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f) : 0.0f;
        return glm::length(p - (a + t * ab));
    };
    std::size_t far = 0, changed = 0;
    for (int y = 0; y < height; y += 3)
        for (int x = 0; x < width; x += 3) {
            const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
            bool near = false;
            for (const auto& [a, b] : bones) near = near || distanceToSegment(p, a, b) < 8.0f;
            if (near) continue;
            ++far;
            for (int c = 0; c < 3; ++c) changed += drawn.color.at(x, y)[c] != plain.color.at(x, y)[c] ? 1 : 0;
        }
    EXPECT_GT(far, 1000u);
    EXPECT_EQ(changed, 0u) << "the overlay drew away from the bones";
}

}  // namespace

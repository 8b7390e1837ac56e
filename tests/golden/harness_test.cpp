// Tests of the golden comparison itself, per golden scene, against the scene's limits
// (golden_limits.h):
//   - a render that differs from the reference only by its Monte Carlo noise (another seed)
//     passes: the limits do not fail a correct renderer on another machine, whose paths may
//     take other random numbers;
//   - the same render with a small deliberate regression fails, for each of: +2% exposure,
//     the camera shifted by one pixel, every light 10% darker, the least visible object
//     missing, and shadows off.
// The regressions are applied to the scene's own render (seed 0, as a regression on the
// reference's machine would show), and must exceed limits wide enough for the other seed.

#include "golden_limits.h"
#include "golden_support.h"

#include <engine/light.h>
#include <engine/scene_loader.h>

#include <iostream>
#include <map>

namespace {

using engine_test::DisplayDifference;
using engine_test::GoldenLimits;

// The seed of the noise-only render (the references use seed 0).
constexpr std::uint64_t kOtherSeed = 1;

// A scene light (Base: Light) or environment (Base: Environment) made darker by `scale`, or
// without shadows: its samples then claim the light is a hair's breadth from the shaded
// point, so the shadow ray tests nothing in between (the regression of a renderer that
// forgets its shadow rays).
template <class Base>
class AlteredLight final : public Base {
public:
    AlteredLight(std::shared_ptr<Base> original, float scale, bool shadows)
        : original_(std::move(original)), scale_(scale), shadows_(shadows) {}

    std::optional<engine::LightSample> sample(const glm::vec3& point, glm::vec2 u) const override {
        std::optional<engine::LightSample> s = original_->sample(point, u);
        if (!s) return s;
        s->radiance *= scale_;
        if (!shadows_) s->distance = 1e-4f;
        return s;
    }
    float pdf(const glm::vec3& point, const glm::vec3& wi, const glm::vec3& lightPoint) const override {
        return original_->pdf(point, wi, lightPoint);
    }
    glm::vec3 emitted(const glm::vec3& lightNormal, const glm::vec3& wo) const override {
        return scale_ * original_->emitted(lightNormal, wo);
    }
    glm::vec3 environment(const glm::vec3& dir) const override { return scale_ * original_->environment(dir); }
    bool isDelta() const override { return original_->isDelta(); }
    bool isInfinite() const override { return original_->isInfinite(); }
    std::shared_ptr<const engine::Shape> shape() const override { return original_->shape(); }
    void preprocess(const engine::Bounds3& sceneBounds) override { original_->preprocess(sceneBounds); }
    std::optional<engine::LightPreview> preview() const override {
        std::optional<engine::LightPreview> p = original_->preview();
        if (p) p->intensity *= scale_;
        return p;
    }

private:
    std::shared_ptr<Base> original_;
    float scale_;
    bool shadows_;
};

// Every light of the scene (not the environment) `scale` times as bright.
void darkenLights(engine::Scene& scene, float scale) {
    for (std::shared_ptr<engine::Light>& light : scene.lights) light = std::make_shared<AlteredLight<engine::Light>>(light, scale, true);
}

// No shadow rays for any light, the environment included.
void removeShadows(engine::Scene& scene) {
    for (std::shared_ptr<engine::Light>& light : scene.lights) light = std::make_shared<AlteredLight<engine::Light>>(light, 1.0f, false);
    if (scene.environment)
        scene.environment = std::make_shared<AlteredLight<engine::Environment>>(scene.environment, 1.0f, false);
}

// The node with geometry that covers the fewest pixels of the image but at least
// kMinimumObjectFraction of it (an object a viewer would miss), from the objectid AOV; -1 if
// none does.
constexpr double kMinimumObjectFraction = 0.01;
int leastVisibleNode(const engine::Scene& scene) {
    engine::RenderSettings settings = scene.settings;
    settings.samplesPerPixel = 1;
    const engine::RenderResult result =
        engine_test::renderScene(scene, settings, {engine::Aov::ObjectId}, false, 0, scene.frameTime(settings.frameStart));
    const engine::Image& ids = result.aovs.front().second;
    std::map<int, std::size_t> pixelsOf;
    for (float id : ids.pixels) {
        // The AOV holds node index + 1; other values (0 for no object, ids of what no node
        // holds) are compared as floats first, as they need not fit an int.
        if (id >= 1.0f && id <= float(scene.nodes.size())) ++pixelsOf[int(std::lround(id)) - 1];
    }
    int least = -1;
    for (const auto& [node, pixels] : pixelsOf)
        if (double(pixels) >= kMinimumObjectFraction * double(ids.pixels.size()) &&
            (least < 0 || pixels < pixelsOf[least]))
            least = node;
    return least;
}

engine::Image exposed(engine::Image image, float factor) {
    for (float& v : image.pixels) v *= factor;
    return image;
}

// The image a camera turned by one pixel to the left sees: every pixel takes its right
// neighbour's value (the last column repeats).
engine::Image shiftedByOnePixel(const engine::Image& image) {
    engine::Image shifted = image;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < image.channels; ++c) shifted.at(x, y)[c] = image.at(std::min(x + 1, image.width - 1), y)[c];
    return shifted;
}

class GoldenHarness : public testing::TestWithParam<std::string> {
protected:
    void SetUp() override {
        name_ = GetParam();
        limits_ = engine_test::limitsFor(engine_test::kGoldenLimits, name_);
        reference_ = engine::readDataImage(engine_test::kGoldenSceneFolder / "references" / (name_ + ".png"));
        output_ = engine_test::testOutputFolder("golden-harness");
    }

    std::unique_ptr<engine::Scene> loadScene() const {
        return engine::loadScene(engine_test::kGoldenSceneFolder / (name_ + ".json"), engine_test::fullRegistry());
    }

    // The display-space difference of a linear render from the reference.
    DisplayDifference compare(const engine::Image& linear, const std::string& what) const {
        const engine::Image shown = engine_test::displayImage(linear, output_ / (name_ + "." + what + ".png"));
        return engine_test::compareDisplay(shown, reference_, limits_.pixelLevels);
    }

    void expectCaught(const engine::Image& linear, const std::string& regression) const {
        const DisplayDifference d = compare(linear, regression);
        std::cout << name_ << " with " << regression << ": " << engine_test::describe(d) << "\n";
        EXPECT_FALSE(d.within(limits_)) << name_ << ": the golden comparison lets " << regression
                                        << " through: " << engine_test::describe(d);
    }

    std::string name_;
    GoldenLimits limits_;
    engine::Image reference_;
    std::filesystem::path output_;
};

TEST_P(GoldenHarness, PassesNoiseAndCatchesEachRegression) {
    const auto scene = loadScene();
    const DisplayDifference noise = compare(engine_test::renderGoldenFrame(*scene, kOtherSeed), "other-seed");
    // The measured spread, for choosing limits (docs/testing.md).
    RecordProperty("noise", engine_test::describe(noise));
    std::cout << name_ << ": seed " << kOtherSeed << " against the reference: " << engine_test::describe(noise) << "\n";
    EXPECT_GT(noise.worst, 0) << name_ << ": another seed gives the reference's image, so the seed does nothing";
    EXPECT_TRUE(noise.within(limits_)) << name_ << ": a render with another seed fails (" << engine_test::describe(noise)
                                       << "): the limits are tighter than the noise";

    const engine::Image actual = engine_test::renderGoldenFrame(*scene);
    expectCaught(exposed(actual, 1.02f), "+2% exposure");
    expectCaught(shiftedByOnePixel(actual), "a one-pixel camera shift");
    {
        const auto darker = loadScene();
        ASSERT_FALSE(darker->lights.empty()) << name_ << " has no light to darken";
        darkenLights(*darker, 0.9f);
        expectCaught(engine_test::renderGoldenFrame(*darker), "every light 10% darker");
    }
    {
        const auto missing = loadScene();
        const int node = leastVisibleNode(*missing);
        ASSERT_GE(node, 0) << name_ << ": no object covers " << kMinimumObjectFraction * 100 << "% of the image";
        missing->nodes[std::size_t(node)].visible = false;
        expectCaught(engine_test::renderGoldenFrame(*missing), "the node '" + missing->nodes[std::size_t(node)].name + "' missing");
    }
    {
        const auto shadowless = loadScene();
        removeShadows(*shadowless);
        expectCaught(engine_test::renderGoldenFrame(*shadowless), "shadows off");
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenHarness, testing::ValuesIn(engine_test::goldenScenes()), engine_test::goldenTestName);

}  // namespace

// The engine's geometry against POV-Ray 3.7's, scene by scene (tests/peers/NAME.json and its
// translation NAME.pov): POV-Ray's silhouette mask and camera distance, rendered once by
// tests/peers/make-references and committed as references/NAME.mask.png and
// references/NAME.distance.png, against the engine's mask and depth AOV of the same
// pixel-centre rays. Both renderers trace one ray through each pixel centre, so a correct
// engine agrees exactly up to rays that graze an edge and the peer's 16-bit quantisation of
// the distance; a camera off by a pixel, a mirrored rotation or a wrong size does not.

#include "peer_support.h"

#include <engine/image.h>
#include <engine/render.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using engine_test::SceneEdit;

// The distance pass stores distance / kDistanceRange in 16 bits (make-references passes
// Declare=DistanceRange=64 to POV-Ray): one level is 64 / 65535 m, about 1 mm.
constexpr double kDistanceRange = 64.0;
constexpr double kDistanceLevel = kDistanceRange / 65535.0;

// How far the engine may be from the peer. POV-Ray rounds the distance to the nearest level
// (measured: the engine's distances are within 0.504 levels of it on every pixel both hit),
// so half a level is the quantisation; the quarter level beyond it allows for the engine's
// single-precision hit distances (1e-7 relative, but up to 1e-5 on rays grazing a slope).
constexpr double kDepthToleranceLevels = 0.75;
// Pixels whose centre ray grazes a silhouette or a depth edge may hit in one renderer and
// miss (or hit another surface) in the other, by a rounding error: a handful of them pass.
// Measured: none in either scene. The regressions below move far more: the ball moved by one
// pixel 1,175 distances, its radius 2% larger 1,207, the block's rotation mirrored 190 mask
// pixels, the terrain 2% higher 85 mask pixels and every distance.
constexpr int kMaskPixels = 6;
constexpr int kDepthPixels = 6;

struct Passes {
    engine::Image mask;      // 1 channel, 1 where the pixel-centre ray hits
    engine::Image distance;  // 1 channel, metres along the ray; only where mask is 1
};

// The committed POV-Ray passes of scene `name`.
Passes peerPasses(const std::string& name) {
    const std::filesystem::path references = engine_test::kPeerFolder / "references";
    Passes passes{engine::readDataImage(references / (name + ".mask.png")),
                  engine::readDataImage(references / (name + ".distance.png"))};
    for (float& value : passes.distance.pixels) value = float(std::lround(value * 65535.0f) * kDistanceLevel);
    return passes;
}

// The engine's mask and depth AOV of `scene` at its size (one sample: colour is not compared).
Passes enginePasses(const engine::Scene& scene) {
    engine::RenderSettings settings = scene.settings;
    settings.samplesPerPixel = 1;
    engine::RenderResult result = engine_test::renderScene(scene, settings, {engine::Aov::Depth}, true);
    Passes passes{std::move(result.mask), {}};
    for (auto& [aov, image] : result.aovs)
        if (aov == engine::Aov::Depth) passes.distance = std::move(image);
    return passes;
}

struct Agreement {
    int maskPixels = 0;         // hit in one renderer only
    int depthPixels = 0;        // hit in both, distances further apart than the tolerance
    int compared = 0;           // hit in both
    double worstLevels = 0.0;   // largest distance difference where both hit, in peer levels
    bool within() const { return maskPixels <= kMaskPixels && depthPixels <= kDepthPixels; }
    std::string describe() const {
        std::ostringstream text;
        text << maskPixels << " mask pixels differ (allowed " << kMaskPixels << "), " << depthPixels << " of " << compared
             << " distances differ by more than " << kDepthToleranceLevels << " levels of " << kDistanceLevel * 1000.0
             << " mm (allowed " << kDepthPixels << "), the worst by " << worstLevels << " levels";
        return text.str();
    }
};

Agreement compare(const Passes& engine, const Passes& peer) {
    Agreement agreement;
    for (int y = 0; y < peer.mask.height; ++y)
        for (int x = 0; x < peer.mask.width; ++x) {
            const bool engineHit = engine.mask.at(x, y)[0] > 0.5f;
            const bool peerHit = peer.mask.at(x, y)[0] > 0.5f;
            if (engineHit != peerHit) ++agreement.maskPixels;
            if (!engineHit || !peerHit) continue;
            ++agreement.compared;
            const double levels = std::abs(double(engine.distance.at(x, y)[0]) - double(peer.distance.at(x, y)[0])) / kDistanceLevel;
            agreement.worstLevels = std::max(agreement.worstLevels, levels);
            if (levels > kDepthToleranceLevels) ++agreement.depthPixels;
        }
    return agreement;
}

// The engine's render of scene `name` (with `edits`) compared with the peer's passes.
Agreement agreementWithPeer(const std::string& name, const std::vector<SceneEdit>& edits = {}, const std::string& variant = "edited") {
    const Passes peer = peerPasses(name);
    const std::unique_ptr<engine::Scene> scene = engine_test::loadPeerScene(name, edits, variant);
    const Passes engine = enginePasses(*scene);
    EXPECT_EQ(engine.mask.width, peer.mask.width);
    EXPECT_EQ(engine.mask.height, peer.mask.height);
    EXPECT_EQ(peer.distance.width, peer.mask.width);
    EXPECT_EQ(peer.distance.height, peer.mask.height);
    if (engine.mask.width != peer.mask.width || engine.mask.height != peer.mask.height || peer.distance.width != peer.mask.width ||
        peer.distance.height != peer.mask.height) {
        Agreement mismatch;
        mismatch.maskPixels = peer.mask.width * peer.mask.height;  // fails within(), as the sizes already did
        return mismatch;
    }
    const Agreement agreement = compare(engine, peer);
    std::cout << name << (edits.empty() ? "" : " (" + variant + ")") << ": " << agreement.describe() << "\n";
    return agreement;
}

class PovRayAgreement : public testing::TestWithParam<std::string> {};

TEST_P(PovRayAgreement, MaskAndDepthMatchThePeer) {
    const Agreement agreement = agreementWithPeer(GetParam());
    EXPECT_GT(agreement.compared, 1000) << "the scene should cover much of the image";
    EXPECT_TRUE(agreement.within()) << GetParam() << ": " << agreement.describe();
}

INSTANTIATE_TEST_SUITE_P(Scenes, PovRayAgreement, testing::Values("csg", "heightfield"));

// The comparison can fail: small deliberate regressions of the engine's scene each exceed the
// limits. One pixel at the ball's distance (4.6 m) is 2 * 4.6 m * tan(25 deg) / 160 = 0.027 m.
TEST(PovRayRegressions, CatchesAnObjectMovedByOnePixel) {
    const Agreement moved = agreementWithPeer("csg", {{"\"translate\": [1.3, 0.5, 0.7]", "\"translate\": [1.327, 0.5, 0.7]"}}, "ball-moved");
    EXPECT_FALSE(moved.within()) << moved.describe();
}

TEST(PovRayRegressions, CatchesARadiusTwoPercentLarger) {
    const Agreement larger = agreementWithPeer("csg", {{"\"radius\": 0.5}", "\"radius\": 0.51}"}}, "ball-larger");
    EXPECT_FALSE(larger.within()) << larger.describe();
}

TEST(PovRayRegressions, CatchesAMirroredRotation) {
    const Agreement mirrored = agreementWithPeer("csg", {{"\"rotate\": [0, 25, 0]", "\"rotate\": [0, -25, 0]"}}, "block-mirrored");
    EXPECT_FALSE(mirrored.within()) << mirrored.describe();
}

TEST(PovRayRegressions, CatchesHeightsTwoPercentHigher) {
    const Agreement higher = agreementWithPeer("heightfield", {{"\"scale\": 4}", "\"scale\": 4.08}"}}, "higher");
    EXPECT_FALSE(higher.within()) << higher.describe();
}

}  // namespace

// A real window on a virtual X server (xvfb-run): the screenshot of its last frame is the
// image the headless path draws. Its own binary, labelled "xvfb": the sanitizer pass runs it
// without leak detection (see tools/run-tests).

#include "spawn_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace {

namespace fs = std::filesystem;
using viewer_test::Outcome;
using viewer_test::outputFolder;
using viewer_test::run;
using viewer_test::viewer;

const fs::path kSource = ENGINE_SOURCE_DIR;

// Without xvfb-run the window tests cannot run: a developer's machine skips them, but CI
// (CI=true, as .ci/run and the usual CI services set) fails, so they never go missing there
// unnoticed.
class ViewerWindow : public testing::Test {
protected:
    void SetUp() override {
        if (system("command -v xvfb-run > /dev/null 2>&1") == 0) return;
        const char* ci = std::getenv("CI");
        if (ci && std::string(ci) == "true")
            FAIL() << "xvfb-run is not installed and CI=true: the window tests must run in CI (tools/install-deps installs it)";
        GTEST_SKIP() << "xvfb-run is not installed (tools/install-deps installs it)";
    }
};

// A real window on a virtual X server: the screenshot of its last frame is the image the
// headless path draws.
TEST_F(ViewerWindow, ScreenshotUnderXvfbMatchesHeadless) {
    const fs::path folder = outputFolder("xvfb");
    const std::string scene = (kSource / "scenes/cornell-box.json").string();
    const Outcome window = run("xvfb-run", {"-a", "-s", "-screen 0 640x480x24", VIEWER_BINARY, scene, "--exit-after", "3",
                                            "--screenshot", (folder / "window.png").string(), "--width", "120", "--height", "90"},
                               folder);
    ASSERT_EQ(window.status, 0) << window.output;
    const Outcome headless = viewer({scene, "--headless", "-o", (folder / "headless.png").string(), "--width", "120", "--height", "90"}, folder);
    ASSERT_EQ(headless.status, 0) << headless.output;
    const engine::Image a = engine::readImage(folder / "window.png"), b = engine::readImage(folder / "headless.png");
    ASSERT_EQ(a.width, 120);
    ASSERT_EQ(a.height, 90);
    const engine::ImageComparison comparison = engine::compareImages(a, b, 0.03f);
    EXPECT_LE(comparison.failingFraction(), 0.002) << comparison.failingPixels << " pixels differ";
    // Not a black frame: the box is lit.
    double sum = 0.0;
    for (float v : a.pixels) sum += v;
    EXPECT_GT(sum / double(a.pixels.size()), 0.01);
}

// --offline starts in the offline view: the screenshot is the Embree renderer's progressive
// image, which for the Whitted Cornell box looks like the renderer's own (mean brightness).
TEST_F(ViewerWindow, OfflineViewShowsTheRenderersImage) {
    const fs::path folder = outputFolder("xvfb-offline");
    const std::string scene = (kSource / "tests/golden/cornell-whitted.json").string();
    const Outcome window = run("xvfb-run", {"-a", "-s", "-screen 0 640x480x24", VIEWER_BINARY, scene, "--offline", "--exit-after",
                                            "60", "--screenshot", (folder / "offline.png").string(), "--width", "64", "--height", "64"},
                               folder);
    ASSERT_EQ(window.status, 0) << window.output;
    const engine::Image shot = engine::readImage(folder / "offline.png");
    const engine::Image reference = engine::readImage(kSource / "tests/golden/references/cornell-whitted.png");
    auto mean = [](const engine::Image& image) {
        double sum = 0.0;
        for (float v : image.pixels) sum += v;
        return sum / double(image.pixels.size());
    };
    ASSERT_EQ(shot.width, 64);
    EXPECT_GT(mean(shot), 0.01) << "the offline view showed nothing";
    EXPECT_NEAR(mean(shot), mean(reference), 0.25 * mean(reference));
}

}  // namespace

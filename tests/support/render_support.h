#pragma once

// Shared by the tests that render: one registry with the built-in types and every plugin of
// this build, and scene files written from test strings.

#include <engine/registry.h>
#include <engine/render.h>
#include <engine/scene.h>

#include <filesystem>
#include <memory>
#include <string>

namespace engine_test {

// Built-in types plus every plugin in ENGINE_PLUGIN_DIR, loaded once per process.
const engine::Registry& fullRegistry();

// A fresh folder under the build tree for this test's files.
std::filesystem::path testOutputFolder(const std::string& name);

// Writes `text` as <folder>/<name>.json and loads it with fullRegistry().
std::unique_ptr<engine::Scene> loadSceneText(const std::string& text, const std::string& name);

// Renders a scene's first frame with its own settings (adjusted by the caller beforehand).
engine::RenderResult renderScene(const engine::Scene& scene, const engine::RenderSettings& settings,
                                 std::vector<engine::Aov> aovs = {}, bool mask = false, int threads = 0,
                                 double time = 0.0);

// Mean of a channel over the pixels where `where` (a 1-channel image) is > 0.5, or over all
// pixels if `where` is null.
double channelMean(const engine::Image& image, int channel, const engine::Image* where = nullptr);

}  // namespace engine_test

#include "render_support.h"

#include <engine/plugin_host.h>
#include <engine/scene_loader.h>

#include <fstream>

namespace engine_test {

const engine::Registry& fullRegistry() {
    static engine::Registry registry;
    static engine::PluginHost host(registry);
    static const bool loaded = [] {
        engine::registerBuiltinTypes(registry);
        host.loadSearchPath({ENGINE_PLUGIN_DIR});
        return true;
    }();
    (void)loaded;
    return registry;
}

std::filesystem::path testOutputFolder(const std::string& name) {
    const std::filesystem::path folder = std::filesystem::path(ENGINE_BINARY_DIR) / "test-output" / name;
    std::filesystem::create_directories(folder);
    return folder;
}

std::unique_ptr<engine::Scene> loadSceneText(const std::string& text, const std::string& name) {
    const std::filesystem::path file = testOutputFolder("scenes") / (name + ".json");
    std::ofstream(file) << text;
    return engine::loadScene(file, fullRegistry());
}

engine::RenderResult renderScene(const engine::Scene& scene, const engine::RenderSettings& settings,
                                 std::vector<engine::Aov> aovs, bool mask, int threads, double time) {
    engine::Renderer renderer(scene, fullRegistry());
    engine::RenderRequest request;
    request.settings = settings;
    request.aovs = std::move(aovs);
    request.mask = mask;
    request.threads = threads;
    request.time = time;
    return renderer.render(request);
}

double channelMean(const engine::Image& image, int channel, const engine::Image* where) {
    double sum = 0.0;
    std::size_t count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (where && where->at(x, y)[0] <= 0.5f) continue;
            sum += image.at(x, y)[channel];
            ++count;
        }
    return count ? sum / double(count) : 0.0;
}

}  // namespace engine_test

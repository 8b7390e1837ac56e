#include <csg/scene_solids.h>

#include <engine/geometry.h>
#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/scene_loader.h>

#include <algorithm>
#include <cstdio>
#include <map>

namespace csg {

std::vector<NamedSolid> loadSceneSolids(const std::filesystem::path& scenePath) {
    engine::Registry registry;
    engine::registerBuiltinTypes(registry);
    engine::PluginHost host(registry);
    for (const auto& folder : engine::PluginHost::defaultSearchPath()) {
        std::error_code ec;
        std::vector<std::filesystem::path> libraries;
        for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
            if (entry.path().extension() == ".so" && entry.path().filename() != "csg.so") libraries.push_back(entry.path());
        std::sort(libraries.begin(), libraries.end());
        for (const auto& library : libraries) {
            const engine::LoadResult result = host.load(library);
            if (!result.ok()) std::fprintf(stderr, "warning: %s\n", result.message.c_str());
        }
    }
    std::map<const engine::Geometry*, std::pair<ParsedSolid, Representation>> solids;
    registry.add({engine::Category::Geometry, "csg", "constructive solid geometry", "<in-process>",
                  [&solids](const engine::Properties& p, engine::HostServices& s) -> std::shared_ptr<engine::SceneObject> {
                      // Only the tree is wanted: a geometry without a shape stands in for it.
                      auto geometry = std::make_shared<engine::StaticGeometry>(nullptr);
                      Representation representation = readRepresentation(p);
                      solids[geometry.get()] = {readSolid(p, s), std::move(representation)};
                      return geometry;
                  }});
    const auto scene = engine::loadScene(scenePath, registry);
    std::vector<NamedSolid> result;
    for (std::size_t i = 0; i < scene->geometries.size(); ++i) {
        auto it = solids.find(scene->geometries[i].get());
        if (it != solids.end()) result.push_back({scene->geometryNames[i], std::move(it->second.first), std::move(it->second.second)});
    }
    return result;
}

}  // namespace csg

// csg-info SCENE [--resolution N]: the mass properties of every CSG solid in a scene file, as a
// JSON array with one object per solid: name, volume, centroid, inertia (3x3 about the
// centroid, unit density), bounds, and the estimated error bounds of the method (see
// <csg/mass.h>). Units are the scene's; quantities are in the solid's own (geometry) space.
//
// The other geometry types come from the plugins on the search path; "csg" is registered
// in-process so that the tool can keep each solid's tree.

#include <csg/mass.h>
#include <csg/parse.h>

#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/plugin_host.h>
#include <engine/registry.h>
#include <engine/scene_loader.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>

namespace {

nlohmann::json vector(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

int usage() {
    std::fprintf(stderr, "usage: csg-info SCENE [--resolution N]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scenePath;
    int resolution = 512;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc) {
            resolution = std::atoi(argv[++i]);
            if (resolution < 8 || resolution > 16384) {
                std::fprintf(stderr, "csg-info: --resolution must be in [8, 16384]\n");
                return 2;
            }
        } else if (argv[i][0] == '-' || !scenePath.empty()) {
            return usage();
        } else {
            scenePath = argv[i];
        }
    }
    if (scenePath.empty()) return usage();

    try {
        engine::Registry registry;
        engine::registerBuiltinTypes(registry);
        engine::PluginHost host(registry);
        for (const auto& folder : engine::PluginHost::defaultSearchPath()) {
            std::error_code ec;
            std::vector<std::filesystem::path> libraries;
            for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
                if (entry.path().extension() == ".so" && entry.path().filename() != "csg.so")
                    libraries.push_back(entry.path());
            std::sort(libraries.begin(), libraries.end());
            for (const auto& library : libraries) {
                const engine::LoadResult result = host.load(library);
                if (!result.ok()) std::fprintf(stderr, "csg-info: warning: %s\n", result.message.c_str());
            }
        }
        std::map<const engine::Geometry*, std::shared_ptr<const csg::Solid>> solids;
        registry.add({engine::Category::Geometry, "csg", "constructive solid geometry", "<csg-info>",
                      [&solids](const engine::Properties& p, engine::HostServices& s) -> std::shared_ptr<engine::SceneObject> {
                          csg::ParsedSolid parsed = csg::readSolid(p, s);
                          // csg-info needs the tree only; a mesh-free geometry stands in for the shape.
                          auto geometry = std::make_shared<engine::StaticGeometry>(nullptr);
                          solids[geometry.get()] = parsed.solid;
                          return geometry;
                      }});

        const auto scene = engine::loadScene(scenePath, registry);
        nlohmann::json out = nlohmann::json::array();
        for (std::size_t i = 0; i < scene->geometries.size(); ++i) {
            auto it = solids.find(scene->geometries[i].get());
            if (it == solids.end()) continue;
            const csg::Solid& solid = *it->second;
            const csg::MassProperties mass = csg::massProperties(solid, resolution);
            nlohmann::json inertia = nlohmann::json::array();
            for (int r = 0; r < 3; ++r) inertia.push_back({mass.inertia[0][r], mass.inertia[1][r], mass.inertia[2][r]});
            nlohmann::json entry;
            entry["name"] = scene->geometryNames[i];
            entry["volume"] = mass.volume;
            entry["centroid"] = vector(mass.centroid);
            entry["inertia"] = inertia;
            entry["bounds"] = {{"min", vector(solid.bounds().lower)}, {"max", vector(solid.bounds().upper)}};
            entry["primitives"] = solid.primitives().size();
            entry["error_estimate"] = {{"volume", mass.volumeError},
                                       {"centroid", mass.centroidError},
                                       {"inertia", mass.inertiaError},
                                       {"resolution", mass.resolution}};
            out.push_back(entry);
        }
        std::cout << out.dump(2) << "\n";
        return 0;
    } catch (const engine::Error& e) {
        std::fprintf(stderr, "csg-info: %s\n", e.what());
        return 1;
    }
}

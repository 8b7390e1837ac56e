// csg-info SCENE [--resolution N]: the mass properties of every CSG solid in a scene file, as a
// JSON array with one object per solid: name, volume, centroid, inertia (3x3 about the
// centroid, unit density), bounds, and the estimated error bounds of the method (see
// <csg/mass.h>). Units are the scene's; quantities are in the solid's own (geometry) space.

#include <csg/mass.h>
#include <csg/scene_solids.h>

#include <engine/error.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <iostream>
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
        const std::vector<csg::NamedSolid> solids = csg::loadSceneSolids(scenePath);
        nlohmann::json out = nlohmann::json::array();
        for (const csg::NamedSolid& named : solids) {
            const csg::Solid& solid = *named.parsed.solid;
            const csg::MassProperties mass = csg::massProperties(solid, resolution);
            nlohmann::json inertia = nlohmann::json::array();
            for (int r = 0; r < 3; ++r) inertia.push_back({mass.inertia[0][r], mass.inertia[1][r], mass.inertia[2][r]});
            nlohmann::json entry;
            entry["name"] = named.name;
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

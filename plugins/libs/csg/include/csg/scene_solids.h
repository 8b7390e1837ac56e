#pragma once

// The CSG solids of a scene file, for tools that need the trees themselves (csg-info, the
// benchmark, converters): the scene is loaded with the engine's built-in types, every plugin
// on the default search path except the csg plugin itself, and "csg" registered in-process.

#include <csg/parse.h>

#include <filesystem>
#include <string>
#include <vector>

namespace csg {

struct NamedSolid {
    std::string name;  // the entry of "geometries", or the key path of an inline geometry
    ParsedSolid parsed;
    Representation representation;  // how the scene renders it (its brep_* keys)
};

// Throws engine::Error (SceneError for mistakes in the file) like engine::loadScene.
std::vector<NamedSolid> loadSceneSolids(const std::filesystem::path& scene);

}  // namespace csg

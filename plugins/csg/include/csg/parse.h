#pragma once

// Reading a CSG tree from a scene file's "csg" geometry (see docs/csg.md for the format).

#include <csg/solid.h>

#include <engine/material.h>
#include <engine/properties.h>
#include <engine/registry.h>

#include <memory>
#include <string>
#include <vector>

namespace csg {

struct ParsedSolid {
    std::shared_ptr<const Solid> solid;
    // By material slot (Solid::Leaf::materialSlot); a null entry means "the scene's default".
    std::vector<std::shared_ptr<const engine::Material>> materials;
    std::vector<std::string> materialNames;
};

// Reads "solid" (the tree) and "solids" (named trees that nodes can "use") from `properties`.
// Every mistake is a SceneError located at the offending key.
ParsedSolid readSolid(const engine::Properties& properties, engine::HostServices& services);

}  // namespace csg

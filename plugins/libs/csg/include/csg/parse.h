#pragma once

// Reading a CSG tree from a scene file's "csg" geometry (see docs/csg.md for the format).

#include <csg/solid.h>

#include <engine/material.h>
#include <engine/properties.h>
#include <engine/registry.h>

#include <memory>
#include <optional>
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

// How a "csg" geometry is rendered (docs/csg.md, "Rendering the B-rep"): the exact ray-traced
// tree, or the tree's B-rep as a triangle mesh built with these options (the solid library's
// CsgBrepOptions; unset values keep its defaults). The brep_* keys are read only for
// "representation": "brep", so elsewhere they are reported as unused.
struct Representation {
    bool brep = false;
    std::string method = "auto";  // "auto", "exact" or "level_set"
    std::optional<int> resolution;
    std::optional<double> tolerance;
    std::optional<double> adaptivity;
};
Representation readRepresentation(const engine::Properties& properties);

}  // namespace csg

#pragma once

// The "foot_planting" key of the character geometry (docs/characters.md#foot-planting):
//
//   "foot_planting": {"ground": {"type": "terrain.fractal", ...},
//                     "legs": [{"hip": "b_LeftLeg01_015", "knee": "b_LeftLeg02_016", "ankle": "b_LeftFoot01_017"}, ...]}

#include "foot_planting.h"

#include <engine/properties.h>
#include <engine/registry.h>

#include <memory>
#include <optional>
#include <vector>

namespace character {

struct FootPlanting {
    std::shared_ptr<const engine::Geometry> groundGeometry;  // keeps `ground` alive
    const engine::Ground* ground = nullptr;
    std::vector<Leg> legs;
};

// Reads the key if present: the ground (an inline geometry object whose type implements
// engine::Ground) and the legs by joint names, each checked against the skeleton.
std::optional<FootPlanting> readFootPlanting(const engine::Properties& properties, engine::HostServices& services, const Skeleton& skeleton);

}  // namespace character

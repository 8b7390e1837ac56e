#include "planting_keys.h"

#include <engine/geometry.h>

#include <string>

namespace character {

namespace {

std::uint32_t jointNamed(const engine::Properties& leg, const char* key, const Skeleton& skeleton) {
    const std::string name = leg.getRequired<std::string>(key);
    for (std::size_t j = 0; j < skeleton.size(); ++j)
        if (skeleton.names[j] == name) return std::uint32_t(j);
    std::string names;
    for (const std::string& joint : skeleton.names) names += (names.empty() ? "\"" : ", \"") + joint + "\"";
    throw leg.error(key, "no joint \"" + name + "\" in the skeleton; its joints: " + names);
}

}  // namespace

std::optional<FootPlanting> readFootPlanting(const engine::Properties& properties, engine::HostServices& services, const Skeleton& skeleton) {
    const std::optional<engine::Properties> planting = properties.getOptionalObject("foot_planting");
    if (!planting) return std::nullopt;
    FootPlanting result;
    const engine::Properties groundProperties = planting->getObject("ground");
    const std::string type = groundProperties.getRequired<std::string>("type");
    result.groundGeometry = services.create<engine::Geometry>(type, groundProperties);
    result.ground = result.groundGeometry ? engine::ground(*result.groundGeometry) : nullptr;
    if (!result.ground) throw planting->error("ground", "a geometry of type \"" + type + "\" is not a ground (only types implementing engine::Ground are, e.g. terrain.fractal)");
    if (!planting->has("legs")) throw planting->error("legs", "expected the legs to plant: [{\"hip\": ..., \"knee\": ..., \"ankle\": ...}, ...]");
    for (const engine::Properties& legProperties : planting->getObjectArray("legs")) {
        Leg leg{jointNamed(legProperties, "hip", skeleton), jointNamed(legProperties, "knee", skeleton), jointNamed(legProperties, "ankle", skeleton)};
        if (skeleton.parents[leg.knee] != int(leg.hip)) throw legProperties.error("knee", "the knee's parent joint is not the hip");
        if (skeleton.parents[leg.ankle] != int(leg.knee)) throw legProperties.error("ankle", "the ankle's parent joint is not the knee");
        for (const Leg& other : result.legs)
            for (std::uint32_t a : {leg.hip, leg.knee, leg.ankle})
                for (std::uint32_t b : {other.hip, other.knee, other.ankle})
                    if (a == b) throw legProperties.error("joint \"" + skeleton.names[a] + "\" is in two legs");
        result.legs.push_back(leg);
    }
    if (result.legs.empty()) throw planting->error("legs", "expected at least one leg");
    return result;
}

}  // namespace character

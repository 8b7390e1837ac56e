#pragma once

// The mesh plugin's loaders as the plugin calls them: a geometry's properties bag and host
// services with the engine's built-in types (the materials an MTL file makes).

#include "fuzz_support.h"

#include <engine/document.h>
#include <engine/properties.h>
#include <engine/registry.h>

namespace engine_fuzz {

inline engine::HostServices& meshHostServices() {
    static const engine::Registry registry = [] {
        engine::Registry r;
        engine::registerBuiltinTypes(r);
        return r;
    }();
    static engine::BasicHostServices services(registry);
    return services;
}

// {"type": "mesh", "file": <file>} at geometries.fuzz, in the work folder.
inline engine::Properties meshProperties(const std::string& file) {
    engine::Value object = engine::Value::makeObject();
    object.set("type", engine::Value::makeString("mesh"));
    object.set("file", engine::Value::makeString(file));
    return engine::Properties(std::move(object), "geometries.fuzz", workFolder());
}

}  // namespace engine_fuzz

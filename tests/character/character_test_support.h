#pragma once

// Shared by the character tests: the built-in types with the character, shapes and (where built) terrain plugins loaded
// from the build tree (CHARACTER_PLUGIN, SHAPES_PLUGIN, TERRAIN_PLUGIN), the test data (CHARACTER_TEST_DATA, tests/character/data) and
// geometries made from JSON text.

#include <engine/error.h>
#include <engine/geometry.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/registry.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace character_test {

inline const engine::Registry& registry() {
    static engine::Registry registry;
    static engine::PluginHost host(registry);
    static const bool loaded = [] {
        engine::registerBuiltinTypes(registry);
#ifdef TERRAIN_PLUGIN
        const char* const libraries[] = {CHARACTER_PLUGIN, SHAPES_PLUGIN, TERRAIN_PLUGIN};
#else
        const char* const libraries[] = {CHARACTER_PLUGIN, SHAPES_PLUGIN};
#endif
        for (const char* library : libraries)
            if (const engine::LoadResult result = host.load(library); !result.ok()) throw engine::Error(result.message);
        return true;
    }();
    (void)loaded;
    return registry;
}

inline std::filesystem::path dataFile(const std::string& name) { return std::filesystem::path(CHARACTER_TEST_DATA) / name; }

// A geometry from an object such as {"type": "character", "file": "..."}; relative paths are
// resolved in the test data folder.
inline std::shared_ptr<engine::Geometry> createCharacter(const std::string& json) {
    engine::BasicHostServices services(registry());
    const engine::Properties properties(engine::parseJson(json, "test.json"), "geometry", CHARACTER_TEST_DATA);
    return std::static_pointer_cast<engine::Geometry>(registry().create(engine::Category::Geometry, properties, services));
}

// Standard base64 (RFC 4648), characters outside the alphabet skipped: the tests' own decoder
// for glTF data URIs.
inline std::vector<unsigned char> decodeBase64(const std::string& text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    unsigned bits = 0;
    int count = 0;
    for (char c : text) {
        const int v = value(c);
        if (v < 0) continue;
        bits = (bits << 6) | unsigned(v);
        count += 6;
        if (count >= 8) {
            count -= 8;
            out.push_back(static_cast<unsigned char>((bits >> count) & 0xffu));
        }
    }
    return out;
}

}  // namespace character_test

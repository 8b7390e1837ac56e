#pragma once

// Shared by the peer tests: the scenes of tests/peers/, loaded as committed or with small
// deliberate edits (the regressions each test must catch).

#include "render_support.h"

#include <engine/scene_loader.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace engine_test {

inline const std::filesystem::path kPeerFolder = std::filesystem::path(ENGINE_SOURCE_DIR) / "tests" / "peers";

// One textual edit of a scene file: `from` must occur in it exactly once.
struct SceneEdit {
    std::string from;
    std::string to;
};

// tests/peers/NAME.json with `edits` applied, written to the build tree as NAME-VARIANT.json
// and loaded, its files (`"file": "..."`, the height map) still read from tests/peers/.
// Without edits, the committed file itself.
inline std::unique_ptr<engine::Scene> loadPeerScene(const std::string& name, const std::vector<SceneEdit>& edits = {},
                                                    const std::string& variant = "edited") {
    const std::filesystem::path committed = kPeerFolder / (name + ".json");
    if (edits.empty()) return engine::loadScene(committed, fullRegistry());
    std::ifstream in(committed);
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    for (const SceneEdit& edit : edits) {
        const std::size_t at = text.find(edit.from);
        EXPECT_NE(at, std::string::npos) << name << ".json has no '" << edit.from << "'";
        EXPECT_EQ(text.find(edit.from, at + 1), std::string::npos) << name << ".json has '" << edit.from << "' twice";
        if (at != std::string::npos) text.replace(at, edit.from.size(), edit.to);
    }
    const std::string fileKey = "\"file\": \"";
    for (std::size_t at = text.find(fileKey); at != std::string::npos; at = text.find(fileKey, at + 1))
        text.insert(at + fileKey.size(), (kPeerFolder / "").string());
    const std::filesystem::path file = testOutputFolder("peers") / (name + "-" + variant + ".json");
    std::ofstream(file) << text;
    return engine::loadScene(file, fullRegistry());
}

}  // namespace engine_test

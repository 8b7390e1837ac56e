#pragma once

#include <engine/api.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <filesystem>
#include <memory>

namespace engine {

// The scene file format version this engine reads (the root's "version").
inline constexpr int kSceneFormatVersion = 1;

struct SceneLoadOptions {
    // Import warnings of the files the scene names (meshes made by other tools) become errors
    // (HostServices::strictImport). The scene file itself is always strict.
    bool strictImport = false;
};

// Parses a scene file, its includes and everything it references, and creates every object
// through the registry. All problems found are reported together in one SceneError
// (up to DiagnosticSink::kDefaultCap), each with file:line:column and key path. Import
// warnings are in the scene's importWarnings.
ENGINE_API std::unique_ptr<Scene> loadScene(const std::filesystem::path& file, const Registry& registry,
                                            const SceneLoadOptions& options = {});

}  // namespace engine

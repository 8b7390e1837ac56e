#pragma once

#include <engine/api.h>
#include <engine/registry.h>
#include <engine/scene.h>

#include <filesystem>
#include <memory>

namespace engine {

// The scene file format version this engine reads (the root's "version").
inline constexpr int kSceneFormatVersion = 1;

// Parses a scene file, its includes and everything it references, and creates every object
// through the registry. All problems found are reported together in one SceneError
// (up to DiagnosticSink::kDefaultCap), each with file:line:column and key path.
ENGINE_API std::unique_ptr<Scene> loadScene(const std::filesystem::path& file, const Registry& registry);

}  // namespace engine

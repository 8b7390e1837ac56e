#pragma once

// Files that appear whole or not at all: written under a temporary name in the same folder
// and renamed into place, so that no reader (another process, a run after a crash or Ctrl-C)
// ever finds half a file.

#include <engine/api.h>

#include <filesystem>
#include <functional>

namespace engine {

// Calls write(temporary) and renames the temporary to `path`. If write throws or the rename
// fails, the temporary is removed and the error goes on (the rename's as an engine::Error
// naming `path`). The temporary is hidden (a leading dot), unique to the process and the call,
// and ends with path's extension, for writers that pick a format by it.
ENGINE_API void writeAtomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace engine

#pragma once

// Reading the library's JSON files (feature lines, animations, atlases) through the engine's
// located parser, so that every error names file:line:column and the key.

#include <engine/document.h>
#include <engine/error.h>
#include <engine/properties.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace anim2d::detail {

// The file's root object (anything else is a located error); relative paths in it are
// relative to the file's folder.
inline engine::Properties readObjectFile(const std::filesystem::path& path) {
    return engine::Properties(engine::parseJsonFile(path), "", path.parent_path());
}

// Refuses an array key with more than `limit` entries before anything is built from it.
inline void checkArraySize(const engine::Properties& p, std::string_view key, int limit) {
    const engine::Value* items = p.value().find(key);
    if (items && items->isArray() && items->items().size() > std::size_t(limit))
        throw p.error(key, std::to_string(items->items().size()) + " entries: at most " + std::to_string(limit) + " are allowed");
}

}  // namespace anim2d::detail

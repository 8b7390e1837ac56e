#pragma once

// The warnings of one mesh import: recoverable problems of a file another tool wrote, each
// worked around by a documented fallback (docs/geometry.md, "Lenient import").

#include <engine/error.h>
#include <engine/registry.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace meshio {

class ImportReport {
public:
    // `keyPath` is the scene key that named the file ("geometries.bunny.file"). In strict mode
    // every warning is thrown as an error instead.
    ImportReport(std::string keyPath, bool strict) : keyPath_(std::move(keyPath)), strict_(strict) {}

    bool strict() const { return strict_; }

    // A problem of `file` at `line` (0: not tied to a line) and the fallback that works around
    // it. Strict: throws engine::Error "<file>: line N: <problem>". Otherwise the first report
    // of a problem in a file is kept and later ones only counted, so a problem repeated on
    // every line is one warning.
    void warn(const std::filesystem::path& file, int line, const std::string& problem, const std::string& fallback);

    // Hands the warnings to the host, once each, as "<problem>; <fallback>" with how often the
    // problem occurred, located at the file and line of its first occurrence.
    void flush(engine::HostServices& services) const;

private:
    struct Entry {
        engine::FileLoc loc;
        std::string problem;
        std::string fallback;
        std::size_t count = 1;
    };

    std::string keyPath_;
    bool strict_;
    std::vector<Entry> entries_;
};

// "<file>: line N: " (or "<file>: " for line 0), the prefix of the loaders' messages.
std::string locationPrefix(const std::filesystem::path& file, int line);

}  // namespace meshio

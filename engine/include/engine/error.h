#pragma once

#include <engine/api.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace engine {

// Where a value came from in a scene file. line and column are 1-based; 0 means unknown.
struct ENGINE_API FileLoc {
    std::string file;
    int line = 0;
    int column = 0;

    // "file:line:column", "file:line" when the column is unknown (a line of an imported mesh
    // file), or just "file" when the position is unknown.
    std::string toString() const;
};

// One user-facing problem: "file:line:column: key.path: message".
struct ENGINE_API Diagnostic {
    Diagnostic() = default;
    Diagnostic(FileLoc where, std::string key, std::string text)
        : loc(std::move(where)), keyPath(std::move(key)), message(std::move(text)) {}

    FileLoc loc;
    std::string keyPath;  // e.g. "objects[2].radius"; empty when the error concerns the file
    std::string message;

    std::string toString() const;
};

// Any failure of the engine that a user can act on. Library code throws; only main() prints.
class ENGINE_API Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// One or more problems found in a scene description, in the order they were found.
class ENGINE_API SceneError : public Error {
public:
    explicit SceneError(std::vector<Diagnostic> diagnostics);
    explicit SceneError(Diagnostic diagnostic);

    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

// Collects diagnostics so that a user sees all of a file's mistakes in one run. Reaching the
// cap throws at once; throwIfAny() throws what was collected.
class ENGINE_API DiagnosticSink {
public:
    static constexpr std::size_t kDefaultCap = 50;
    explicit DiagnosticSink(std::size_t cap = kDefaultCap) : cap_(cap) {}

    void add(Diagnostic diagnostic);
    void add(const SceneError& error);  // merges an error thrown by a nested step
    bool empty() const { return diagnostics_.empty(); }
    std::size_t size() const { return diagnostics_.size(); }
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
    void throwIfAny();

private:
    std::size_t cap_;
    std::vector<Diagnostic> diagnostics_;
};

}  // namespace engine

#pragma once

// The typed parameter bag through which a plugin reads its part of a scene file.
//
// Every read marks the key as used. After a factory returns, the host calls
// checkAllUsed(), which reports every key the plugin never asked for, so a typo such as
// "radus" fails loudly instead of silently using a default. Type errors, out-of-range
// values and non-finite numbers throw SceneError at the value's file:line:column.

#include <engine/api.h>
#include <engine/document.h>
#include <engine/error.h>

#include <glm/glm.hpp>

#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace engine {

// An allowed interval for numbers (applied to each component of a vector).
struct ENGINE_API Range {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool minExclusive = false;  // true: value must be > min (e.g. a radius)

    static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
    static Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
    static Range unit() { return {0.0, 1.0, false}; }
    bool contains(double x) const;
    std::string describe() const;  // e.g. "> 0", "in [0, 1]"
};

class ENGINE_API Properties {
public:
    // `object` must be a JSON object. keyPath is the object's own path ("materials.red");
    // baseDir is where relative file paths in it are resolved (the scene file's folder).
    Properties(Value object, std::string keyPath, std::filesystem::path baseDir);

    const std::string& keyPath() const { return keyPath_; }
    std::string keyPath(std::string_view key) const;  // keyPath() + "." + key
    const FileLoc& loc() const;                        // the object's own location
    const std::filesystem::path& baseDir() const { return baseDir_; }
    const Value& value() const;                        // the whole object, nothing marked used

    bool has(std::string_view key) const;  // does not mark the key used

    // Supported T: bool, int, float, double, std::string, glm::vec2, glm::vec3, glm::vec4,
    // glm::ivec2, std::vector<float>, std::vector<std::string>. A vecN is a JSON array of N
    // numbers. `range` applies to numbers and to each component of a vector.
    template <class T>
    T get(std::string_view key, const T& defaultValue, Range range = {}) const;
    template <class T>
    T getRequired(std::string_view key, Range range = {}) const;
    template <class T>
    std::optional<T> getOptional(std::string_view key, Range range = {}) const;

    // A colour: a single number (grey) or [r, g, b]; components must be >= 0.
    glm::vec3 getColor(std::string_view key, glm::vec3 defaultValue) const;
    // One of the listed strings; anything else is an error that lists the choices.
    std::string getEnum(std::string_view key, std::string_view defaultValue,
                        std::initializer_list<std::string_view> choices) const;
    // A file path relative to baseDir(). The file must exist: a missing file is an error
    // naming the path as written, the resolved path and the key.
    std::filesystem::path getPath(std::string_view key) const;
    std::optional<std::filesystem::path> getOptionalPath(std::string_view key) const;

    // Nested objects share this bag's usage tracking, so their unused keys are reported too.
    Properties getObject(std::string_view key) const;
    std::optional<Properties> getOptionalObject(std::string_view key) const;
    std::vector<Properties> getObjectArray(std::string_view key) const;  // absent: empty

    // The raw value for keys with several accepted shapes (e.g. colour or texture name).
    // Marks the key used; nullptr if absent.
    const Value* getValue(std::string_view key) const;

    // Builds an error located at the key's value (or at the object if the key is absent).
    SceneError error(std::string_view key, const std::string& message) const;
    SceneError error(const std::string& message) const;  // located at the object

    // Every key never read in this object and in the nested objects taken from it, each
    // reported with its location and, where one is close, the key that was probably meant.
    std::vector<Diagnostic> unusedKeys() const;
    void checkAllUsed() const;  // throws SceneError if unusedKeys() is not empty

    // Copy with `key` set, for code that builds parameters (e.g. a mesh loader turning an
    // MTL material into engine material parameters). The new key counts as written at loc().
    Properties with(std::string key, Value value) const;

private:
    struct Usage;
    Properties(std::shared_ptr<Usage> usage, const Value* object, std::string keyPath,
               std::filesystem::path baseDir);
    const Value* lookup(std::string_view key) const;  // marks used

    std::shared_ptr<Usage> usage_;
    const Value* object_ = nullptr;
    std::string keyPath_;
    std::filesystem::path baseDir_;
};

}  // namespace engine

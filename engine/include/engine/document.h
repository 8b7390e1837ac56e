#pragma once

// A parsed JSON document in which every value remembers where it was written, so that
// errors found long after parsing can still point at file:line:column.

#include <engine/api.h>
#include <engine/error.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace engine {

class ENGINE_API Value {
public:
    enum class Kind { Null, Bool, Number, String, Array, Object };

    Value() = default;  // null, location unknown
    static Value makeNull(FileLoc loc = {});
    static Value makeBool(bool b, FileLoc loc = {});
    static Value makeNumber(double x, FileLoc loc = {});
    static Value makeString(std::string s, FileLoc loc = {});
    static Value makeArray(std::vector<Value> items, FileLoc loc = {});
    static Value makeObject(FileLoc loc = {});

    Kind kind() const { return kind_; }
    const FileLoc& loc() const { return loc_; }
    bool isNull() const { return kind_ == Kind::Null; }
    bool isBool() const { return kind_ == Kind::Bool; }
    bool isNumber() const { return kind_ == Kind::Number; }
    bool isString() const { return kind_ == Kind::String; }
    bool isArray() const { return kind_ == Kind::Array; }
    bool isObject() const { return kind_ == Kind::Object; }

    // Accessors assume the kind was checked; they throw engine::Error otherwise.
    bool asBool() const;
    double asNumber() const;
    const std::string& asString() const;
    const std::vector<Value>& items() const;
    // Object members in file order. Duplicate keys are rejected by the parser.
    const std::vector<std::pair<std::string, Value>>& members() const;
    // Location of a member's key (the opening quote), for "unknown key" errors.
    const FileLoc& keyLoc(std::size_t memberIndex) const;

    const Value* find(std::string_view key) const;  // nullptr if absent (objects only)
    void set(std::string key, Value value, FileLoc keyLoc = {});  // objects only; replaces
    void append(Value value);                                    // arrays only

    // "a number", "a string", ... as used in "expected X, got Y" messages.
    static const char* describe(Kind kind);
    const char* describe() const { return describe(kind_); }

private:
    Kind kind_ = Kind::Null;
    FileLoc loc_;
    bool bool_ = false;
    double number_ = 0.0;
    std::string string_;
    std::vector<Value> items_;
    std::vector<std::pair<std::string, Value>> members_;
    std::vector<FileLoc> keyLocs_;
};

// Parses JSON text. Syntax errors and duplicate keys throw SceneError naming
// fileName:line:column. Numbers that overflow to infinity are rejected here.
ENGINE_API Value parseJson(std::string_view text, const std::string& fileName);
// Reads and parses a file; a missing or unreadable file throws SceneError naming it.
ENGINE_API Value parseJsonFile(const std::filesystem::path& path);

}  // namespace engine

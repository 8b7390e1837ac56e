// Typed, usage-tracked access to a JSON object of a scene file.

#include <engine/properties.h>

#include "core/suggest.h"

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdio>
#include <list>
#include <map>
#include <set>
#include <tuple>

namespace engine {

// ---------------------------------------------------------------------------------------
// Range

namespace {
// Numbers in messages: integers without a fraction, others with enough digits to be exact
// for what a user typically writes.
std::string formatNumber(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", x);
    return buffer;
}
}  // namespace

bool Range::contains(double x) const {
    const bool aboveMin = minExclusive ? x > min : x >= min;
    return aboveMin && x <= max;  // false for NaN
}

std::string Range::describe() const {
    const bool hasMin = std::isfinite(min), hasMax = std::isfinite(max);
    if (hasMin && hasMax)
        return std::string("in ") + (minExclusive ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) + "]";
    if (hasMin) return (minExclusive ? "> " : ">= ") + formatNumber(min);
    if (hasMax) return "<= " + formatNumber(max);
    return "any number";
}

// ---------------------------------------------------------------------------------------
// Usage tracking

// Shared by a Properties and every Properties taken from it. It owns the JSON values, so
// pointers into them stay valid for as long as any Properties refers to them.
struct Properties::Usage {
    struct ObjectInfo {
        const Value* parent = nullptr;     // the object it was taken from; nullptr for a root
        const Value* canonical = nullptr;  // copies made by with() share the original's usage
        std::string keyPath;
    };

    std::list<Value> owned;  // the root object and copies made by with(); list: stable addresses
    std::map<const Value*, ObjectInfo> objects;
    std::set<std::pair<const Value*, std::string>, std::less<>> used;
    std::map<const Value*, std::set<std::string>> requested;  // keys asked for, present or not

    const Value* canonical(const Value* object) const {
        auto it = objects.find(object);
        return it == objects.end() ? object : it->second.canonical;
    }
    void registerObject(const Value* object, const Value* parent, const Value* canonicalOf, std::string path) {
        objects.try_emplace(object, ObjectInfo{parent, canonicalOf, std::move(path)});
    }
    bool isDescendant(const Value* object, const Value* ancestor) const {
        for (const Value* p = object; p;) {
            if (p == ancestor) return true;
            auto it = objects.find(p);
            p = it == objects.end() ? nullptr : it->second.parent;
        }
        return false;
    }
};

Properties::Properties(Value object, std::string keyPath, std::filesystem::path baseDir)
    : usage_(std::make_shared<Usage>()), keyPath_(std::move(keyPath)), baseDir_(std::move(baseDir)) {
    if (!object.isObject())
        throw SceneError(Diagnostic{object.loc(), keyPath_, std::string("expected an object, got ") + object.describe()});
    usage_->owned.push_back(std::move(object));
    object_ = &usage_->owned.back();
    usage_->registerObject(object_, nullptr, object_, keyPath_);
}

Properties::Properties(std::shared_ptr<Usage> usage, const Value* object, std::string keyPath,
                       std::filesystem::path baseDir)
    : usage_(std::move(usage)), object_(object), keyPath_(std::move(keyPath)), baseDir_(std::move(baseDir)) {}

std::string Properties::keyPath(std::string_view key) const {
    if (keyPath_.empty()) return std::string(key);
    if (key.empty()) return keyPath_;
    return keyPath_ + "." + std::string(key);
}

const FileLoc& Properties::loc() const { return object_->loc(); }
const Value& Properties::value() const { return *object_; }

bool Properties::has(std::string_view key) const {
    usage_->requested[usage_->canonical(object_)].emplace(key);
    return object_->find(key) != nullptr;
}

const Value* Properties::lookup(std::string_view key) const {
    const Value* canonical = usage_->canonical(object_);
    usage_->requested[canonical].emplace(key);
    const Value* value = object_->find(key);
    if (value) usage_->used.emplace(canonical, std::string(key));
    return value;
}

const Value* Properties::getValue(std::string_view key) const { return lookup(key); }

SceneError Properties::error(std::string_view key, const std::string& message) const {
    const Value* value = key.empty() ? nullptr : object_->find(key);
    return SceneError(Diagnostic{value ? value->loc() : loc(), keyPath(key), message});
}

SceneError Properties::error(const std::string& message) const {
    return SceneError(Diagnostic{loc(), keyPath_, message});
}

// ---------------------------------------------------------------------------------------
// Conversions

namespace {

SceneError errorAt(const Value& value, const std::string& path, const std::string& message) {
    return SceneError(Diagnostic{value.loc(), path, message});
}

std::string got(const Value& value) {
    if (value.isArray()) return "got an array of " + std::to_string(value.items().size());
    return std::string("got ") + value.describe();
}

double readNumber(const Value& value, const std::string& path, const Range& range) {
    if (!value.isNumber()) throw errorAt(value, path, "expected a number, " + got(value));
    const double x = value.asNumber();
    if (!range.contains(x)) throw errorAt(value, path, "must be " + range.describe() + ", got " + formatNumber(x));
    return x;
}

void read(const Value& value, const std::string& path, const Range&, bool& out) {
    if (!value.isBool()) throw errorAt(value, path, "expected true or false, " + got(value));
    out = value.asBool();
}

void read(const Value& value, const std::string& path, const Range& range, double& out) {
    out = readNumber(value, path, range);
}

void read(const Value& value, const std::string& path, const Range& range, float& out) {
    const double x = readNumber(value, path, range);
    if (std::fabs(x) > FLT_MAX) throw errorAt(value, path, "number " + formatNumber(x) + " is too large");
    out = static_cast<float>(x);
}

void read(const Value& value, const std::string& path, const Range& range, int& out) {
    if (!value.isNumber()) throw errorAt(value, path, "expected an integer, " + got(value));
    const double x = value.asNumber();
    if (x != std::floor(x)) throw errorAt(value, path, "expected an integer, got " + formatNumber(x));
    if (x < INT_MIN || x > INT_MAX) throw errorAt(value, path, "integer " + formatNumber(x) + " is out of range");
    if (!range.contains(x)) throw errorAt(value, path, "must be " + range.describe() + ", got " + formatNumber(x));
    out = static_cast<int>(x);
}

void read(const Value& value, const std::string& path, const Range&, std::string& out) {
    if (!value.isString()) throw errorAt(value, path, "expected a string, " + got(value));
    out = value.asString();
}

// A fixed-size array of numbers: glm::vecN and glm::ivecN.
template <class Vec>
void readVector(const Value& value, const std::string& path, const Range& range, Vec& out, const char* what) {
    constexpr int n = Vec::length();
    if (!value.isArray() || value.items().size() != static_cast<std::size_t>(n))
        throw errorAt(value, path, "expected an array of " + std::to_string(n) + " " + what + ", " + got(value));
    for (int i = 0; i < n; ++i) read(value.items()[i], path + "[" + std::to_string(i) + "]", range, out[i]);
}

void read(const Value& value, const std::string& path, const Range& range, glm::vec2& out) {
    readVector(value, path, range, out, "numbers");
}
void read(const Value& value, const std::string& path, const Range& range, glm::vec3& out) {
    readVector(value, path, range, out, "numbers");
}
void read(const Value& value, const std::string& path, const Range& range, glm::vec4& out) {
    readVector(value, path, range, out, "numbers");
}
void read(const Value& value, const std::string& path, const Range& range, glm::ivec2& out) {
    readVector(value, path, range, out, "integers");
}

template <class Element>
void readList(const Value& value, const std::string& path, const Range& range, std::vector<Element>& out,
              const char* what) {
    if (!value.isArray()) throw errorAt(value, path, std::string("expected an array of ") + what + ", " + got(value));
    out.clear();
    out.reserve(value.items().size());
    for (std::size_t i = 0; i < value.items().size(); ++i) {
        Element element{};
        read(value.items()[i], path + "[" + std::to_string(i) + "]", range, element);
        out.push_back(std::move(element));
    }
}

void read(const Value& value, const std::string& path, const Range& range, std::vector<float>& out) {
    readList(value, path, range, out, "numbers");
}
void read(const Value& value, const std::string& path, const Range& range, std::vector<std::string>& out) {
    readList(value, path, range, out, "strings");
}

}  // namespace

template <class T>
T Properties::get(std::string_view key, const T& defaultValue, Range range) const {
    const Value* value = lookup(key);
    if (!value) return defaultValue;
    T out{};
    read(*value, keyPath(key), range, out);
    return out;
}

template <class T>
T Properties::getRequired(std::string_view key, Range range) const {
    const Value* value = lookup(key);
    if (!value) throw error(key, "required key is missing");
    T out{};
    read(*value, keyPath(key), range, out);
    return out;
}

template <class T>
std::optional<T> Properties::getOptional(std::string_view key, Range range) const {
    const Value* value = lookup(key);
    if (!value) return std::nullopt;
    T out{};
    read(*value, keyPath(key), range, out);
    return out;
}

#define ENGINE_INSTANTIATE_PROPERTY_TYPE(T)                                                  \
    template T Properties::get<T>(std::string_view, const T&, Range) const;                 \
    template T Properties::getRequired<T>(std::string_view, Range) const;                   \
    template std::optional<T> Properties::getOptional<T>(std::string_view, Range) const;

ENGINE_INSTANTIATE_PROPERTY_TYPE(bool)
ENGINE_INSTANTIATE_PROPERTY_TYPE(int)
ENGINE_INSTANTIATE_PROPERTY_TYPE(float)
ENGINE_INSTANTIATE_PROPERTY_TYPE(double)
ENGINE_INSTANTIATE_PROPERTY_TYPE(std::string)
ENGINE_INSTANTIATE_PROPERTY_TYPE(glm::vec2)
ENGINE_INSTANTIATE_PROPERTY_TYPE(glm::vec3)
ENGINE_INSTANTIATE_PROPERTY_TYPE(glm::vec4)
ENGINE_INSTANTIATE_PROPERTY_TYPE(glm::ivec2)
ENGINE_INSTANTIATE_PROPERTY_TYPE(std::vector<float>)
ENGINE_INSTANTIATE_PROPERTY_TYPE(std::vector<std::string>)
#undef ENGINE_INSTANTIATE_PROPERTY_TYPE

glm::vec3 Properties::getColor(std::string_view key, glm::vec3 defaultValue) const {
    const Value* value = lookup(key);
    if (!value) return defaultValue;
    const std::string path = keyPath(key);
    auto component = [&](const Value& v, const std::string& where) {
        const double x = v.asNumber();
        if (x < 0) throw errorAt(v, where, "colour components must be >= 0, got " + formatNumber(x));
        if (x > FLT_MAX) throw errorAt(v, where, "number " + formatNumber(x) + " is too large");
        return static_cast<float>(x);
    };
    if (value->isNumber()) return glm::vec3(component(*value, path));
    if (value->isArray() && value->items().size() == 3 &&
        std::all_of(value->items().begin(), value->items().end(), [](const Value& v) { return v.isNumber(); })) {
        glm::vec3 c;
        for (int i = 0; i < 3; ++i) c[i] = component(value->items()[i], path + "[" + std::to_string(i) + "]");
        return c;
    }
    throw errorAt(*value, path, "expected a colour (a number or [r, g, b]), " + got(*value));
}

std::string Properties::getEnum(std::string_view key, std::string_view defaultValue,
                                std::initializer_list<std::string_view> choices) const {
    const Value* value = lookup(key);
    if (!value) return std::string(defaultValue);
    std::vector<std::string> names(choices.begin(), choices.end());
    std::string quoted;
    for (const std::string& name : names) quoted += (quoted.empty() ? "\"" : ", \"") + name + "\"";
    if (!value->isString()) throw errorAt(*value, keyPath(key), "expected one of " + quoted + ", " + got(*value));
    const std::string& text = value->asString();
    if (std::find(names.begin(), names.end(), text) == names.end())
        throw errorAt(*value, keyPath(key),
                      "unknown value \"" + text + "\"; expected one of " + quoted + didYouMean(text, names));
    return text;
}

std::optional<std::filesystem::path> Properties::getOptionalPath(std::string_view key) const {
    const Value* value = lookup(key);
    if (!value) return std::nullopt;
    if (!value->isString() || value->asString().empty())
        throw errorAt(*value, keyPath(key), "expected a file path, " + got(*value));
    const std::filesystem::path written = value->asString();
    const std::filesystem::path resolved = (baseDir_ / written).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(resolved, ec))
        throw errorAt(*value, keyPath(key),
                      "file not found: \"" + written.string() + "\" (looked for " + resolved.string() + ")");
    return resolved;
}

std::filesystem::path Properties::getPath(std::string_view key) const {
    if (auto path = getOptionalPath(key)) return *path;
    throw error(key, "required key is missing");
}

// ---------------------------------------------------------------------------------------
// Nested objects

std::optional<Properties> Properties::getOptionalObject(std::string_view key) const {
    const Value* value = lookup(key);
    if (!value) return std::nullopt;
    const std::string path = keyPath(key);
    if (!value->isObject()) throw errorAt(*value, path, "expected an object, " + got(*value));
    usage_->registerObject(value, object_, value, path);
    return Properties(usage_, value, path, baseDir_);
}

Properties Properties::getObject(std::string_view key) const {
    if (auto object = getOptionalObject(key)) return *object;
    throw error(key, "required key is missing");
}

std::vector<Properties> Properties::getObjectArray(std::string_view key) const {
    const Value* value = lookup(key);
    std::vector<Properties> result;
    if (!value) return result;
    const std::string path = keyPath(key);
    if (!value->isArray()) throw errorAt(*value, path, "expected an array of objects, " + got(*value));
    for (std::size_t i = 0; i < value->items().size(); ++i) {
        const Value& item = value->items()[i];
        const std::string itemPath = path + "[" + std::to_string(i) + "]";
        if (!item.isObject()) throw errorAt(item, itemPath, "expected an object, " + got(item));
        usage_->registerObject(&item, object_, &item, itemPath);
        result.push_back(Properties(usage_, &item, itemPath, baseDir_));
    }
    return result;
}

std::vector<Diagnostic> Properties::unusedKeys() const {
    std::vector<Diagnostic> result;
    auto report = [&](const Value* object, const std::string& path) {
        const Value* canonical = usage_->canonical(object);
        const auto requestedIt = usage_->requested.find(canonical);
        std::vector<std::string> requested;
        if (requestedIt != usage_->requested.end())
            for (const std::string& key : requestedIt->second)
                if (!object->find(key)) requested.push_back(key);  // asked for but not written
        const auto& members = object->members();
        for (std::size_t i = 0; i < members.size(); ++i) {
            const std::string& key = members[i].first;
            if (usage_->used.count(std::make_pair(canonical, key))) continue;
            result.push_back(Diagnostic{object->keyLoc(i), path.empty() ? key : path + "." + key,
                                        "unknown key '" + key + "'" + didYouMean(key, requested)});
        }
    };
    report(object_, keyPath_);
    for (const auto& [object, info] : usage_->objects)
        if (object != object_ && usage_->isDescendant(object, object_)) report(object, info.keyPath);
    std::stable_sort(result.begin(), result.end(), [](const Diagnostic& a, const Diagnostic& b) {
        return std::tie(a.loc.file, a.loc.line, a.loc.column) < std::tie(b.loc.file, b.loc.line, b.loc.column);
    });
    return result;
}

void Properties::checkAllUsed() const {
    std::vector<Diagnostic> unused = unusedKeys();
    if (!unused.empty()) throw SceneError(std::move(unused));
}

// ---------------------------------------------------------------------------------------
// Building parameters

namespace {
// Gives every part of a value built in code (location unknown) the location `loc`.
Value locatedAt(const Value& value, const FileLoc& loc) {
    const FileLoc& own = value.loc().line > 0 ? value.loc() : loc;
    switch (value.kind()) {
        case Value::Kind::Null: return Value::makeNull(own);
        case Value::Kind::Bool: return Value::makeBool(value.asBool(), own);
        case Value::Kind::Number: return Value::makeNumber(value.asNumber(), own);
        case Value::Kind::String: return Value::makeString(value.asString(), own);
        case Value::Kind::Array: {
            std::vector<Value> items;
            for (const Value& item : value.items()) items.push_back(locatedAt(item, loc));
            return Value::makeArray(std::move(items), own);
        }
        case Value::Kind::Object: {
            Value object = Value::makeObject(own);
            for (std::size_t i = 0; i < value.members().size(); ++i) {
                const FileLoc& keyLoc = value.keyLoc(i).line > 0 ? value.keyLoc(i) : loc;
                object.set(value.members()[i].first, locatedAt(value.members()[i].second, loc), keyLoc);
            }
            return object;
        }
    }
    return value;
}
}  // namespace

Properties Properties::with(std::string key, Value value) const {
    Value copy = *object_;
    copy.set(std::move(key), locatedAt(value, loc()), loc());
    usage_->owned.push_back(std::move(copy));
    const Value* added = &usage_->owned.back();
    usage_->registerObject(added, nullptr, usage_->canonical(object_), keyPath_);
    return Properties(usage_, added, keyPath_, baseDir_);
}

}  // namespace engine

// Scene files (format version 1) to a Scene. docs/scene-format.md describes the format; keep
// the two in step.
//
// Loading happens in two passes. The first reads the main file and, recursively, its
// includes, and collects every entry with the file it came from. The second creates the
// objects category by category (textures, materials, geometries, nodes, lights, the
// environment, cameras), so that a reference may point at an entry of any file. Errors are
// collected, not thrown: a failing entry is reported and skipped, and references to it are
// not reported again, so the user sees every independent mistake in one run.

#include <engine/scene_loader.h>

#include <engine/image.h>
#include <engine/texture.h>

#include "core/suggest.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

namespace engine {
namespace {

namespace fs = std::filesystem;

// Embree's limit on time steps per geometry (RTC_MAX_TIME_STEP_COUNT), for render.motion_steps.
constexpr int kMaxMotionSteps = 129;

// Thrown when the DiagnosticSink is full. Deliberately not a std::exception, so that no
// per-entry handler (nor Registry::create's) mistakes it for one more error to collect.
struct TooManyErrors {
    SceneError error;
};

std::string got(const Value& value) {
    if (value.isArray()) return "got an array of " + std::to_string(value.items().size());
    return std::string("got ") + value.describe();
}

// A list of names for an error message: all of them up to a point, then a count.
std::string listNames(std::vector<std::string> names) {
    constexpr std::size_t kShown = 20;
    const std::size_t total = names.size();
    if (total > kShown) {
        names.resize(kShown);
        return joinNames(names) + " and " + std::to_string(total - kShown) + " more";
    }
    return joinNames(names, "none");
}

glm::quat fromEulerDegrees(const glm::vec3& degrees) {
    const glm::vec3 r = glm::radians(degrees);
    // R = Rz * Ry * Rx: x is applied first.
    return glm::angleAxis(r.z, glm::vec3(0, 0, 1)) * glm::angleAxis(r.y, glm::vec3(0, 1, 0)) *
           glm::angleAxis(r.x, glm::vec3(1, 0, 0));
}

// A rotation: [x, y, z] Euler angles in degrees, or {"axis": [x, y, z], "angle": degrees}.
glm::quat readRotation(const Properties& p, std::string_view key) {
    const Value* value = p.getValue(key);
    if (!value) throw p.error(key, "required key is missing");
    if (value->isArray() && value->items().size() == 3) return fromEulerDegrees(p.get<glm::vec3>(key, {}));
    if (value->isObject()) {
        const Properties r = p.getObject(key);
        const glm::vec3 axis = r.getRequired<glm::vec3>("axis");
        const float angle = r.getRequired<float>("angle");
        if (glm::length(axis) == 0.0f) throw r.error("axis", "the rotation axis must not be [0, 0, 0]");
        return glm::angleAxis(glm::radians(angle), glm::normalize(axis));
    }
    throw p.error(key, "expected a rotation: [x, y, z] in degrees or {\"axis\": [x, y, z], \"angle\": degrees}, " +
                           got(*value));
}

// A scale: one number for all axes or [x, y, z]; no component may be zero.
glm::vec3 readScale(const Properties& p, std::string_view key) {
    const Value* value = p.getValue(key);
    if (!value) throw p.error(key, "required key is missing");
    glm::vec3 scale;
    if (value->isNumber()) scale = glm::vec3(p.get<float>(key, 1.0f));
    else if (value->isArray()) scale = p.get<glm::vec3>(key, glm::vec3(1.0f));
    else throw p.error(key, "expected a scale: a number or [x, y, z], " + got(*value));
    if (scale.x == 0.0f || scale.y == 0.0f || scale.z == 0.0f)
        throw p.error(key, "scale must not be zero (a zero scale flattens the node and cannot be inverted)");
    return scale;
}

// Marks `key` and everything under it as read. After a step fails part-way, the keys it did
// not get to must not be reported as unknown on top of the real error.
void touch(const Properties& p, std::string_view key);

void touchAll(const Properties& p) {
    for (const auto& member : p.value().members()) touch(p, member.first);
}

void touch(const Properties& p, std::string_view key) {
    const Value* value = p.getValue(key);
    if (!value) return;
    if (value->isObject()) {
        touchAll(p.getObject(key));
    } else if (value->isArray() && !value->items().empty() &&
               std::all_of(value->items().begin(), value->items().end(), [](const Value& v) { return v.isObject(); })) {
        for (const Properties& item : p.getObjectArray(key)) touchAll(item);
    }
}

// One file of the scene: the main file or an include.
struct SourceFile {
    fs::path path;
    fs::path dir;
    std::optional<Properties> rootProps;  // the root object, tracking which keys were read  // usage tracking of the root's keys
};

// An entry of "textures", "materials" or "geometries".
struct NamedEntry {
    std::string name;
    const SourceFile* file = nullptr;
    const Value* value = nullptr;
    FileLoc keyLoc;
    enum class State { Pending, Creating, Done, Failed } state = State::Pending;
    std::shared_ptr<SceneObject> object;
};

class Loader final : public HostServices {
public:
    Loader(const Registry& registry, Scene& scene, const SceneLoadOptions& options)
        : registry_(registry), scene_(scene), options_(options) {}

    void load(const fs::path& file) {
        scene_.file = file;
        readFile(file, {}, nullptr);
        if (files_.empty()) sink_.throwIfAny();  // the main file is not a JSON object
        collectEntries();
        readRender();
        createAll(textures_, Category::Texture);
        createAll(materials_, Category::Material);
        createAll(geometries_, Category::Geometry);
        createDefaultMaterial();
        readNodes();
        readLights();
        readEnvironment();
        readCameras();
        checkRootKeys();
        sink_.throwIfAny();
    }

    // HostServices
    std::shared_ptr<SceneObject> create(Category category, const std::string& type,
                                        const Properties& properties) override {
        return registry_.create(category, type, properties, *this);
    }

    std::shared_ptr<Texture> getTexture(const Properties& properties, std::string_view key,
                                        glm::vec3 defaultValue) override {
        const Value* value = properties.getValue(key);
        if (!value) return std::make_shared<ConstantTexture>(defaultValue);
        if (value->isNumber() || value->isArray())
            return std::make_shared<ConstantTexture>(properties.getColor(key, defaultValue));
        if (value->isString()) {
            auto it = textures_.find(value->asString());
            if (it == textures_.end())
                throw properties.error(key, "unknown texture \"" + value->asString() + "\"; the scene's textures are: " +
                                                listNames(names(textures_)) + didYouMean(value->asString(), names(textures_)));
            NamedEntry& entry = it->second;
            if (entry.state == NamedEntry::State::Creating)
                throw properties.error(key, "texture \"" + entry.name + "\" refers to itself (through " +
                                                properties.keyPath() + ")");
            createEntry(entry, Category::Texture);
            // A texture that failed was reported on its own; a stand-in lets the material
            // using it be checked for its own mistakes.
            if (entry.state == NamedEntry::State::Failed) return std::make_shared<ConstantTexture>(defaultValue);
            return std::static_pointer_cast<Texture>(entry.object);
        }
        if (value->isObject()) {
            return checked<Texture>(registry_.create(Category::Texture, properties.getObject(key), *this),
                                    Category::Texture, properties.keyPath(key), value->loc());
        }
        throw properties.error(key, "expected a colour (a number or [r, g, b]), a texture name or a texture object, " +
                                        got(*value));
    }

    std::shared_ptr<const Material> getMaterial(const Properties& properties, std::string_view key) override {
        const Value* value = properties.getValue(key);
        if (!value) return nullptr;
        const std::string keyPath = properties.keyPath(key);
        if (!value->isString() && !value->isObject())
            throw properties.error(key, "expected a material name or a material object, " + got(*value));
        return resolveMaterial(*value, keyPath, properties.baseDir());
    }

    void warn(const Diagnostic& warning) override { scene_.importWarnings.push_back(warning); }
    bool strictImport() const override { return options_.strictImport; }

private:
    // ---- error collection ------------------------------------------------------------

    void report(const SceneError& error) {
        try {
            sink_.add(error);
        } catch (const SceneError& full) {
            throw TooManyErrors{full};
        }
    }
    void report(Diagnostic diagnostic) { report(SceneError(std::move(diagnostic))); }

    // Runs one step; its error is collected and the caller carries on with the next step.
    template <class F>
    bool attempt(const FileLoc& loc, const std::string& keyPath, F&& step) {
        try {
            step();
            return true;
        } catch (const SceneError& e) {
            report(e);
        } catch (const Error& e) {
            report(Diagnostic{loc, keyPath, e.what()});
        }
        return false;
    }

    // attempt() for the step that reads `key` of `p`; on failure the rest of the key's value
    // counts as read.
    template <class F>
    bool attemptKey(const Properties& p, std::string_view key, F&& step) {
        if (attempt(p.loc(), p.keyPath(key), std::forward<F>(step))) return true;
        touch(p, key);
        return false;
    }

    template <class T>
    std::shared_ptr<T> checked(std::shared_ptr<SceneObject> object, Category category, const std::string& keyPath,
                               const FileLoc& loc) {
        auto typed = std::dynamic_pointer_cast<T>(object);
        if (!typed)
            throw SceneError(Diagnostic{loc, keyPath, std::string("the factory made something that is not a ") +
                                                          categoryName(category)});
        return typed;
    }

    // ---- files and includes ----------------------------------------------------------

    void readFile(const fs::path& path, std::vector<fs::path> stack, const Diagnostic* includedFrom) {
        std::error_code ec;
        fs::path canonical = fs::weakly_canonical(path, ec);
        if (ec) canonical = path.lexically_normal();
        if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
            std::string cycle;
            for (const fs::path& p : stack) cycle += p.filename().string() + " -> ";
            report(Diagnostic{includedFrom->loc, includedFrom->keyPath,
                              "include cycle: " + cycle + canonical.filename().string()});
            return;
        }
        // A file included twice without a cycle (two files sharing a library) is read once.
        if (!loaded_.insert(canonical).second) return;
        stack.push_back(canonical);

        SourceFile file;
        file.path = path;
        file.dir = path.parent_path();
        Value document;
        try {
            document = parseJsonFile(path);
        } catch (const SceneError& e) {
            if (!includedFrom) throw;  // nothing to show without the main file
            report(e);
            return;
        }
        if (!document.isObject()) {
            report(Diagnostic{document.loc(), {}, "a scene file must be a JSON object, " + got(document)});
            return;
        }
        file.rootProps.emplace(std::move(document), "", file.dir);
        files_.push_back(std::make_unique<SourceFile>(std::move(file)));
        SourceFile& stored = *files_.back();
        const bool isMain = includedFrom == nullptr;
        if (!readVersion(stored, isMain) && isMain) {
            // Another version's keys may mean other things: stop before misreading them.
            sink_.throwIfAny();
        }

        const Properties& root = *stored.rootProps;
        const Value* includes = root.getValue("include");
        if (!includes) return;
        if (!includes->isArray()) {
            report(Diagnostic{includes->loc(), "include", "expected an array of file names, " + got(*includes)});
            return;
        }
        for (std::size_t i = 0; i < includes->items().size(); ++i) {
            const Value& item = includes->items()[i];
            const std::string keyPath = "include[" + std::to_string(i) + "]";
            if (!item.isString() || item.asString().empty()) {
                report(Diagnostic{item.loc(), keyPath, "expected a file name, " + got(item)});
                continue;
            }
            const fs::path resolved = (stored.dir / item.asString()).lexically_normal();
            if (!fs::is_regular_file(resolved, ec)) {
                report(Diagnostic{item.loc(), keyPath, "included file \"" + item.asString() + "\" not found (looked for " +
                                                           resolved.string() + ")"});
                continue;
            }
            const Diagnostic here{item.loc(), keyPath, {}};
            readFile(resolved, stack, &here);
        }
    }

    // Returns false if the version is missing or not the one this engine reads.
    bool readVersion(SourceFile& file, bool isMain) {
        const Properties& root = *file.rootProps;
        if (!root.has("version")) {
            if (!isMain) return true;  // includes inherit the main file's version
            report(Diagnostic{root.loc(), "version", "required key 'version' is missing; this engine reads version " +
                                                         std::to_string(kSceneFormatVersion) + " (add \"version\": " +
                                                         std::to_string(kSceneFormatVersion) + ")"});
            return false;
        }
        return attempt(root.loc(), "version", [&] {
            const int version = root.getRequired<int>("version");
            if (version != kSceneFormatVersion)
                throw root.error("version", "unsupported scene format version " + std::to_string(version) +
                                                "; this engine reads version " + std::to_string(kSceneFormatVersion));
        });
    }

    // ---- collecting entries ----------------------------------------------------------

    void collectEntries() {
        for (std::size_t f = 0; f < files_.size(); ++f) {
            const SourceFile& file = *files_[f];
            const Properties& root = *file.rootProps;
            collectNamed(file, "textures", textures_);
            collectNamed(file, "materials", materials_);
            collectNamed(file, "geometries", geometries_);
            for (const char* key : {"nodes", "lights", "cameras"}) collectArray(file, key);
            if (f > 0) {
                // Settings and the environment belong to the scene as a whole.
                for (const char* key : {"render", "environment"}) {
                    if (const Value* v = root.getValue(key))
                        report(Diagnostic{v->loc(), key, std::string("'") + key + "' is only allowed in the main scene file (" +
                                                             files_[0]->path.string() + ")"});
                }
            }
        }
    }

    void collectNamed(const SourceFile& file, const char* section, std::map<std::string, NamedEntry>& entries) {
        const Value* object = file.rootProps->getValue(section);
        if (!object) return;
        if (!object->isObject()) {
            report(Diagnostic{object->loc(), section,
                              std::string("expected an object mapping names to definitions, ") + got(*object)});
            return;
        }
        for (std::size_t i = 0; i < object->members().size(); ++i) {
            const auto& [name, value] = object->members()[i];
            const FileLoc& keyLoc = object->keyLoc(i);
            auto [it, added] = entries.try_emplace(name);
            if (!added) {
                report(Diagnostic{keyLoc, std::string(section) + "." + name,
                                  "duplicate name \"" + name + "\"; first defined at " + it->second.keyLoc.toString()});
                continue;
            }
            it->second = NamedEntry{name, &file, &value, keyLoc, NamedEntry::State::Pending, nullptr};
        }
    }

    struct ArrayEntry {
        const SourceFile* file;
        const Value* value;
        std::string keyPath;
    };

    void collectArray(const SourceFile& file, const char* section) {
        const Value* array = file.rootProps->getValue(section);
        if (!array) return;
        if (!array->isArray()) {
            report(Diagnostic{array->loc(), section, std::string("expected an array of objects, ") + got(*array)});
            return;
        }
        std::vector<ArrayEntry>& out = arrays_[section];
        for (std::size_t i = 0; i < array->items().size(); ++i)
            out.push_back({&file, &array->items()[i], std::string(section) + "[" + std::to_string(i) + "]"});
    }

    static std::vector<std::string> names(const std::map<std::string, NamedEntry>& entries) {
        std::vector<std::string> result;
        for (const auto& [name, entry] : entries) result.push_back(name);
        return result;
    }

    // ---- render settings -------------------------------------------------------------

    void readRender() {
        const SourceFile& main = *files_[0];
        const Value* value = main.rootProps->getValue("render");
        if (!value) return;
        if (!attempt(value->loc(), "render", [&] { render_.emplace(*value, "render", main.dir); })) return;
        const Properties& p = *render_;
        RenderSettings& s = scene_.settings;
        const FileLoc& loc = p.loc();
        const Range side{1, kMaxImageSide};
        attempt(loc, "render.width", [&] { s.width = p.get<int>("width", s.width, side); });
        attempt(loc, "render.height", [&] { s.height = p.get<int>("height", s.height, side); });
        attempt(loc, "render.spp", [&] { s.samplesPerPixel = p.get<int>("spp", s.samplesPerPixel, Range{1, 65536}); });
        attempt(loc, "render.integrator", [&] {
            s.integrator = readObjectChoice(p, "integrator", Category::Integrator, s.integrator, maxDepthAlias(p));
        });
        attempt(loc, "render.filter", [&] {
            s.filter = p.getEnum("filter", "gaussian", {"gaussian", "box"}) == "box" ? PixelFilter::Box : PixelFilter::Gaussian;
        });
        // A box of half-width 0.5 is the pixel itself; a Gaussian needs a wider support.
        const float defaultRadius = s.filter == PixelFilter::Box ? 0.5f : 1.5f;
        attempt(loc, "render.filter_radius",
                [&] { s.filterRadius = p.get<float>("filter_radius", defaultRadius, Range{0.0, 4.0, true}); });
        attempt(loc, "render.accelerator", [&] {
            s.accelerator = readObjectChoice(p, "accelerator", Category::Accelerator, s.accelerator, std::nullopt);
        });
        attempt(loc, "render.camera", [&] { s.camera = p.get<std::string>("camera", ""); });
        attempt(loc, "render.fps", [&] { s.framesPerSecond = p.get<double>("fps", s.framesPerSecond, Range::positive()); });
        attempt(loc, "render.frames", [&] {
            const glm::ivec2 frames = p.get<glm::ivec2>("frames", glm::ivec2(s.frameStart, s.frameEnd));
            if (frames.y < frames.x)
                throw p.error("frames", "the last frame (" + std::to_string(frames.y) + ") is before the first (" +
                                            std::to_string(frames.x) + ")");
            s.frameStart = frames.x;
            s.frameEnd = frames.y;
        });
        attempt(loc, "render.shutter", [&] {
            const glm::vec2 shutter = p.get<glm::vec2>("shutter", glm::vec2(0.0f));
            if (shutter.y < shutter.x) {
                char message[96];
                std::snprintf(message, sizeof message, "the shutter closes (frame %g) before it opens (frame %g)",
                              double(shutter.y), double(shutter.x));
                throw p.error("shutter", message);
            }
            s.shutter = {shutter.x, shutter.y};
        });
        attempt(loc, "render.motion_steps",
                [&] { s.motionSteps = p.get<int>("motion_steps", s.motionSteps, Range{2, kMaxMotionSteps}); });
        if (std::int64_t(s.width) * s.height > kMaxImagePixels) {
            report(p.error(p.has("width") ? "width" : "height",
                           std::to_string(s.width) + " x " + std::to_string(s.height) + " is more than the limit of " +
                               std::to_string(kMaxImagePixels) + " pixels in all"));
        }
        for (Diagnostic& d : p.unusedKeys()) report(std::move(d));
    }

    // A member of the render block with the location of its key, for keys moved elsewhere.
    struct Member {
        const Value* value;
        FileLoc keyLoc;
    };

    // render.max_depth: where the integrator's max_depth was before integrators took keys.
    static std::optional<Member> maxDepthAlias(const Properties& render) {
        const auto& members = render.value().members();
        for (std::size_t i = 0; i < members.size(); ++i)
            if (members[i].first == "max_depth") return Member{render.getValue("max_depth"), render.value().keyLoc(i)};
        return std::nullopt;
    }

    // render.integrator or render.accelerator: a type name or {"type": ..., keys...}. The alias
    // (render.max_depth) becomes one of the object's keys, reported there if the type has no
    // such key. The object is created once here, so that an unknown type or key is reported
    // with the scene's other errors; the renderer creates its own from the same parameters.
    RenderObjectChoice readObjectChoice(const Properties& render, const char* key, Category category,
                                        RenderObjectChoice choice, const std::optional<Member>& alias) {
        const Value* value = render.getValue(key);
        if (!value && !alias) return choice;  // the default, taking its default parameters
        Value object = Value::makeObject(value ? value->loc() : render.loc());
        if (value && value->isObject()) {
            object = *value;
        } else if (value && value->isString()) {
            choice.type = value->asString();
        } else if (value) {
            throw render.error(key, "expected a type name or an object {\"type\": ...}, " + got(*value));
        }
        if (alias) {
            if (object.find("max_depth"))
                throw render.error("max_depth", std::string("max_depth is given in render.") + key +
                                                    " too; keep that one (render.max_depth is its old alias)");
            object.set("max_depth", *alias->value, alias->keyLoc);
        }
        Properties parameters(std::move(object), render.keyPath(key), render.baseDir());
        if (value && value->isObject()) choice.type = parameters.getRequired<std::string>("type");
        registry_.create(category, choice.type, parameters, *this);
        choice.parameters = parameters;
        return choice;
    }

    // ---- textures, materials, geometries ---------------------------------------------

    void createAll(std::map<std::string, NamedEntry>& entries, Category category) {
        for (auto& [name, entry] : entries) createEntry(entry, category);
    }

    void createEntry(NamedEntry& entry, Category category) {
        if (entry.state != NamedEntry::State::Pending) return;
        entry.state = NamedEntry::State::Creating;
        const std::string keyPath = sectionOf(category) + "." + entry.name;
        const bool ok = attempt(entry.value->loc(), keyPath, [&] {
            Properties props(*entry.value, keyPath, entry.file->dir);
            std::shared_ptr<SceneObject> object = registry_.create(category, props, *this);
            switch (category) {
                case Category::Texture: entry.object = checked<Texture>(object, category, keyPath, props.loc()); break;
                case Category::Material: entry.object = checked<Material>(object, category, keyPath, props.loc()); break;
                default: entry.object = checked<Geometry>(object, category, keyPath, props.loc()); break;
            }
        });
        entry.state = ok ? NamedEntry::State::Done : NamedEntry::State::Failed;
        if (ok && category == Category::Geometry) {
            geometryIndex_[entry.name] = static_cast<int>(scene_.geometries.size());
            scene_.geometries.push_back(std::static_pointer_cast<Geometry>(entry.object));
            scene_.geometryNames.push_back(entry.name);
        }
    }

    static std::string sectionOf(Category category) {
        switch (category) {
            case Category::Texture: return "textures";
            case Category::Material: return "materials";
            default: return "geometries";
        }
    }

    void createDefaultMaterial() {
        if (!registry_.find(Category::Material, "diffuse")) return;  // Scene::evaluate reports it if needed
        Value object = Value::makeObject(FileLoc{"<default material>", 0, 0});
        object.set("type", Value::makeString("diffuse"));
        object.set("albedo", Value::makeNumber(0.5));
        attempt(object.loc(), "", [&] {
            Properties props(object, "", {});
            scene_.defaultMaterial = checked<Material>(registry_.create(Category::Material, props, *this),
                                                       Category::Material, "", props.loc());
        });
    }

    // ---- nodes -----------------------------------------------------------------------

    void readNodes() {
        for (const ArrayEntry& entry : arrays_["nodes"]) readNode(entry.file->dir, *entry.value, entry.keyPath, -1);
    }

    void readNode(const fs::path& dir, const Value& value, const std::string& keyPath, int parent) {
        std::optional<Properties> props;
        if (!attempt(value.loc(), keyPath, [&] { props.emplace(value, keyPath, dir); })) return;
        const Properties& p = *props;

        const int index = static_cast<int>(scene_.nodes.size());
        scene_.nodes.emplace_back();
        SceneNode node;
        node.parent = parent;
        node.name = keyPath;  // stands in if "name" is missing or wrong
        attemptKey(p, "name", [&] {
            const std::string name = p.getRequired<std::string>("name");
            if (name.empty()) throw p.error("name", "a node name must not be empty");
            node.name = name;
            const FileLoc nameLoc = p.getValue("name")->loc();
            auto [it, added] = nodeNames_.try_emplace(name, nameLoc);
            if (!added)
                throw p.error("name", "duplicate node name \"" + name + "\"; first used at " + it->second.toString());
        });
        attemptKey(p, "geometry", [&] { node.geometry = readNodeGeometry(p); });
        attemptKey(p, "material", [&] { node.materials = readNodeMaterials(p); });
        attemptKey(p, "translate", [&] { node.transform.translation = p.get<glm::vec3>("translate", glm::vec3(0.0f)); });
        attemptKey(p, "rotate", [&] {
            if (p.has("rotate")) node.transform.rotation = readRotation(p, "rotate");
        });
        attemptKey(p, "scale", [&] {
            if (p.has("scale")) node.transform.scale = readScale(p, "scale");
        });
        attemptKey(p, "visible", [&] { node.visible = p.get<bool>("visible", true); });
        attemptKey(p, "animation", [&] {
            if (auto animation = p.getOptionalObject("animation")) node.animation = readAnimation(*animation);
        });
        const Value* children = nullptr;
        attemptKey(p, "children", [&] {
            children = p.getValue("children");
            if (children && !children->isArray())
                throw p.error("children", "expected an array of node objects, " + got(*children));
        });
        for (Diagnostic& d : p.unusedKeys()) report(std::move(d));

        scene_.nodes[static_cast<std::size_t>(index)] = std::move(node);
        if (parent >= 0) scene_.nodes[static_cast<std::size_t>(parent)].children.push_back(index);
        else scene_.roots.push_back(index);

        if (children && children->isArray()) {
            for (std::size_t i = 0; i < children->items().size(); ++i)
                readNode(dir, children->items()[i], p.keyPath("children") + "[" + std::to_string(i) + "]", index);
        }
    }

    int readNodeGeometry(const Properties& p) {
        const Value* value = p.getValue("geometry");
        if (!value) return -1;
        if (value->isString()) {
            const std::string& name = value->asString();
            auto entry = geometries_.find(name);
            if (entry == geometries_.end())
                throw p.error("geometry", "unknown geometry \"" + name + "\"; the scene's geometries are: " +
                                              listNames(names(geometries_)) + didYouMean(name, names(geometries_)));
            auto index = geometryIndex_.find(name);
            return index == geometryIndex_.end() ? -1 : index->second;  // failed: reported already
        }
        if (value->isObject()) {
            const std::string keyPath = p.keyPath("geometry");
            Properties inline_(*value, keyPath, p.baseDir());
            auto geometry = checked<Geometry>(registry_.create(Category::Geometry, inline_, *this), Category::Geometry,
                                              keyPath, value->loc());
            scene_.geometries.push_back(std::move(geometry));
            scene_.geometryNames.push_back(keyPath);
            return static_cast<int>(scene_.geometries.size()) - 1;
        }
        throw p.error("geometry", "expected a geometry name or a geometry object, " + got(*value));
    }

    std::vector<std::shared_ptr<const Material>> readNodeMaterials(const Properties& p) {
        const Value* value = p.getValue("material");
        std::vector<std::shared_ptr<const Material>> result;
        if (!value) return result;
        const std::string keyPath = p.keyPath("material");
        if (!value->isArray()) {
            result.push_back(resolveMaterial(*value, keyPath, p.baseDir()));
            return result;
        }
        if (value->items().empty()) throw p.error("material", "expected at least one material (one per slot)");
        bool failed = false;
        for (std::size_t i = 0; i < value->items().size(); ++i) {
            failed |= !attempt(value->items()[i].loc(), keyPath, [&] {
                result.push_back(resolveMaterial(value->items()[i], keyPath + "[" + std::to_string(i) + "]", p.baseDir()));
            });
        }
        if (failed) result.clear();
        return result;
    }

    // A material by name or inline. nullptr when the named material failed (reported already).
    std::shared_ptr<const Material> resolveMaterial(const Value& value, const std::string& keyPath, const fs::path& dir) {
        if (value.isString()) {
            const std::string& name = value.asString();
            auto entry = materials_.find(name);
            if (entry == materials_.end())
                throw SceneError(Diagnostic{value.loc(), keyPath,
                                            "unknown material \"" + name + "\"; the scene's materials are: " +
                                                listNames(names(materials_)) + didYouMean(name, names(materials_))});
            return std::static_pointer_cast<const Material>(entry->second.object);
        }
        if (value.isObject()) {
            Properties inline_(value, keyPath, dir);
            return checked<Material>(registry_.create(Category::Material, inline_, *this), Category::Material, keyPath,
                                     value.loc());
        }
        throw SceneError(Diagnostic{value.loc(), keyPath,
                                    "expected a material name, a material object or an array of those, " + got(value)});
    }

    // Each track and each key is a step of its own, so that every bad key is reported.
    TransformAnimation readAnimation(const Properties& p) {
        TransformAnimation animation;
        attemptKey(p, "translation", [&] {
            if (auto track = p.getOptionalObject("translation"))
                readTrack(*track, animation.translation,
                          [](const Properties& key) { return key.getRequired<glm::vec3>("value"); });
        });
        attemptKey(p, "rotation", [&] {
            if (auto track = p.getOptionalObject("rotation"))
                readTrack(*track, animation.rotation, [](const Properties& key) { return readRotation(key, "value"); });
        });
        attemptKey(p, "scale", [&] {
            if (auto track = p.getOptionalObject("scale"))
                readTrack(*track, animation.scale, [](const Properties& key) { return readScale(key, "value"); });
        });
        return animation;
    }

    template <class T, class ReadValue>
    void readTrack(const Properties& p, Track<T>& track, ReadValue readValue) {
        attemptKey(p, "interpolation", [&] {
            const std::string mode = p.getEnum("interpolation", "linear", {"step", "linear", "smooth"});
            track.interpolation = mode == "step"     ? Interpolation::Step
                                  : mode == "smooth" ? Interpolation::Smooth
                                                     : Interpolation::Linear;
        });
        if (!p.has("keys")) throw p.error("keys", "required key is missing (an array of {\"time\": s, \"value\": ...})");
        const std::vector<Properties> keys = p.getObjectArray("keys");
        if (keys.empty()) throw p.error("keys", "an animation track needs at least one key");
        for (const Properties& key : keys) {
            Keyframe<T> frame;
            bool ok = attemptKey(key, "time", [&] {
                frame.time = key.getRequired<double>("time");
                if (!track.keys.empty() && frame.time <= track.keys.back().time) {
                    throw key.error("time", "key times must be strictly increasing: " + formatSeconds(frame.time) +
                                                " does not come after " + formatSeconds(track.keys.back().time));
                }
            });
            ok &= attemptKey(key, "value", [&] { frame.value = readValue(key); });
            if (ok) track.keys.push_back(frame);
        }
    }

    static std::string formatSeconds(double seconds) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%g s", seconds);
        return buffer;
    }

    // ---- lights, environment, cameras ------------------------------------------------

    void readLights() {
        for (const ArrayEntry& entry : arrays_["lights"]) {
            attempt(entry.value->loc(), entry.keyPath, [&] {
                Properties props(*entry.value, entry.keyPath, entry.file->dir);
                scene_.lights.push_back(
                    checked<Light>(registry_.create(Category::Light, props, *this), Category::Light, entry.keyPath, props.loc()));
            });
        }
    }

    void readEnvironment() {
        const SourceFile& main = *files_[0];
        const Value* value = main.rootProps->getValue("environment");
        if (!value) return;
        attempt(value->loc(), "environment", [&] {
            Properties props(*value, "environment", main.dir);
            scene_.environment = checked<Environment>(registry_.create(Category::Environment, props, *this),
                                                      Category::Environment, "environment", props.loc());
        });
    }

    void readCameras() {
        std::map<std::string, FileLoc> cameraNames;
        for (const ArrayEntry& entry : arrays_["cameras"]) {
            std::optional<Properties> props;
            if (!attempt(entry.value->loc(), entry.keyPath, [&] { props.emplace(*entry.value, entry.keyPath, entry.file->dir); }))
                continue;
            const Properties& p = *props;
            SceneCamera camera;
            // Name and node are the scene's; every other key is the camera type's.
            bool ok = attemptKey(p, "name", [&] {
                camera.name = p.getRequired<std::string>("name");
                auto [it, added] = cameraNames.try_emplace(camera.name, p.getValue("name")->loc());
                if (!added)
                    throw p.error("name", "duplicate camera name \"" + camera.name + "\"; first used at " + it->second.toString());
            });
            ok &= attemptKey(p, "node", [&] {
                auto node = p.getOptional<std::string>("node");
                if (!node) return;
                camera.node = scene_.findNode(*node);
                if (camera.node < 0) {
                    std::vector<std::string> known;
                    for (const auto& [name, loc] : nodeNames_) known.push_back(name);
                    throw p.error("node", "unknown node \"" + *node + "\"; the scene's nodes are: " + listNames(known) +
                                              didYouMean(*node, known));
                }
            });
            ok &= attempt(p.loc(), entry.keyPath, [&] {
                camera.camera = checked<Camera>(registry_.create(Category::Camera, p, *this), Category::Camera,
                                                entry.keyPath, p.loc());
            });
            if (ok) scene_.cameras.push_back(std::move(camera));
        }
        if (render_ && !scene_.settings.camera.empty() && !cameraNames.count(scene_.settings.camera)) {
            std::vector<std::string> known;
            for (const auto& [name, loc] : cameraNames) known.push_back(name);
            report(render_->error("camera", "unknown camera \"" + scene_.settings.camera + "\"; the scene's cameras are: " +
                                                listNames(known) + didYouMean(scene_.settings.camera, known)));
        }
    }

    // ---- unknown root keys -----------------------------------------------------------

    void checkRootKeys() {
        for (const auto& file : files_) {
            const Properties& root = *file->rootProps;
            // Ask for every key a root may have, so that a misspelt one gets a suggestion.
            for (const char* key : {"version", "include", "render", "textures", "materials", "geometries", "cameras",
                                    "lights", "environment", "nodes"})
                root.has(key);
            for (Diagnostic& d : root.unusedKeys()) report(std::move(d));
        }
    }

    const Registry& registry_;
    Scene& scene_;
    SceneLoadOptions options_;
    DiagnosticSink sink_;
    std::vector<std::unique_ptr<SourceFile>> files_;  // [0] is the main file
    std::set<fs::path> loaded_;
    std::map<std::string, NamedEntry> textures_, materials_, geometries_;
    std::map<std::string, int> geometryIndex_;
    std::map<std::string, std::vector<ArrayEntry>> arrays_;
    std::map<std::string, FileLoc> nodeNames_;
    std::optional<Properties> render_;
};

}  // namespace

std::unique_ptr<Scene> loadScene(const std::filesystem::path& file, const Registry& registry,
                                 const SceneLoadOptions& options) {
    auto scene = std::make_unique<Scene>();
    Loader loader(registry, *scene, options);
    try {
        loader.load(file);
    } catch (const TooManyErrors& full) {
        throw full.error;
    }
    return scene;
}

}  // namespace engine

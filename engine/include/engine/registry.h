#pragma once

// Factories by (category, type name). Built-in types and plugin types live in one registry,
// so a scene file names a type and never a library, and an unknown type lists what exists.

#include <engine/api.h>
#include <engine/error.h>
#include <engine/properties.h>

#include <glm/glm.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace engine {

enum class Category { Geometry, Material, Texture, Light, Environment, Camera, Integrator, Accelerator };
ENGINE_API const char* categoryName(Category category);  // "geometry", "material", ...

// Base of everything a factory creates.
class ENGINE_API SceneObject {
public:
    virtual ~SceneObject();
};

class Texture;
class Material;

// What the host offers to factories while a scene is being built.
class ENGINE_API HostServices {
public:
    virtual ~HostServices();

    // Creates an object of any registered type, e.g. a mesh loader creating the materials an
    // MTL file describes. The new object's unused keys are checked like any other.
    virtual std::shared_ptr<SceneObject> create(Category category, const std::string& type,
                                                const Properties& properties) = 0;

    // A colour parameter that may also be a texture: a number or [r, g, b] (a constant), a
    // string naming an entry of the scene's "textures", or an inline {"type": ...} object.
    virtual std::shared_ptr<Texture> getTexture(const Properties& properties, std::string_view key,
                                                glm::vec3 defaultValue) = 0;

    // A material parameter (e.g. per part of a composite geometry): a string naming an entry
    // of the scene's "materials" or an inline {"type": ...} object. nullptr if the key is
    // absent or names a material that failed (and was reported). The default creates inline
    // objects and refuses names; the scene loader resolves names too.
    virtual std::shared_ptr<const Material> getMaterial(const Properties& properties, std::string_view key);

    // Import warnings: a recoverable problem of a file another tool wrote (an OBJ's unknown
    // material, a PLY header line no standard defines) that the plugin works around with a
    // documented fallback. `warning.loc` is in the imported file (line 0 if unknown) and
    // `warning.keyPath` the scene key that named it. A plugin reports each distinct problem
    // once per file. The scene loader collects them (Scene::importWarnings); this default
    // prints "warning: <diagnostic>" to stderr.
    virtual void warn(const Diagnostic& warning);
    // True when every import warning must be the error instead (the applications'
    // --strict-import). A geometry's own "strict" key takes precedence.
    virtual bool strictImport() const { return false; }

    template <class T>
    std::shared_ptr<T> create(const std::string& type, const Properties& properties) {
        return std::static_pointer_cast<T>(create(T::kCategory, type, properties));
    }
};

using Factory = std::function<std::shared_ptr<SceneObject>(const Properties&, HostServices&)>;

struct TypeInfo {
    Category category;
    std::string type;
    std::string description;
    std::string library;  // plugin file, or "<builtin>"
    Factory factory;
};

class ENGINE_API Registry {
public:
    // Throws engine::Error if (category, type) is taken, naming both libraries.
    void add(TypeInfo info);
    const TypeInfo* find(Category category, std::string_view type) const;
    std::vector<const TypeInfo*> types(Category category) const;  // sorted by name
    std::vector<const TypeInfo*> all() const;                      // sorted by category, name

    // Reads "type" from properties, creates the object and checks that every key was used.
    // An unknown type throws SceneError listing the types of the category; exceptions from
    // the factory are rethrown with the location and type as context.
    std::shared_ptr<SceneObject> create(Category category, const Properties& properties,
                                        HostServices& services) const;
    std::shared_ptr<SceneObject> create(Category category, const std::string& type,
                                        const Properties& properties, HostServices& services) const;

private:
    std::map<std::pair<Category, std::string>, TypeInfo, std::less<>> types_;
};

// The plugin-facing side of registration. Registrations are staged and committed by the host
// only if the whole plugin registered cleanly.
class ENGINE_API Registrar {
public:
    explicit Registrar(std::string library) : library_(std::move(library)) {}

    // T must have `static constexpr Category kCategory`. The factory returns shared_ptr<T>.
    template <class T, class F>
    void add(std::string type, std::string description, F factory) {
        addFactory(T::kCategory, std::move(type), std::move(description),
                   [factory = std::move(factory)](const Properties& p, HostServices& s)
                       -> std::shared_ptr<SceneObject> { return factory(p, s); });
    }
    void addFactory(Category category, std::string type, std::string description, Factory factory);

    // Declares an interface the plugin's objects call or implement beyond the categories they
    // are registered in (a material evaluating the textures it is given, a shape providing a
    // backend extension): the host then refuses the plugin if it serves that interface at
    // another version than the plugin was built against. T has `kCategory`, or a backend
    // extension's `static constexpr const char* kInterface` (its entry in
    // ENGINE_PLUGIN_INTERFACE_VERSIONS).
    template <class T>
    void uses() {
        if constexpr (requires { T::kInterface; })
            usesInterface(T::kInterface);
        else
            usesInterface(categoryName(T::kCategory));
    }
    void usesInterface(std::string name) { used_.push_back(std::move(name)); }

    const std::vector<TypeInfo>& staged() const { return staged_; }
    std::vector<TypeInfo> takeStaged() { return std::move(staged_); }
    // The interfaces the staged registrations need: their categories and those declared by uses().
    std::vector<std::string> neededInterfaces() const;

private:
    std::string library_;
    std::vector<TypeInfo> staged_;
    std::vector<std::string> used_;
};

// Host services without a scene around them: creates through a registry, and takes colour
// parameters as constants or inline texture objects (there are no named textures). For
// objects made outside a scene file: integrators, accelerators, programmatic scenes.
class ENGINE_API BasicHostServices : public HostServices {
public:
    explicit BasicHostServices(const Registry& registry) : registry_(registry) {}
    using HostServices::create;
    std::shared_ptr<SceneObject> create(Category category, const std::string& type,
                                        const Properties& properties) override;
    std::shared_ptr<Texture> getTexture(const Properties& properties, std::string_view key,
                                        glm::vec3 defaultValue) override;

private:
    const Registry& registry_;
};

// Registers the types the engine core itself provides (materials, textures, lights, cameras,
// integrators, the Embree accelerator) under library "<builtin>".
ENGINE_API void registerBuiltinTypes(Registry& registry);

}  // namespace engine

#include <engine/material.h>
#include <engine/registry.h>
#include <engine/texture.h>

#include "suggest.h"

#include <algorithm>
#include <iostream>
#include <set>

namespace engine {

SceneObject::~SceneObject() = default;
HostServices::~HostServices() = default;

std::shared_ptr<const Material> HostServices::getMaterial(const Properties& properties, std::string_view key) {
    const Value* value = properties.has(key) ? properties.getValue(key) : nullptr;
    if (!value) return nullptr;
    if (value->isString())
        throw properties.error(key, "named materials exist only in scene files; give a material object");
    if (!value->isObject()) throw properties.error(key, "expected a material name or a material object");
    auto material = std::dynamic_pointer_cast<const Material>(
        create(Category::Material, properties.getObject(key).getRequired<std::string>("type"), properties.getObject(key)));
    if (!material) throw properties.error(key, "the factory made something that is not a material");
    return material;
}

void HostServices::warn(const Diagnostic& warning) { std::cerr << "warning: " << warning.toString() << "\n"; }

const char* categoryName(Category category) {
    switch (category) {
        case Category::Geometry: return "geometry";
        case Category::Material: return "material";
        case Category::Texture: return "texture";
        case Category::Light: return "light";
        case Category::Environment: return "environment";
        case Category::Camera: return "camera";
        case Category::Integrator: return "integrator";
        case Category::Accelerator: return "accelerator";
    }
    return "unknown";
}

void Registry::add(TypeInfo info) {
    auto key = std::make_pair(info.category, info.type);
    if (auto it = types_.find(key); it != types_.end()) {
        throw Error(std::string(categoryName(info.category)) + " type \"" + info.type + "\" from " +
                    info.library + " is already registered by " + it->second.library);
    }
    types_.emplace(std::move(key), std::move(info));
}

const TypeInfo* Registry::find(Category category, std::string_view type) const {
    auto it = types_.find(std::make_pair(category, std::string(type)));
    return it == types_.end() ? nullptr : &it->second;
}

std::vector<const TypeInfo*> Registry::types(Category category) const {
    std::vector<const TypeInfo*> result;
    for (const auto& [key, info] : types_)
        if (key.first == category) result.push_back(&info);
    return result;  // the map orders by (category, name)
}

std::vector<const TypeInfo*> Registry::all() const {
    std::vector<const TypeInfo*> result;
    for (const auto& [key, info] : types_) result.push_back(&info);
    return result;
}

std::shared_ptr<SceneObject> Registry::create(Category category, const Properties& properties,
                                              HostServices& services) const {
    const std::string type = properties.getRequired<std::string>("type");
    return create(category, type, properties, services);
}

std::shared_ptr<SceneObject> Registry::create(Category category, const std::string& type,
                                              const Properties& properties, HostServices& services) const {
    const TypeInfo* info = find(category, type);
    if (!info) {
        std::vector<std::string> available;
        for (const TypeInfo* t : types(category)) available.push_back(t->type);
        throw properties.error(properties.has("type") ? "type" : "",
                               std::string("unknown ") + categoryName(category) + " type \"" + type + "\"; available: " +
                                   joinNames(available, "none (is the plugin path right?)") +
                                   didYouMean(type, available));
    }
    std::shared_ptr<SceneObject> object;
    try {
        object = info->factory(properties, services);
    } catch (const SceneError&) {
        throw;  // already located
    } catch (const std::exception& e) {
        throw properties.error(std::string(categoryName(category)) + " \"" + type + "\" (" + info->library +
                               "): " + e.what());
    }
    if (!object) {
        throw properties.error(std::string(categoryName(category)) + " \"" + type + "\" (" + info->library +
                               ") created nothing");
    }
    properties.checkAllUsed();
    return object;
}

void Registrar::addFactory(Category category, std::string type, std::string description, Factory factory) {
    staged_.push_back({category, std::move(type), std::move(description), library_, std::move(factory)});
}

std::vector<std::string> Registrar::neededInterfaces() const {
    std::set<std::string> names(used_.begin(), used_.end());
    for (const TypeInfo& info : staged_) names.insert(categoryName(info.category));
    return {names.begin(), names.end()};  // sorted, so that refusals list them in a fixed order
}

std::shared_ptr<SceneObject> BasicHostServices::create(Category category, const std::string& type,
                                                      const Properties& properties) {
    return registry_.create(category, type, properties, *this);
}

std::shared_ptr<Texture> BasicHostServices::getTexture(const Properties& properties, std::string_view key,
                                                       glm::vec3 defaultValue) {
    const Value* value = properties.has(key) ? properties.getValue(key) : nullptr;
    if (value && value->isObject())
        return std::static_pointer_cast<Texture>(registry_.create(Category::Texture, properties.getObject(key), *this));
    if (value && value->isString())
        throw properties.error(key, "named textures exist only in scene files; give a colour or a texture object");
    return std::make_shared<ConstantTexture>(properties.getColor(key, defaultValue));
}

}  // namespace engine

#pragma once

// Helpers for tests of the shipped plugins: each test loads the real plugin library from
// build/plugins into its own registry, exactly as the applications do.

#include <engine/document.h>
#include <engine/geometry.h>
#include <engine/plugin_host.h>
#include <engine/properties.h>
#include <engine/registry.h>
#include <engine/texture.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace plugintest {

// What a factory sees while a scene is built: creation goes through the registry (so unused
// keys are checked), textures are constants only, import warnings are collected in
// `warnings` and `strict` is the --strict-import flag.
class TestServices final : public engine::HostServices {
public:
    explicit TestServices(const engine::Registry& registry) : registry_(registry) {}

    std::shared_ptr<engine::SceneObject> create(engine::Category category, const std::string& type,
                                                const engine::Properties& properties) override {
        return registry_.create(category, type, properties, *this);
    }
    std::shared_ptr<engine::Texture> getTexture(const engine::Properties& properties, std::string_view key,
                                                glm::vec3 defaultValue) override {
        return std::make_shared<engine::ConstantTexture>(properties.getColor(key, defaultValue));
    }
    void warn(const engine::Diagnostic& warning) override { warnings.push_back(warning); }
    bool strictImport() const override { return strict; }

    std::vector<engine::Diagnostic> warnings;
    bool strict = false;

private:
    const engine::Registry& registry_;
};

// Properties as a scene's "geometry" object would give them, from JSON text.
inline engine::Properties parseProperties(std::string_view json, const std::filesystem::path& baseDir = {}) {
    return engine::Properties(engine::parseJson(json, "test.json"), "geometry", baseDir);
}

// A registry holding one shipped plugin, and shortcuts to create and evaluate its geometry.
class PluginTest : public ::testing::Test {
protected:
    explicit PluginTest(std::string plugin) : plugin_(std::move(plugin)) {}

    void SetUp() override {
        const engine::LoadResult result = host_.load(std::filesystem::path(ENGINE_PLUGIN_DIR) / (plugin_ + ".so"));
        ASSERT_TRUE(result.ok()) << result.message;
    }

    std::shared_ptr<engine::Geometry> createGeometry(const engine::Properties& properties) {
        return std::dynamic_pointer_cast<engine::Geometry>(
            registry_.create(engine::Category::Geometry, properties, services_));
    }
    std::shared_ptr<const engine::Shape> shape(std::string_view json, const std::filesystem::path& baseDir = {}) {
        const std::shared_ptr<engine::Geometry> geometry = createGeometry(parseProperties(json, baseDir));
        if (!geometry) return nullptr;
        return geometry->evaluate(0.0);
    }
    // The single diagnostic of the SceneError that creating the geometry throws.
    engine::Diagnostic creationError(std::string_view json, const std::filesystem::path& baseDir = {}) {
        try {
            shape(json, baseDir);
        } catch (const engine::SceneError& e) {
            EXPECT_EQ(e.diagnostics().size(), 1u) << e.what();
            if (!e.diagnostics().empty()) return e.diagnostics().front();
            return {};
        }
        ADD_FAILURE() << "no SceneError for " << json;
        return {};
    }

    engine::Registry registry_;
    engine::PluginHost host_{registry_};
    TestServices services_{registry_};

private:
    std::string plugin_;
};

}  // namespace plugintest

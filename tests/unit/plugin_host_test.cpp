// The plugin host against the libraries of tests/plugin_host: one per way a plugin can be
// refused, each loaded by explicit path from build/test-plugins/<case>/.

#include "shading_test_support.h"

#include <engine/plugin_abi.h>
#include <engine/plugin_host.h>

#include <gtest/gtest.h>

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;
using engine::Category;
using engine::LoadStatus;
using engine::test::ScopedEnvironment;

namespace {

fs::path testPluginFolder(const std::string& testCase) {
    return fs::path(ENGINE_BINARY_DIR) / "test-plugins" / testCase;
}

fs::path testPlugin(const std::string& testCase) {
    return testPluginFolder(testCase) / ("test_plugin_" + testCase + ".so");
}

using RegistryEntry = std::tuple<Category, std::string, std::string>;  // category, type, library

std::vector<RegistryEntry> contents(const engine::Registry& registry) {
    std::vector<RegistryEntry> entries;
    for (const engine::TypeInfo* info : registry.all()) entries.emplace_back(info->category, info->type, info->library);
    return entries;
}

// A registry that already holds a type, so "unchanged" means more than "still empty".
void addBuiltin(engine::Registry& registry, Category category, const std::string& type) {
    registry.add({category, type, "a type of the engine itself", "<builtin>", {}});
}

std::string version(unsigned v) { return std::to_string(v); }
std::string contractVersion() { return version(ENGINE_PLUGIN_CONTRACT_VERSION); }

bool isStillLoaded(const fs::path& library) {
    void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_NOLOAD);
    if (handle) dlclose(handle);
    return handle != nullptr;
}

// Loads one library that must be refused and checks status, message, the unchanged registry,
// that the register function never ran when it should not, and that the library was closed.
void expectRefused(const std::string& testCase, LoadStatus status, const std::string& reason) {
    const ScopedEnvironment noTrace("ENGINE_TEST_REGISTER_CALLED", std::nullopt);
    engine::Registry registry;
    addBuiltin(registry, Category::Geometry, "sphere");
    const auto before = contents(registry);
    engine::PluginHost host(registry);

    const fs::path path = testPlugin(testCase);
    const engine::LoadResult result = host.load(path);

    EXPECT_EQ(engine::loadStatusName(result.status), std::string(engine::loadStatusName(status)));
    EXPECT_FALSE(result.ok());
    EXPECT_EQ(result.path, path);
    EXPECT_EQ(result.message, path.string() + ": " + reason);
    EXPECT_EQ(contents(registry), before);
    EXPECT_TRUE(host.libraries().empty());
    EXPECT_EQ(std::getenv("ENGINE_TEST_REGISTER_CALLED"), nullptr) << "register_types ran before the handshake";
    EXPECT_FALSE(isStillLoaded(path)) << "a refused library stays loaded";
}

}  // namespace

TEST(PluginHost, LoadsGoodPluginAndRegistersItsTypes) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    const fs::path path = testPlugin("good");

    const engine::LoadResult result = host.load(path);

    ASSERT_TRUE(result.ok()) << result.message;
    EXPECT_EQ(result.message, "");
    EXPECT_EQ(contents(registry), (std::vector<RegistryEntry>{{Category::Geometry, "test_good", path.string()},
                                                              {Category::Material, "test_good_material", path.string()}}));
    EXPECT_EQ(registry.find(Category::Geometry, "test_good")->description, "a geometry from the good test plugin");
    EXPECT_TRUE(isStillLoaded(path));
}

TEST(PluginHost, RecordsLoadedLibrariesForListing) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    ASSERT_TRUE(host.load(testPlugin("good")).ok());
    ASSERT_TRUE(host.load(testPlugin("other_good")).ok());

    ASSERT_EQ(host.libraries().size(), 2u);
    const engine::LoadedLibrary& good = host.libraries()[0];
    EXPECT_EQ(good.path, testPlugin("good"));
    EXPECT_EQ(good.name, "good");
    EXPECT_EQ(good.description, "The good test plugin");
    EXPECT_EQ(good.types, (std::vector<std::pair<Category, std::string>>{{Category::Geometry, "test_good"},
                                                                         {Category::Material, "test_good_material"}}));
    EXPECT_EQ(host.libraries()[1].name, "other_good");
}

TEST(PluginHost, RefusesMissingFile) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    const fs::path path = testPluginFolder("good") / "absent.so";

    const engine::LoadResult result = host.load(path);

    EXPECT_EQ(result.status, LoadStatus::NotFound);
    EXPECT_EQ(result.message, path.string() + ": no such plugin file");
}

TEST(PluginHost, RefusesFileThatIsNotALibraryWithDlerror) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    const fs::path path = testPluginFolder("not_a_library") / "bad.so";

    const engine::LoadResult result = host.load(path);

    EXPECT_EQ(result.status, LoadStatus::LoadFailed);
    // dlerror() names the file itself and says what is wrong with it.
    EXPECT_EQ(result.message, path.string() + ": cannot load plugin: " + path.string() + ": file too short");
    EXPECT_TRUE(registry.all().empty());
}

TEST(PluginHost, RefusesLibraryWithoutEntryPoint) {
    expectRefused("no_entry", LoadStatus::NoEntryPoint, "not a plugin: missing entry point engine_plugin_entry");
}

TEST(PluginHost, RefusesPluginOfAnEarlierContractWithoutCallingIt) {
    expectRefused("legacy_entry", LoadStatus::WrongContractVersion,
                  "built against a plugin contract before version 6 (it exports engine_plugin_entry_v1); "
                  "this engine serves version " + contractVersion());
}

TEST(PluginHost, RefusesOtherContractVersionWithoutCallingIt) {
    expectRefused("wrong_contract", LoadStatus::WrongContractVersion,
                  "built against the plugin contract version 99; this engine serves version " + contractVersion());
}

TEST(PluginHost, RefusesOtherInterfaceWithoutCallingIt) {
    expectRefused("wrong_interface", LoadStatus::WrongInterface,
                  "plugin interface \"x\", engine expects \"org.fractal-engine.plugin\"");
}

TEST(PluginHost, RefusesPluginBuiltAgainstAnotherVersionOfAnInterfaceItImplements) {
    expectRefused("other_geometry_version", LoadStatus::WrongInterfaceVersion,
                  "built against the geometry interface version " + version(ENGINE_GEOMETRY_INTERFACE_VERSION + 1) +
                      "; this engine serves version " + version(ENGINE_GEOMETRY_INTERFACE_VERSION));
}

TEST(PluginHost, AcceptsPluginBuiltAgainstAnotherVersionOfAnInterfaceItDoesNotUse) {
    engine::Registry registry;
    engine::PluginHost host(registry);

    const engine::LoadResult result = host.load(testPlugin("texture_other_geometry"));

    ASSERT_TRUE(result.ok()) << result.message;
    EXPECT_NE(registry.find(Category::Texture, "test_texture"), nullptr);
}

TEST(PluginHost, RefusesPluginBuiltAgainstAnotherVersionOfAnInterfaceItDeclaresItUses) {
    expectRefused("uses_other_texture", LoadStatus::WrongInterfaceVersion,
                  "built against the texture interface version " + version(ENGINE_TEXTURE_INTERFACE_VERSION + 1) +
                      "; this engine serves version " + version(ENGINE_TEXTURE_INTERFACE_VERSION));
}

TEST(PluginHost, RefusalNamesEveryInterfaceAtAnotherVersion) {
    expectRefused("several_other_versions", LoadStatus::WrongInterfaceVersion,
                  "built against the camera interface version " + version(ENGINE_CAMERA_INTERFACE_VERSION + 1) +
                      ", the geometry interface version " + version(ENGINE_GEOMETRY_INTERFACE_VERSION + 2) +
                      " and the light interface version " + version(ENGINE_LIGHT_INTERFACE_VERSION + 3) +
                      "; this engine serves versions " + version(ENGINE_CAMERA_INTERFACE_VERSION) + ", " +
                      version(ENGINE_GEOMETRY_INTERFACE_VERSION) + " and " + version(ENGINE_LIGHT_INTERFACE_VERSION));
}

TEST(PluginHost, RefusesPluginThatDoesNotStateAnInterfaceItNeedsOrNeedsOneTheEngineLacks) {
    expectRefused("unstated_interfaces", LoadStatus::WrongInterfaceVersion,
                  "does not say which version of the light interface it was built against; "
                  "uses the test.future_extension interface, which this engine does not serve");
}

TEST(PluginHost, RefusesPluginRegisteringATypeTwice) {
    expectRefused("duplicate_self", LoadStatus::DuplicateType,
                  "geometry type \"test_twice\" is already registered by " + testPlugin("duplicate_self").string());
}

TEST(PluginHost, RefusesPluginWhoseRegistrationThrows) {
    expectRefused("throws", LoadStatus::RegistrationFailed, "registration failed: the GPU driver is too old");
}

TEST(PluginHost, RefusesTypeAnotherPluginRegistered) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    ASSERT_TRUE(host.load(testPlugin("good")).ok());
    const auto before = contents(registry);

    const engine::LoadResult result = host.load(testPlugin("duplicate_good"));

    EXPECT_EQ(result.status, LoadStatus::DuplicateType);
    EXPECT_EQ(result.message, testPlugin("duplicate_good").string() +
                                  ": geometry type \"test_good\" is already registered by " +
                                  testPlugin("good").string());
    EXPECT_EQ(contents(registry), before) << "the plugin's other type was committed";
    EXPECT_EQ(host.libraries().size(), 1u);
}

TEST(PluginHost, RefusesTypeTheEngineHasBuiltIn) {
    engine::Registry registry;
    addBuiltin(registry, Category::Material, "test_good_material");
    const auto before = contents(registry);
    engine::PluginHost host(registry);

    const engine::LoadResult result = host.load(testPlugin("good"));

    EXPECT_EQ(result.status, LoadStatus::DuplicateType);
    EXPECT_EQ(result.message,
              testPlugin("good").string() + ": material type \"test_good_material\" is already registered by <builtin>");
    EXPECT_EQ(contents(registry), before);
}

TEST(PluginHost, SameTypeNameInAnotherCategoryIsNoCollision) {
    engine::Registry registry;
    addBuiltin(registry, Category::Texture, "test_good");
    engine::PluginHost host(registry);

    EXPECT_TRUE(host.load(testPlugin("good")).ok());
    EXPECT_NE(registry.find(Category::Geometry, "test_good"), nullptr);
}

TEST(PluginHost, LoadDirectoryLoadsSharedObjectsInNameOrder) {
    const fs::path folder = fs::temp_directory_path() / ("engine_plugin_host_test_" + std::to_string(getpid()));
    fs::create_directories(folder);
    // Copies are separate files, hence separate libraries for dlopen.
    fs::copy_file(testPlugin("other_good"), folder / "b.so", fs::copy_options::overwrite_existing);
    fs::copy_file(testPlugin("good"), folder / "a.so", fs::copy_options::overwrite_existing);
    fs::copy_file(testPluginFolder("not_a_library") / "bad.so", folder / "c.txt", fs::copy_options::overwrite_existing);
    engine::Registry registry;
    engine::PluginHost host(registry);

    const std::vector<engine::LoadResult> results = host.loadDirectory(folder);

    ASSERT_EQ(results.size(), 2u);
    EXPECT_EQ(results[0].path, folder / "a.so");
    EXPECT_EQ(results[1].path, folder / "b.so");
    EXPECT_TRUE(results[0].ok() && results[1].ok());
    EXPECT_EQ(registry.find(Category::Geometry, "test_other")->library, (folder / "b.so").string());
    fs::remove_all(folder);
}

TEST(PluginHost, LoadSearchPathLoadsEveryFolder) {
    engine::Registry registry;
    engine::PluginHost host(registry);

    host.loadSearchPath({testPluginFolder("good"), testPluginFolder("other_good")});

    EXPECT_NE(registry.find(Category::Geometry, "test_good"), nullptr);
    EXPECT_NE(registry.find(Category::Geometry, "test_other"), nullptr);
}

TEST(PluginHost, LoadSearchPathListsEveryFailure) {
    engine::Registry registry;
    engine::PluginHost host(registry);
    const fs::path missingFolder = testPluginFolder("no_such_case");

    try {
        host.loadSearchPath({testPluginFolder("no_entry"), missingFolder, testPluginFolder("good"),
                             testPluginFolder("wrong_contract")});
        FAIL() << "expected engine::Error";
    } catch (const engine::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  testPlugin("no_entry").string() + ": not a plugin: missing entry point engine_plugin_entry\n" +
                      missingFolder.string() + ": no such plugin folder\n" + testPlugin("wrong_contract").string() +
                      ": built against the plugin contract version 99; this engine serves version " +
                      contractVersion());
    }
    // The good plugin between the failures still loaded.
    EXPECT_NE(registry.find(Category::Geometry, "test_good"), nullptr);
}

TEST(PluginHost, DefaultSearchPathSplitsEnvironmentVariable) {
    const ScopedEnvironment path("ENGINE_PLUGIN_PATH", "/opt/a::relative/b:");

    EXPECT_EQ(engine::PluginHost::defaultSearchPath(), (std::vector<fs::path>{"/opt/a", "relative/b"}));
}

TEST(PluginHost, DefaultSearchPathIsPluginsBesideBinFolder) {
    // The test binary lives in build/bin, so the default is build/plugins.
    for (const std::optional<std::string>& value : {std::optional<std::string>(), std::optional<std::string>("")}) {
        const ScopedEnvironment path("ENGINE_PLUGIN_PATH", value);
        const std::vector<fs::path> folders = engine::PluginHost::defaultSearchPath();
        ASSERT_EQ(folders.size(), 1u);
        EXPECT_EQ(folders[0].lexically_normal(), (fs::path(ENGINE_BINARY_DIR) / "plugins").lexically_normal());
    }
}

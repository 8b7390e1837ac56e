#pragma once

// Loads plugin libraries with dlopen and registers their types.

#include <engine/api.h>
#include <engine/registry.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace engine {

enum class LoadStatus {
    Loaded,
    NotFound,            // no such file
    LoadFailed,          // dlopen failed (message carries dlerror())
    NoEntryPoint,           // the library does not export ENGINE_PLUGIN_ENTRY_NAME
    WrongInterface,         // descriptor.interface_id differs: not a plugin of this engine
    WrongContractVersion,   // descriptor.contract_version != ENGINE_PLUGIN_CONTRACT_VERSION
    RegistrationFailed,     // register_types returned an error
    WrongInterfaceVersion,  // an interface its registrations need is served at another version
    DuplicateType,          // a type it registers already exists
};
ENGINE_API const char* loadStatusName(LoadStatus status);

struct LoadResult {
    LoadStatus status = LoadStatus::Loaded;
    std::filesystem::path path;
    std::string message;  // "<path>: <reason>"; empty when loaded
    bool ok() const { return status == LoadStatus::Loaded; }
};

struct LoadedLibrary {
    std::filesystem::path path;
    std::string name;
    std::string description;
    std::vector<std::pair<Category, std::string>> types;
};

class ENGINE_API PluginHost {
public:
    explicit PluginHost(Registry& registry) : registry_(registry) {}
    ~PluginHost();  // libraries stay loaded for the life of the process
    PluginHost(const PluginHost&) = delete;
    PluginHost& operator=(const PluginHost&) = delete;

    // Loads one library. A refused library leaves the registry unchanged.
    LoadResult load(const std::filesystem::path& library);
    // Loads every "*.so" in a folder, in name order.
    std::vector<LoadResult> loadDirectory(const std::filesystem::path& folder);
    // Loads every folder of the search path; throws engine::Error listing every failure.
    // Also appends the "imageio" subfolder of each, which holds OpenImageIO format plugins
    // (fic.imageio.so), to OIIO's plugin_searchpath.
    void loadSearchPath(const std::vector<std::filesystem::path>& folders);

    const std::vector<LoadedLibrary>& libraries() const { return libraries_; }

    // The default search path: $ENGINE_PLUGIN_PATH (':'-separated) if set, else the
    // "plugins" folder beside the executable's folder (build/bin -> build/plugins).
    static std::vector<std::filesystem::path> defaultSearchPath();

private:
    Registry& registry_;
    std::vector<LoadedLibrary> libraries_;
    std::vector<void*> handles_;
};

}  // namespace engine

#include <engine/plugin_abi.h>
#include <engine/plugin_host.h>

#include <OpenImageIO/imageio.h>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <set>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace engine {

namespace fs = std::filesystem;

const char* loadStatusName(LoadStatus status) {
    switch (status) {
        case LoadStatus::Loaded: return "Loaded";
        case LoadStatus::NotFound: return "NotFound";
        case LoadStatus::LoadFailed: return "LoadFailed";
        case LoadStatus::NoEntryPoint: return "NoEntryPoint";
        case LoadStatus::WrongInterface: return "WrongInterface";
        case LoadStatus::WrongContractVersion: return "WrongContractVersion";
        case LoadStatus::WrongInterfaceVersion: return "WrongInterfaceVersion";
        case LoadStatus::RegistrationFailed: return "RegistrationFailed";
        case LoadStatus::DuplicateType: return "DuplicateType";
    }
    return "Unknown";
}

namespace {

// Closes a library on every refusal path; release() keeps it open once it is accepted.
class LibraryHandle {
public:
    explicit LibraryHandle(void* handle) : handle_(handle) {}
    ~LibraryHandle() {
        if (handle_) dlclose(handle_);
    }
    LibraryHandle(const LibraryHandle&) = delete;
    LibraryHandle& operator=(const LibraryHandle&) = delete;

    void* get() const { return handle_; }
    void* release() { return std::exchange(handle_, nullptr); }

private:
    void* handle_;
};

std::string describeType(const TypeInfo& info) {
    return std::string(categoryName(info.category)) + " type \"" + info.type + "\"";
}

// Returns the first staged type that is taken, by the registry or by an earlier staged type,
// as a refusal reason; empty if all are free.
std::string findCollision(const Registry& registry, const std::vector<TypeInfo>& staged) {
    std::set<std::pair<Category, std::string>> seen;
    for (const TypeInfo& info : staged) {
        if (const TypeInfo* existing = registry.find(info.category, info.type))
            return describeType(info) + " is already registered by " + existing->library;
        if (!seen.emplace(info.category, info.type).second)
            return describeType(info) + " is already registered by " + info.library;
    }
    return {};
}

// The interfaces this engine serves, at the versions its headers define.
constexpr EnginePluginInterfaceVersion kServedInterfaces[] = {ENGINE_PLUGIN_INTERFACE_VERSIONS};

const EnginePluginInterfaceVersion* findInterface(const EnginePluginInterfaceVersion* table, uint32_t count,
                                                  const std::string& name) {
    if (!table) return nullptr;
    for (uint32_t i = 0; i < count; ++i)
        if (table[i].name && name == table[i].name) return &table[i];
    return nullptr;
}

// "a", "a and b", "a, b and c".
std::string listOf(const std::vector<std::string>& items) {
    std::string text;
    for (std::size_t i = 0; i < items.size(); ++i)
        text += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
    return text;
}

// Why the host cannot serve the interfaces a plugin needs, naming each of them; empty if it
// serves every one at the version the plugin was built against.
std::string findVersionMismatch(const EnginePluginDescriptor& descriptor, const std::vector<std::string>& needed) {
    std::vector<std::string> built, served, unstated, unknown;
    for (const std::string& name : needed) {
        const EnginePluginInterfaceVersion* ours = findInterface(kServedInterfaces, std::size(kServedInterfaces), name);
        const EnginePluginInterfaceVersion* theirs = findInterface(descriptor.interfaces, descriptor.interface_count, name);
        if (!ours) {
            unknown.push_back("the " + name + " interface");
        } else if (!theirs) {
            unstated.push_back("the " + name + " interface");
        } else if (theirs->version != ours->version) {
            built.push_back("the " + name + " interface version " + std::to_string(theirs->version));
            served.push_back(std::to_string(ours->version));
        }
    }
    std::vector<std::string> reasons;
    if (!built.empty()) {
        reasons.push_back("built against " + listOf(built) + "; this engine serves version" +
                          (served.size() > 1 ? "s " : " ") + listOf(served));
    }
    if (!unstated.empty()) reasons.push_back("does not say which version of " + listOf(unstated) + " it was built against");
    if (!unknown.empty()) reasons.push_back("uses " + listOf(unknown) + ", which this engine does not serve");
    std::string text;
    for (const std::string& reason : reasons) text += (text.empty() ? "" : "; ") + reason;
    return text;
}

}  // namespace

PluginHost::~PluginHost() = default;  // the registry's factories point into the libraries

LoadResult PluginHost::load(const fs::path& library) {
    auto refuse = [&](LoadStatus status, const std::string& reason) {
        return LoadResult{status, library, library.string() + ": " + reason};
    };

    std::error_code error;
    if (!fs::is_regular_file(library, error)) return refuse(LoadStatus::NotFound, "no such plugin file");

    // An absolute path keeps dlopen from searching LD_LIBRARY_PATH for a bare file name.
    const fs::path absolute = fs::absolute(library, error);
    LibraryHandle handle(dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL));
    if (!handle.get()) return refuse(LoadStatus::LoadFailed, std::string("cannot load plugin: ") + dlerror());

    dlerror();
    void* symbol = dlsym(handle.get(), ENGINE_PLUGIN_ENTRY_NAME);
    if (!symbol || dlerror()) {
        // Engines before contract version 6 named the entry point so; it is not called.
        if (dlsym(handle.get(), "engine_plugin_entry_v1")) {
            return refuse(LoadStatus::WrongContractVersion,
                          "built against a plugin contract before version 6 (it exports engine_plugin_entry_v1); "
                          "this engine serves version " + std::to_string(ENGINE_PLUGIN_CONTRACT_VERSION));
        }
        return refuse(LoadStatus::NoEntryPoint, "not a plugin: missing entry point " ENGINE_PLUGIN_ENTRY_NAME);
    }
    const auto entry = reinterpret_cast<EnginePluginEntryFn>(symbol);
    const EnginePluginDescriptor* descriptor = entry();
    if (!descriptor) {
        return refuse(LoadStatus::NoEntryPoint, "not a plugin: " ENGINE_PLUGIN_ENTRY_NAME " returned no descriptor");
    }
    // Nothing but these two fields, which no contract version moves, may be read until both match.
    const char* interfaceId = descriptor->interface_id ? descriptor->interface_id : "";
    if (std::strcmp(interfaceId, ENGINE_PLUGIN_INTERFACE_ID) != 0) {
        return refuse(LoadStatus::WrongInterface, std::string("plugin interface \"") + interfaceId +
                                                      "\", engine expects \"" ENGINE_PLUGIN_INTERFACE_ID "\"");
    }
    if (descriptor->contract_version != ENGINE_PLUGIN_CONTRACT_VERSION) {
        return refuse(LoadStatus::WrongContractVersion,
                      "built against the plugin contract version " + std::to_string(descriptor->contract_version) +
                          "; this engine serves version " + std::to_string(ENGINE_PLUGIN_CONTRACT_VERSION));
    }
    if (!descriptor->register_types) {
        return refuse(LoadStatus::RegistrationFailed, "registration failed: the descriptor has no register_types");
    }

    // Registering calls only the contract checked above; which other interfaces the plugin
    // needs is known only from what it registers, so their versions are checked before commit.
    std::vector<TypeInfo> staged;
    {
        // The registrar holds factories whose code lives in the library: it must be gone before
        // a refusal closes the library.
        Registrar registrar(library.string());
        char reason[1024] = {};
        if (descriptor->register_types(reinterpret_cast<EngineRegistrarHandle*>(&registrar), reason,
                                       sizeof reason) != 0) {
            return refuse(LoadStatus::RegistrationFailed,
                          std::string("registration failed: ") + (reason[0] ? reason : "no reason given"));
        }
        if (std::string mismatch = findVersionMismatch(*descriptor, registrar.neededInterfaces()); !mismatch.empty())
            return refuse(LoadStatus::WrongInterfaceVersion, mismatch);
        staged = registrar.takeStaged();
    }
    if (std::string collision = findCollision(registry_, staged); !collision.empty()) {
        staged.clear();
        return refuse(LoadStatus::DuplicateType, collision);
    }

    LoadedLibrary loaded;
    loaded.path = library;
    loaded.name = descriptor->name && descriptor->name[0] ? descriptor->name : library.stem().string();
    loaded.description = descriptor->description ? descriptor->description : "";
    for (TypeInfo& info : staged) {
        loaded.types.emplace_back(info.category, info.type);
        registry_.add(std::move(info));
    }
    libraries_.push_back(std::move(loaded));
    handles_.push_back(handle.release());
    return {LoadStatus::Loaded, library, {}};
}

std::vector<LoadResult> PluginHost::loadDirectory(const fs::path& folder) {
    std::error_code error;
    if (!fs::is_directory(folder, error)) {
        return {{LoadStatus::NotFound, folder, folder.string() + ": no such plugin folder"}};
    }
    // The non-throwing increment: a folder that fails while being listed is a refusal like any
    // other, not a std::filesystem_error escaping to the caller.
    std::vector<fs::path> files;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
        std::error_code typeError;
        if (it->path().extension() == ".so" && it->is_regular_file(typeError)) files.push_back(it->path());
    }
    if (error) return {{LoadStatus::NotFound, folder, folder.string() + ": cannot list plugin folder: " + error.message()}};
    std::sort(files.begin(), files.end());

    std::vector<LoadResult> results;
    for (const fs::path& file : files) results.push_back(load(file));
    return results;
}

namespace {

// OpenImageIO format plugins (fic.imageio.so, docs/fic.md) live in the "imageio" subfolder of
// an engine plugin folder, out of the way of loadDirectory, which takes every *.so for an
// engine plugin. Appends that subfolder of each folder to OIIO's plugin_searchpath, once each.
// OIIO searches the path again whenever a file's extension has no plugin yet, so folders added
// after the first image was read still count.
void addImageFormatPluginFolders(const std::vector<fs::path>& pluginFolders) {
    std::string searchPath(OIIO::get_string_attribute("plugin_searchpath"));
    bool changed = false;
    for (const fs::path& pluginFolder : pluginFolders) {
        const std::string folder = (pluginFolder / "imageio").string();
        if ((":" + searchPath + ":").find(":" + folder + ":") != std::string::npos) continue;
        searchPath += (searchPath.empty() ? "" : ":") + folder;
        changed = true;
    }
    if (changed) OIIO::attribute("plugin_searchpath", searchPath);
}

}  // namespace

void PluginHost::loadSearchPath(const std::vector<fs::path>& folders) {
    // Image textures may then be in the formats of the OIIO plugins beside the engine's.
    addImageFormatPluginFolders(folders);
    std::string failures;
    for (const fs::path& folder : folders) {
        for (const LoadResult& result : loadDirectory(folder)) {
            if (!result.ok()) failures += (failures.empty() ? "" : "\n") + result.message;
        }
    }
    if (!failures.empty()) throw Error(failures);
}

std::vector<fs::path> PluginHost::defaultSearchPath() {
    std::vector<fs::path> folders;
    if (const char* variable = std::getenv("ENGINE_PLUGIN_PATH"); variable && *variable) {
        const std::string_view list(variable);
        std::size_t start = 0;
        while (start <= list.size()) {
            const std::size_t end = std::min(list.find(':', start), list.size());
            if (end > start) folders.emplace_back(list.substr(start, end - start));
            start = end + 1;
        }
        if (!folders.empty()) return folders;
    }
    std::error_code error;
    const fs::path executable = fs::read_symlink("/proc/self/exe", error);
    if (error) throw Error("cannot find the engine's plugin folder: /proc/self/exe: " + error.message());
    folders.push_back(executable.parent_path().parent_path() / "plugins");
    return folders;
}

}  // namespace engine

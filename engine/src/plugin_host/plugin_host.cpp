#include <engine/plugin_abi.h>
#include <engine/plugin_host.h>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <set>
#include <system_error>
#include <utility>

namespace engine {

namespace fs = std::filesystem;

const char* loadStatusName(LoadStatus status) {
    switch (status) {
        case LoadStatus::Loaded: return "Loaded";
        case LoadStatus::NotFound: return "NotFound";
        case LoadStatus::LoadFailed: return "LoadFailed";
        case LoadStatus::NoEntryPoint: return "NoEntryPoint";
        case LoadStatus::WrongAbiVersion: return "WrongAbiVersion";
        case LoadStatus::WrongInterface: return "WrongInterface";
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
        return refuse(LoadStatus::NoEntryPoint, "not a plugin: missing entry point " ENGINE_PLUGIN_ENTRY_NAME);
    }
    const auto entry = reinterpret_cast<EnginePluginEntryFn>(symbol);
    const EnginePluginDescriptor* descriptor = entry();
    if (!descriptor) {
        return refuse(LoadStatus::NoEntryPoint, "not a plugin: " ENGINE_PLUGIN_ENTRY_NAME " returned no descriptor");
    }
    // Nothing else in the descriptor may be trusted until the version and interface match.
    if (descriptor->abi_version != ENGINE_PLUGIN_ABI_VERSION) {
        return refuse(LoadStatus::WrongAbiVersion, "plugin ABI version " + std::to_string(descriptor->abi_version) +
                                                       ", engine expects " +
                                                       std::to_string(ENGINE_PLUGIN_ABI_VERSION));
    }
    const char* interfaceId = descriptor->interface_id ? descriptor->interface_id : "";
    if (std::strcmp(interfaceId, ENGINE_PLUGIN_INTERFACE_ID) != 0) {
        return refuse(LoadStatus::WrongInterface, std::string("plugin interface \"") + interfaceId +
                                                      "\", engine expects \"" ENGINE_PLUGIN_INTERFACE_ID "\"");
    }
    if (!descriptor->register_types) {
        return refuse(LoadStatus::RegistrationFailed, "registration failed: the descriptor has no register_types");
    }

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

void PluginHost::loadSearchPath(const std::vector<fs::path>& folders) {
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

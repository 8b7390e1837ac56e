#include <engine/atomic_file.h>

#include <engine/error.h>

#include <atomic>
#include <string>

#include <unistd.h>

namespace engine {

void writeAtomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path& temporary)>& write) {
    static std::atomic<unsigned> calls{0};
    std::filesystem::path folder = path.parent_path();
    if (folder.empty()) folder = ".";
    const std::filesystem::path temporary =
        folder / ("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(calls++) + path.extension().string());
    std::error_code ignored;
    try {
        write(temporary);
    } catch (...) {
        std::filesystem::remove(temporary, ignored);
        throw;
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) {
        std::filesystem::remove(temporary, ignored);
        throw Error(path.string() + ": cannot move the finished file into place: " + error.message());
    }
}

}  // namespace engine

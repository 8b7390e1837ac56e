#pragma once

// What the fuzz targets share (docs/testing.md, "Fuzzing"): the parsers read files, so each
// input is written to a file in a folder of the process's own, and a target accepts only the
// documented error, engine::Error; anything else (another exception, a crash, a sanitizer
// report) is a finding.

#include <engine/error.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unistd.h>

namespace engine_fuzz {

// A folder for this process's input files, made on first use and removed at exit.
inline const std::filesystem::path& workFolder() {
    struct Folder {
        std::filesystem::path path;
        Folder() {
            path = std::filesystem::temp_directory_path() / ("engine-fuzz-" + std::to_string(::getpid()));
            std::filesystem::create_directories(path);
        }
        ~Folder() {
            std::error_code ignored;
            std::filesystem::remove_all(path, ignored);
        }
    };
    static const Folder folder;
    return folder.path;
}

// Writes `size` bytes to `name` in the work folder (replacing what an earlier input left).
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path path = workFolder() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

inline std::filesystem::path writeInput(const std::string& name, std::string_view text) {
    return writeInput(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

inline bool startsWith(const std::uint8_t* data, std::size_t size, std::string_view prefix) {
    return size >= prefix.size() && std::string_view(reinterpret_cast<const char*>(data), prefix.size()) == prefix;
}

// Runs `parse`; engine::Error (a refused file, the documented outcome of bad input) is a
// normal end of the input, everything else propagates to the fuzzer.
template <class F>
void expectOnlyEngineErrors(F&& parse) {
    try {
        parse();
    } catch (const engine::Error&) {
    }
}

}  // namespace engine_fuzz

#include "import_report.h"

#include <algorithm>

namespace meshio {

std::string locationPrefix(const std::filesystem::path& file, int line) {
    return file.string() + ": " + (line > 0 ? "line " + std::to_string(line) + ": " : "");
}

void ImportReport::warn(const std::filesystem::path& file, int line, const std::string& problem,
                        const std::string& fallback) {
    if (strict_) throw engine::Error(locationPrefix(file, line) + problem + " (strict import)");
    const std::string name = file.string();
    const auto same = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& entry) {
        return entry.loc.file == name && entry.problem == problem;
    });
    if (same != entries_.end()) {
        ++same->count;
        return;
    }
    entries_.push_back({engine::FileLoc{name, line, 0}, problem, fallback});
}

void ImportReport::flush(engine::HostServices& services) const {
    for (const Entry& entry : entries_) {
        std::string message = entry.problem + "; " + entry.fallback;
        if (entry.count > 1) message += " (" + std::to_string(entry.count) + " times, the first here)";
        services.warn(engine::Diagnostic(entry.loc, keyPath_, message));
    }
}

}  // namespace meshio

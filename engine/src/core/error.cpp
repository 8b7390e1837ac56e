#include <engine/error.h>

namespace engine {

std::string FileLoc::toString() const {
    if (line <= 0) return file;
    if (column <= 0) return file + ":" + std::to_string(line);
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string Diagnostic::toString() const {
    std::string text = loc.toString();
    if (!text.empty()) text += ": ";
    if (!keyPath.empty()) text += keyPath + ": ";
    return text + message;
}

namespace {
std::string joinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string text;
    for (const Diagnostic& d : diagnostics) {
        if (!text.empty()) text += '\n';
        text += "error: " + d.toString();
    }
    return text;
}
}  // namespace

SceneError::SceneError(std::vector<Diagnostic> diagnostics)
    : Error(joinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

SceneError::SceneError(Diagnostic diagnostic) : SceneError(std::vector<Diagnostic>{std::move(diagnostic)}) {}

void DiagnosticSink::add(Diagnostic diagnostic) {
    diagnostics_.push_back(std::move(diagnostic));
    if (diagnostics_.size() >= cap_) {
        diagnostics_.push_back({{}, {}, "too many errors (" + std::to_string(cap_) + "), stopping"});
        throw SceneError(diagnostics_);
    }
}

void DiagnosticSink::add(const SceneError& error) {
    for (const Diagnostic& d : error.diagnostics()) add(d);
}

void DiagnosticSink::throwIfAny() {
    if (!diagnostics_.empty()) throw SceneError(diagnostics_);
}

}  // namespace engine

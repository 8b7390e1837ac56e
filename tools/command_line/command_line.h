#pragma once

// What the engine's command-line tools (fic, anim2d, terrain-gen) share: their exit statuses,
// the usage error that points the user at --help, parsing of option values, and the one place
// where an error becomes a message and a status.

#include <engine/error.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

namespace tools {

constexpr int kExitError = 1;  // the command could not do its work
constexpr int kExitUsage = 2;  // the command line is wrong

// A wrong command line: reported with a pointer to --help, status kExitUsage.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A finite number, or a UsageError naming the option.
inline double parseNumber(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value)) throw UsageError(option + ": expected a number, got \"" + text + "\"");
    return value;
}

// A number in [lowest, highest].
inline double parseNumber(const std::string& option, const std::string& text, double lowest, double highest) {
    const double value = parseNumber(option, text);
    if (!(value >= lowest && value <= highest))
        throw UsageError(option + ": expected a number in [" + std::to_string(lowest) + ", " + std::to_string(highest) + "], got \"" + text + "\"");
    return value;
}

// A whole number in lowest..highest.
inline int parseWhole(const std::string& option, const std::string& text, int lowest, int highest) {
    const double value = parseNumber(option, text);
    if (value != std::floor(value) || value < lowest || value > highest)
        throw UsageError(option + ": expected a whole number in " + std::to_string(lowest) + ".." + std::to_string(highest) + ", got \"" +
                         text + "\"");
    return int(value);
}

// Runs a command's body and turns what it throws into a message on standard error and an
// exit status: "NAME: message" and a pointer to --help for a UsageError; a scene-style error
// as it prints itself (its text begins with "error: " and the file, line and column); any
// other error as "NAME: error: message".
template <class Body>
int runCommand(const char* name, Body&& body) {
    try {
        return body();
    } catch (const UsageError& e) {
        std::cerr << name << ": " << e.what() << "\nTry '" << name << " --help'.\n";
        return kExitUsage;
    } catch (const engine::SceneError& e) {
        std::cerr << name << ": " << e.what() << "\n";
        return kExitError;
    } catch (const std::exception& e) {
        std::cerr << name << ": error: " << e.what() << "\n";
        return kExitError;
    }
}

}  // namespace tools

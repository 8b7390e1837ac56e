#pragma once

// A B-rep validity report's violations as text, one per line, for test failure messages.

#include <solid/brep.h>

#include <string>

namespace solid_test {

inline std::string describe(const solid::BrepReport& report) {
    std::string text;
    for (const solid::Violation& v : report.violations) text += "  " + v.check + ": " + v.message + "\n";
    return text;
}

}  // namespace solid_test

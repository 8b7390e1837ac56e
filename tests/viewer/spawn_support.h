#pragma once

// Runs programs as a user would, for the viewer's command-line and window tests.

#include "process_support.h"

namespace viewer_test {

namespace fs = std::filesystem;
using engine_test::Outcome;

inline fs::path outputFolder(const std::string& test) { return engine_test::freshFolder(VIEWER_TEST_OUTPUT, test); }

// Runs `program arguments...` with the environment minus the variables in `unset`.
inline Outcome run(const std::string& program, const std::vector<std::string>& arguments, const fs::path& folder,
                   const std::vector<std::string>& unset = {}) {
    return engine_test::runProgram(program, arguments, folder, unset);
}

inline Outcome viewer(const std::vector<std::string>& arguments, const fs::path& folder, const std::vector<std::string>& unset = {}) {
    return run(VIEWER_BINARY, arguments, folder, unset);
}

}  // namespace viewer_test

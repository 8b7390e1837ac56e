#pragma once

// Runs programs as a user would, for the viewer's command-line and window tests.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace viewer_test {

namespace fs = std::filesystem;

struct Outcome {
    int status = -1;     // exit code, or 128 + signal
    std::string output;  // stdout and stderr together
};

inline fs::path outputFolder(const std::string& test) {
    const fs::path folder = fs::path(VIEWER_TEST_OUTPUT) / test;
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder;
}

// Runs `program arguments...` with the environment minus the variables in `unset`.
inline Outcome run(const std::string& program, const std::vector<std::string>& arguments, const fs::path& folder,
            const std::vector<std::string>& unset = {}) {
    std::vector<std::string> argv = {program};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    std::vector<char*> rawArgs;
    for (std::string& a : argv) rawArgs.push_back(a.data());
    rawArgs.push_back(nullptr);
    std::vector<std::string> environment;
    for (char** e = environ; *e; ++e) {
        const std::string entry = *e;
        bool keep = true;
        for (const std::string& name : unset) keep = keep && entry.rfind(name + "=", 0) != 0;
        if (keep) environment.push_back(entry);
    }
    std::vector<char*> rawEnv;
    for (std::string& e : environment) rawEnv.push_back(e.data());
    rawEnv.push_back(nullptr);

    const fs::path log = folder / "log.txt";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = -1;
    const int error = posix_spawnp(&pid, program.c_str(), &actions, nullptr, rawArgs.data(), rawEnv.data());
    posix_spawn_file_actions_destroy(&actions);
    Outcome outcome;
    if (error != 0) {
        ADD_FAILURE() << "cannot start " << program;
        return outcome;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    outcome.output = text.str();
    return outcome;
}

inline Outcome viewer(const std::vector<std::string>& arguments, const fs::path& folder, const std::vector<std::string>& unset = {}) {
    return run(VIEWER_BINARY, arguments, folder, unset);
}

}  // namespace viewer_test

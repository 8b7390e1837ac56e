#pragma once

// Runs the project's programs as a user would (for the command-line and window tests):
// stdout and stderr go to a log file, and the exit status is kept.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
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

namespace engine_test {

struct Outcome {
    int status = -1;     // exit code, or 128 + signal
    std::string output;  // stdout and stderr together
};

// root/test, emptied.
inline std::filesystem::path freshFolder(const std::filesystem::path& root, const std::string& test) {
    const std::filesystem::path folder = root / test;
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    return folder;
}

// Starts `program arguments...` (searched on PATH if it has no slash) with the environment
// minus the variables in `unset`, its output going to `log`; returns the child's pid, or -1.
inline pid_t startProgram(const std::string& program, const std::vector<std::string>& arguments,
                          const std::filesystem::path& log, const std::vector<std::string>& unset = {}) {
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

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = -1;
    const int error = posix_spawnp(&pid, program.c_str(), &actions, nullptr, rawArgs.data(), rawEnv.data());
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) {
        ADD_FAILURE() << "cannot start " << program;
        return -1;
    }
    return pid;
}

// Waits for a program startProgram() started and reads its log.
inline Outcome finishProgram(pid_t pid, const std::filesystem::path& log) {
    Outcome outcome;
    if (pid < 0) return outcome;
    int status = 0;
    waitpid(pid, &status, 0);
    outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    outcome.output = text.str();
    return outcome;
}

// Runs a program to its end; its output is kept in folder/log.txt.
inline Outcome runProgram(const std::string& program, const std::vector<std::string>& arguments,
                          const std::filesystem::path& folder, const std::vector<std::string>& unset = {}) {
    const std::filesystem::path log = folder / "log.txt";
    return finishProgram(startProgram(program, arguments, log, unset), log);
}

// Runs `program` once per line of arguments (a shell command line's words after the program),
// all at the same time: a run of one of the engine's commands spends most of its time starting
// and ending the engine's libraries. Returns each run's status and output, in order.
inline std::vector<Outcome> runTogether(const std::string& program, const std::vector<std::string>& argumentLines) {
    std::vector<FILE*> pipes;
    for (const std::string& arguments : argumentLines) pipes.push_back(popen((program + " " + arguments + " 2>&1").c_str(), "r"));
    std::vector<Outcome> outcomes(pipes.size());
    for (std::size_t i = 0; i < pipes.size(); ++i) {
        if (!pipes[i]) continue;
        std::array<char, 512> buffer{};
        while (fgets(buffer.data(), int(buffer.size()), pipes[i])) outcomes[i].output += buffer.data();
        const int status = pclose(pipes[i]);
        outcomes[i].status = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
    }
    return outcomes;
}

// One run of `program`, as runTogether.
inline Outcome runOnce(const std::string& program, const std::string& arguments) { return runTogether(program, {arguments}).front(); }

}  // namespace engine_test

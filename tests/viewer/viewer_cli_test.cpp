// Runs build/bin/viewer as a user would: headless images and masks, frame sequences, the
// refusals (no display, a broken shader, wrong command lines) and, under Xvfb, a real window
// whose screenshot matches the headless image.

#include <engine/image.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;

const fs::path kSource = ENGINE_SOURCE_DIR;

struct Outcome {
    int status = -1;     // exit code, or 128 + signal
    std::string output;  // stdout and stderr together
};

fs::path outputFolder(const std::string& test) {
    const fs::path folder = fs::path(VIEWER_TEST_OUTPUT) / test;
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder;
}

// Runs `program arguments...` with the environment minus the variables in `unset`.
Outcome run(const std::string& program, const std::vector<std::string>& arguments, const fs::path& folder,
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

Outcome viewer(const std::vector<std::string>& arguments, const fs::path& folder, const std::vector<std::string>& unset = {}) {
    return run(VIEWER_BINARY, arguments, folder, unset);
}

const std::string kCornell = (kSource / "tests/golden/cornell-whitted.json").string();

TEST(ViewerCli, HelpListsTheHeadlessAndWindowFlags) {
    const Outcome outcome = viewer({"--help"}, outputFolder("help"));
    EXPECT_EQ(outcome.status, 0);
    for (const char* flag : {"--headless", "--mask", "--frames", "--exit-after", "--screenshot", "--shader-dir"})
        EXPECT_NE(outcome.output.find(flag), std::string::npos) << flag;
}

TEST(ViewerCli, WrongCommandLinesExitWithStatusTwo) {
    const fs::path folder = outputFolder("usage");
    EXPECT_EQ(viewer({kCornell, "--headless"}, folder).status, 2);                       // no -o
    EXPECT_EQ(viewer({kCornell, "-o", "x.png"}, folder).status, 2);                      // -o without --headless
    EXPECT_EQ(viewer({kCornell, "--headless", "-o", "x.png", "--exit-after", "2"}, folder).status, 2);
    EXPECT_EQ(viewer({kCornell, "--samples", "0"}, folder).status, 2);
    const Outcome unknown = viewer({kCornell, "--frobnicate"}, folder);
    EXPECT_EQ(unknown.status, 2);
    EXPECT_NE(unknown.output.find("unknown option --frobnicate"), std::string::npos) << unknown.output;
}

TEST(ViewerCli, HeadlessWritesTheImageAndTheMask) {
    const fs::path folder = outputFolder("headless");
    const Outcome outcome = viewer({kCornell, "--headless", "-o", (folder / "out.png").string(), "--mask",
                                    (folder / "mask.png").string(), "--width", "64", "--height", "48"},
                                   folder);
    ASSERT_EQ(outcome.status, 0) << outcome.output;
    const engine::Image color = engine::readImage(folder / "out.png");
    EXPECT_EQ(color.width, 64);
    EXPECT_EQ(color.height, 48);
    const engine::Image mask = engine::readImage(folder / "mask.png");
    ASSERT_EQ(mask.channels, 1);
    std::size_t on = 0;
    for (float v : mask.pixels) {
        EXPECT_TRUE(v == 0.0f || v == 1.0f) << "the mask holds only 0 and 255";
        on += v > 0.5f ? 1 : 0;
    }
    // The closed box fills the view except above the ceiling's front edge.
    EXPECT_GT(on, mask.pixels.size() / 2);
    EXPECT_LT(on, mask.pixels.size());
}

TEST(ViewerCli, HeadlessFrameSequencesAreNumbered) {
    const fs::path folder = outputFolder("frames");
    const Outcome outcome = viewer({(kSource / "scenes/animated.json").string(), "--headless", "-o",
                                    (folder / "anim.png").string(), "--frames", "0-2", "--width", "32", "--height", "24", "-q"},
                                   folder);
    ASSERT_EQ(outcome.status, 0) << outcome.output;
    for (const char* name : {"anim.0000.png", "anim.0001.png", "anim.0002.png"}) EXPECT_TRUE(fs::exists(folder / name)) << name;
    EXPECT_FALSE(fs::exists(folder / "anim.0003.png"));
}

TEST(ViewerCli, NoDisplayWithoutHeadlessIsAClearError) {
    const fs::path folder = outputFolder("no-display");
    const Outcome outcome = viewer({kCornell}, folder, {"DISPLAY", "WAYLAND_DISPLAY"});
    EXPECT_EQ(outcome.status, 1) << outcome.output;
    EXPECT_NE(outcome.output.find("no display"), std::string::npos) << outcome.output;
    EXPECT_NE(outcome.output.find("--headless"), std::string::npos) << outcome.output;
}

TEST(ViewerCli, ABrokenShaderFailsNamingFileAndLine) {
    const fs::path folder = outputFolder("broken-shader");
    const fs::path shaders = folder / "shaders";
    fs::copy(kSource / "shaders", shaders);
    // Line 3 of the fragment shader becomes a statement that cannot compile.
    std::ifstream in(shaders / "scene.frag.glsl");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    in.close();
    ASSERT_GT(lines.size(), 3u);
    lines[2] = "this is not GLSL;";
    std::ofstream out(shaders / "scene.frag.glsl");
    for (const std::string& line : lines) out << line << "\n";
    out.close();

    const Outcome outcome =
        viewer({kCornell, "--headless", "-o", (folder / "x.png").string(), "--shader-dir", shaders.string()}, folder);
    EXPECT_EQ(outcome.status, 1) << outcome.output;
    EXPECT_NE(outcome.output.find((shaders / "scene.frag.glsl").string() + ":3:"), std::string::npos) << outcome.output;
    EXPECT_FALSE(fs::exists(folder / "x.png"));
}

TEST(ViewerCli, MissingShaderFolderIsAClearError) {
    const fs::path folder = outputFolder("missing-shaders");
    const Outcome outcome =
        viewer({kCornell, "--headless", "-o", (folder / "x.png").string(), "--shader-dir", (folder / "nowhere").string()}, folder);
    EXPECT_EQ(outcome.status, 1);
    EXPECT_NE(outcome.output.find("cannot read shader"), std::string::npos) << outcome.output;
}

// A real window on a virtual X server: the screenshot of its last frame is the image the
// headless path draws.
TEST(ViewerWindow, ScreenshotUnderXvfbMatchesHeadless) {
    if (system("command -v xvfb-run > /dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run is not installed (tools/install-deps installs it)";
    const fs::path folder = outputFolder("xvfb");
    const std::string scene = (kSource / "scenes/cornell-box.json").string();
    const Outcome window = run("xvfb-run", {"-a", "-s", "-screen 0 640x480x24", VIEWER_BINARY, scene, "--exit-after", "3",
                                            "--screenshot", (folder / "window.png").string(), "--width", "120", "--height", "90"},
                               folder);
    ASSERT_EQ(window.status, 0) << window.output;
    const Outcome headless = viewer({scene, "--headless", "-o", (folder / "headless.png").string(), "--width", "120", "--height", "90"}, folder);
    ASSERT_EQ(headless.status, 0) << headless.output;
    const engine::Image a = engine::readImage(folder / "window.png"), b = engine::readImage(folder / "headless.png");
    ASSERT_EQ(a.width, 120);
    ASSERT_EQ(a.height, 90);
    const engine::ImageComparison comparison = engine::compareImages(a, b, 0.03f);
    EXPECT_LE(comparison.failingFraction(), 0.002) << comparison.failingPixels << " pixels differ";
    // Not a black frame: the box is lit.
    double sum = 0.0;
    for (float v : a.pixels) sum += v;
    EXPECT_GT(sum / double(a.pixels.size()), 0.01);
}

}  // namespace

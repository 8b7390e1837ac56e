// Runs build/bin/render as a user would and checks exit codes, messages and outputs.

#include "process_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;
using engine_test::finishProgram;
using engine_test::Outcome;

fs::path outputFolder(const std::string& test) { return engine_test::freshFolder(CLI_TEST_OUTPUT, test); }

pid_t start(const std::vector<std::string>& arguments, const fs::path& log) {
    return engine_test::startProgram(RENDER_BINARY, arguments, log);
}

Outcome finish(pid_t pid, const fs::path& log) { return finishProgram(pid, log); }

Outcome render(const std::vector<std::string>& arguments, const fs::path& folder) {
    return engine_test::runProgram(RENDER_BINARY, arguments, folder);
}

fs::path writeScene(const fs::path& folder, const std::string& name, const std::string& text) {
    const fs::path path = folder / name;
    std::ofstream(path) << text;
    return path;
}

const std::string kSmallScene = R"({"version": 1,
  "render": {"width": 32, "height": 24, "spp": 2, "fps": 10},
  "geometries": {"ball": {"type": "sphere", "radius": 1}},
  "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0]}],
  "environment": {"type": "constant", "radiance": 0.5},
  "nodes": [{"name": "ball", "geometry": "ball",
             "animation": {"translation": {"keys": [{"time": 0, "value": [-1, 0, 0]}, {"time": 1, "value": [1, 0, 0]}]}}}]})";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<fs::path> filesIn(const fs::path& folder) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.path().filename() != "log.txt") files.push_back(entry.path().filename());
    std::sort(files.begin(), files.end());
    return files;
}

// A scene that takes minutes to render: long enough to interrupt in the middle.
const std::string kSlowScene = R"({"version": 1,
  "render": {"width": 1024, "height": 1024, "spp": 1024, "max_depth": 16},
  "geometries": {"ball": {"type": "sphere", "radius": 1}, "floor": {"type": "quad", "size": [10, 10]}},
  "cameras": [{"name": "c", "type": "perspective", "from": [0, 1, 5], "to": [0, 0, 0]}],
  "environment": {"type": "constant", "radiance": 1},
  "nodes": [{"name": "ball", "geometry": "ball"}, {"name": "floor", "geometry": "floor", "rotate": [-90, 0, 0],
             "translate": [0, -1, 0]}]})";

// Starts render with `arguments`, sends it SIGINT once `ready(pid)` holds (polled) or after
// 120 s, and waits for it to end.
template <class Ready>
Outcome interruptWhen(const std::vector<std::string>& arguments, const fs::path& log, Ready ready) {
    const pid_t pid = start(arguments, log);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!ready(pid) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, SIGINT);
    return finish(pid, log);
}

// True once the process has installed its SIGINT handler (the SigCgt mask of
// /proc/PID/status): a signal before that would simply kill it, and on a loaded machine the
// start can take seconds.
bool catchesInterrupts(pid_t pid) {
    std::ifstream status(fs::path("/proc") / std::to_string(pid) / "status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1u;
    return false;
}

// The name render gives frame `frame` of -o anim.png.
fs::path sequenceFrameName(std::size_t frame) {
    char name[32];
    std::snprintf(name, sizeof name, "anim.%04zu.png", frame);
    return name;
}

std::string fileBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

}  // namespace

TEST(RenderCli, HelpPrintsUsage) {
    const Outcome run = render({"--help"}, outputFolder("help"));
    EXPECT_EQ(run.status, 0);
    EXPECT_TRUE(contains(run.output, "usage: render SCENE")) << run.output;
}

TEST(RenderCli, VersionPrintsTheEngineVersion) {
    const Outcome run = render({"--version"}, outputFolder("version"));
    EXPECT_EQ(run.status, 0);
    EXPECT_TRUE(contains(run.output, "render (fractal-engine) ")) << run.output;
}

TEST(RenderCli, HelpVersionAndWrongCommandLinesLoadNoPlugin) {
    // A plugin folder whose one library is not a library: a run that loads plugins fails
    // naming it, as --list-plugins shows. --help, --version and a wrong command line must not
    // get that far (they cost only the process start-up, see docs/benchmarks.md).
    const std::string broken = std::string(ENGINE_TEST_PLUGIN_DIR) + "/not_a_library";
    const fs::path folder = outputFolder("no_plugins");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    const Outcome listed = render({"--list-plugins", "--plugin-path", broken}, folder);
    EXPECT_EQ(listed.status, 1) << listed.output;
    EXPECT_TRUE(contains(listed.output, "bad.so")) << listed.output;
    const std::vector<std::pair<std::vector<std::string>, int>> runs = {
        {{"--help"}, 0}, {{"--version"}, 0}, {{"--bogus"}, 2}, {{scene.string(), "--spp", "0"}, 2}, {{}, 2}};
    for (const auto& [arguments, status] : runs) {
        std::vector<std::string> withPath = arguments;
        withPath.insert(withPath.end(), {"--plugin-path", broken});
        const Outcome run = render(withPath, folder);
        EXPECT_EQ(run.status, status) << run.output;
        EXPECT_FALSE(contains(run.output, "bad.so")) << run.output;
    }
}

TEST(RenderCli, WrongCommandLinesExitWithStatusTwo) {
    const fs::path folder = outputFolder("usage");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    for (const std::vector<std::string>& arguments :
         {std::vector<std::string>{}, {scene, "--spp", "0"}, {scene, "--width", "-4"}, {scene, "--height", "0"},
          {scene, "--width", "20000"}, {scene, "--frames", "3-1"}, {scene, "--bogus"}, {scene, "--aov", "colour"}}) {
        const Outcome run = render(arguments, folder);
        EXPECT_EQ(run.status, 2) << run.output;
        EXPECT_TRUE(contains(run.output, "render: ")) << run.output;
        EXPECT_TRUE(contains(run.output, "--help")) << run.output;
    }
}

TEST(RenderCli, ListsPluginsAndTheirTypes) {
    const Outcome run = render({"--list-plugins"}, outputFolder("list"));
    EXPECT_EQ(run.status, 0) << run.output;
    EXPECT_TRUE(contains(run.output, "shapes (")) << run.output;
    EXPECT_TRUE(contains(run.output, "geometry sphere")) << run.output;
    EXPECT_TRUE(contains(run.output, "mesh (")) << run.output;
    EXPECT_TRUE(contains(run.output, "integrator path")) << run.output;
}

TEST(RenderCli, RendersAStillWithMaskAndAovs) {
    const fs::path folder = outputFolder("still");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    const Outcome run = render({scene, "-o", folder / "out.png", "--mask", folder / "mask.png", "--aov", "depth,normal",
                            "--quiet"},
                           folder);
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_EQ(run.output, "");  // --quiet, and stderr is not a terminal: no progress bar
    EXPECT_EQ(filesIn(folder), (std::vector<fs::path>{"mask.png", "out.depth.exr", "out.normal.exr", "out.png", "s.json"}));
    const engine::Image mask = engine::readImage(folder / "mask.png");
    ASSERT_EQ(mask.width, 32);
    int on = 0;
    for (float v : mask.pixels) {
        EXPECT_TRUE(v == 0.0f || v == 1.0f);  // 0 or 255 exactly
        on += v == 1.0f;
    }
    EXPECT_GT(on, 0);
    EXPECT_LT(on, 32 * 24);
}

TEST(RenderCli, RendersFrameSequencesWithNumberedNames) {
    const fs::path folder = outputFolder("frames");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    const Outcome run = render({scene, "-o", folder / "anim.png", "--frames", "0-4:2"}, folder);
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_TRUE(contains(run.output, "wrote ")) << run.output;
    EXPECT_EQ(filesIn(folder), (std::vector<fs::path>{"anim.0000.png", "anim.0002.png", "anim.0004.png", "s.json"}));
    // The ball moves between frames, so the images differ.
    const engine::Image a = engine::readImage(folder / "anim.0000.png"), b = engine::readImage(folder / "anim.0004.png");
    EXPECT_NE(a.pixels, b.pixels);
}

TEST(RenderCli, SceneErrorsNameFileLineColumnAndKey) {
    const fs::path folder = outputFolder("scene_error");
    const fs::path scene = writeScene(folder, "bad.json", "{\"version\": 1,\n  \"render\": {\"spp\": \"many\"}}\n");
    const Outcome run = render({scene, "-o", folder / "out.png"}, folder);
    EXPECT_EQ(run.status, 1);
    EXPECT_TRUE(contains(run.output, "bad.json:2:21: render.spp:")) << run.output;
    EXPECT_FALSE(fs::exists(folder / "out.png"));
}

TEST(RenderCli, IntegratorOptionReplacesTheScenesIntegratorAndItsKeys) {
    const fs::path folder = outputFolder("integrator_option");
    std::string text = kSmallScene;
    text.replace(text.find(R"("fps": 10)"), 9, R"("fps": 10, "integrator": {"type": "whitted", "max_depth": 3})");
    const fs::path scene = writeScene(folder, "s.json", text);
    // normals has no max_depth: the scene's keys are whitted's own and do not follow.
    for (const std::string integrator : {"normals", "whitted", "path"}) {
        const Outcome run = render({scene, "-o", folder / (integrator + ".png"), "--integrator", integrator}, folder);
        EXPECT_EQ(run.status, 0) << run.output;
        EXPECT_TRUE(contains(run.output, ", " + integrator + ", ")) << run.output;
    }
}

TEST(RenderCli, MissingSceneFileIsAnError) {
    const fs::path folder = outputFolder("missing");
    const Outcome run = render({folder / "nowhere.json"}, folder);
    EXPECT_EQ(run.status, 1);
    EXPECT_TRUE(contains(run.output, "nowhere.json")) << run.output;
}

TEST(RenderCli, RefusesOversizedImagesBeforeRendering) {
    const fs::path folder = outputFolder("oversized");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    const Outcome run = render({scene, "--width", "16384", "--height", "16384", "-o", folder / "out.png"}, folder);
    EXPECT_EQ(run.status, 1);
    EXPECT_TRUE(contains(run.output, "exceeds the limit")) << run.output;
    EXPECT_FALSE(fs::exists(folder / "out.png"));
}

TEST(RenderCli, RefusesAnOutputItCannotWriteBeforeRendering) {
    const fs::path folder = outputFolder("bad_output");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    Outcome run = render({scene, "-o", folder / "no-such-folder" / "out.png"}, folder);
    EXPECT_EQ(run.status, 1);
    EXPECT_TRUE(contains(run.output, "does not exist")) << run.output;
    run = render({scene, "-o", folder / "out.exr", "--pixel-format", "uint8"}, folder);
    EXPECT_EQ(run.status, 1);
    EXPECT_TRUE(contains(run.output, "half or float")) << run.output;
}

TEST(RenderCli, BadMeshFilesAreClearErrors) {
    const fs::path folder = outputFolder("bad_mesh");
    std::ofstream(folder / "empty.obj") << "";
    std::ofstream(folder / "corrupt.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n";
    for (const std::string file : {"missing.obj", "empty.obj", "corrupt.ply"}) {
        const fs::path scene = writeScene(folder, "s.json", R"({"version": 1,
          "geometries": {"m": {"type": "mesh", "file": ")" + file + R"("}},
          "cameras": [{"name": "c", "type": "perspective"}],
          "nodes": [{"name": "m", "geometry": "m"}]})");
        const Outcome run = render({scene, "-o", folder / "out.png"}, folder);
        EXPECT_EQ(run.status, 1) << file;
        EXPECT_TRUE(contains(run.output, file)) << run.output;
        EXPECT_TRUE(contains(run.output, "geometries.m")) << run.output;
        EXPECT_FALSE(fs::exists(folder / "out.png"));
    }
}

TEST(RenderCli, ImportWarningsArePrintedAndCountedAndStrictImportRefusesThem) {
    const fs::path folder = outputFolder("import_warnings");
    std::ofstream(folder / "bom.obj", std::ios::binary) << "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    const fs::path scene = writeScene(folder, "s.json", R"({"version": 1, "render": {"width": 8, "height": 8, "spp": 1},
      "geometries": {"m": {"type": "mesh", "file": "bom.obj"}},
      "cameras": [{"name": "c", "type": "perspective"}],
      "nodes": [{"name": "m", "geometry": "m"}]})");
    const Outcome lenient = render({scene, "-o", folder / "out.png"}, folder);
    ASSERT_EQ(lenient.status, 0) << lenient.output;
    EXPECT_TRUE(contains(lenient.output, "render: warning: " + (folder / "bom.obj").string() +
                                             ":1: geometries.m.file: the file starts with a UTF-8 byte order mark; skipped\n"))
        << lenient.output;
    EXPECT_TRUE(contains(lenient.output, ", 1 import warning)\n")) << lenient.output;

    fs::remove(folder / "out.png");
    const Outcome strict = render({scene, "-o", folder / "out.png", "--strict-import"}, folder);
    EXPECT_EQ(strict.status, 1);
    EXPECT_TRUE(contains(strict.output, "line 1: the file starts with a UTF-8 byte order mark (strict import)")) << strict.output;
    EXPECT_FALSE(fs::exists(folder / "out.png"));
}

TEST(RenderCli, InterruptStopsCleanlyWithoutWritingAnImage) {
    const fs::path folder = outputFolder("interrupt");
    const fs::path scene = writeScene(folder, "slow.json", kSlowScene);
    const Outcome run = interruptWhen({scene, "-o", folder / "out.png"}, folder / "log.txt", catchesInterrupts);
    EXPECT_EQ(run.status, 130) << run.output;
    EXPECT_TRUE(contains(run.output, "interrupted")) << run.output;
    EXPECT_EQ(filesIn(folder), std::vector<fs::path>{"slow.json"});  // no image, no temporary
}

// An image from an earlier render at the output path is still there, unchanged, after an
// interrupted render (the new image would only have replaced it by a rename once complete).
TEST(RenderCli, InterruptLeavesAnEarlierImageAtTheOutputIntact) {
    const fs::path folder = outputFolder("interrupt_existing");
    const fs::path scene = writeScene(folder, "slow.json", kSlowScene);
    ASSERT_EQ(render({writeScene(folder, "small.json", kSmallScene), "-o", folder / "out.png", "--quiet"}, folder).status, 0);
    fs::remove(folder / "small.json");
    const std::string before = fileBytes(folder / "out.png");
    const Outcome run = interruptWhen({scene, "-o", folder / "out.png"}, folder / "log.txt", catchesInterrupts);
    EXPECT_EQ(run.status, 130) << run.output;
    EXPECT_TRUE(contains(run.output, "interrupted")) << run.output;
    EXPECT_EQ(filesIn(folder), (std::vector<fs::path>{"out.png", "slow.json"}));  // no temporary beside it
    EXPECT_EQ(fileBytes(folder / "out.png"), before) << "the earlier image was changed";
}

// Ctrl-C during a sequence: the frames finished before it stay, complete; the frame being
// rendered is not written at all (not even in part), nor any later one; the exit status says
// the run was interrupted. The interrupt comes as soon as frame 0 is written.
TEST(RenderCli, InterruptDuringASequenceKeepsTheFinishedFrames) {
    const fs::path folder = outputFolder("interrupt_sequence");
    const fs::path scene = writeScene(folder, "s.json", R"({"version": 1,
      "render": {"width": 64, "height": 48, "spp": 256, "max_depth": 8, "fps": 10},
      "geometries": {"ball": {"type": "sphere", "radius": 1}, "floor": {"type": "quad", "size": [10, 10]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 1, 5], "to": [0, 0, 0]}],
      "environment": {"type": "constant", "radiance": 1},
      "nodes": [{"name": "ball", "geometry": "ball"}, {"name": "floor", "geometry": "floor", "rotate": [-90, 0, 0],
                 "translate": [0, -1, 0]}]})");
    const Outcome run = interruptWhen({scene, "-o", folder / "anim.png", "--frames", "0-7"}, folder / "log.txt",
                                      [&](pid_t) { return fs::exists(folder / "anim.0000.png"); });
    EXPECT_EQ(run.status, 130) << run.output;
    EXPECT_TRUE(contains(run.output, "interrupted")) << run.output;
    // Frames 0 to k - 1, each complete, and nothing else: no part of frame k, no temporary.
    const std::vector<fs::path> files = filesIn(folder);
    ASSERT_GE(files.size(), 2u) << "frame 0 was never written";
    ASSERT_LT(files.size(), 9u) << "the interrupt came after the last frame";
    std::vector<fs::path> expected;
    for (std::size_t frame = 0; frame + 1 < files.size(); ++frame)
        expected.push_back(sequenceFrameName(frame));
    expected.push_back("s.json");
    EXPECT_EQ(files, expected);
    for (std::size_t frame = 0; frame + 1 < files.size(); ++frame) {
        const engine::Image image = engine::readImage(folder / expected[frame]);  // complete: it decodes
        EXPECT_EQ(image.width, 64);
        EXPECT_EQ(image.height, 48);
    }
}

// --threads end to end: the images of one and of two worker threads are the same floats, bit
// for bit (float EXR, so no difference hides under 8-bit quantisation; the files differ only
// in their DateTime). The image spans several tiles in both directions, so the threads share it.
TEST(RenderCli, ThreadCountDoesNotChangeTheFile) {
    const fs::path folder = outputFolder("threads");
    const fs::path scene = writeScene(folder, "s.json", R"({"version": 1,
      "render": {"width": 100, "height": 70, "spp": 8, "max_depth": 6},
      "materials": {"shiny": {"type": "glossy", "albedo": [0.6, 0.3, 0.2], "roughness": 0.3}},
      "geometries": {"ball": {"type": "sphere", "radius": 1}, "floor": {"type": "quad", "size": [10, 10]}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 1, 5], "to": [0, 0, 0]}],
      "environment": {"type": "constant", "radiance": 0.6},
      "lights": [{"type": "sphere", "center": [2, 3, 2], "radius": 0.5, "radiance": 20}],
      "nodes": [{"name": "ball", "geometry": "ball", "material": "shiny"},
                {"name": "floor", "geometry": "floor", "rotate": [-90, 0, 0], "translate": [0, -1, 0]}]})");
    for (const char* threads : {"1", "2"}) {
        const Outcome run = render({scene, "-o", folder / ("t" + std::string(threads) + ".exr"), "--pixel-format", "float",
                                    "--threads", threads, "--quiet"},
                                   folder);
        ASSERT_EQ(run.status, 0) << run.output;
    }
    const engine::Image one = engine::readImage(folder / "t1.exr"), two = engine::readImage(folder / "t2.exr");
    ASSERT_EQ(one.pixels.size(), 100u * 70u * 3u);
    EXPECT_TRUE(std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(float)) == 0)
        << "the image depends on the thread count";
}

TEST(RenderCli, WritesEightAndSixteenBitPngAndFloatExr) {
    const fs::path folder = outputFolder("formats");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    ASSERT_EQ(render({scene, "-o", folder / "shallow.png", "--quiet"}, folder).status, 0);
    ASSERT_EQ(render({scene, "-o", folder / "deep.png", "--pixel-format", "uint16", "--quiet"}, folder).status, 0);
    ASSERT_EQ(render({scene, "-o", folder / "linear.exr", "--pixel-format", "float", "--quiet"}, folder).status, 0);
    const engine::Image shallow = engine::readImage(folder / "shallow.png");
    const engine::Image deep = engine::readImage(folder / "deep.png");
    const engine::Image linear = engine::readImage(folder / "linear.exr");
    ASSERT_EQ(shallow.pixels.size(), linear.pixels.size());
    ASSERT_EQ(deep.pixels.size(), linear.pixels.size());
    // All three hold the same image (the PNGs sRGB-encoded, decoded again by readImage); the
    // 16-bit file is far closer to the float one than 8 bits can be.
    double shallowError = 0.0, deepError = 0.0;
    for (std::size_t i = 0; i < linear.pixels.size(); ++i) {
        const float exact = std::clamp(linear.pixels[i], 0.0f, 1.0f);
        shallowError = std::max(shallowError, double(std::abs(shallow.pixels[i] - exact)));
        deepError = std::max(deepError, double(std::abs(deep.pixels[i] - exact)));
    }
    EXPECT_LT(shallowError, 0.01);
    EXPECT_GT(shallowError, 1e-4);
    EXPECT_LT(deepError, 1e-4);
}

TEST(RenderCli, TilesMergeIntoTheWholeRendersFileAndBadTilesAreRefused) {
    const fs::path folder = outputFolder("tiles");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    ASSERT_EQ(render({scene, "-o", folder / "whole.png", "--quiet"}, folder).status, 0);
    ASSERT_EQ(render({scene, "-o", folder / "top.exr", "--tile", "0/2", "--quiet"}, folder).status, 0);
    ASSERT_EQ(render({scene, "-o", folder / "rest.exr", "--tile-rect", "0,12,32,12", "--quiet"}, folder).status, 0);
    const Outcome merged = render({"--merge", folder / "top.exr", folder / "rest.exr", "-o", folder / "merged.png"}, folder);
    ASSERT_EQ(merged.status, 0) << merged.output;
    EXPECT_TRUE(contains(merged.output, "merged 2 tiles into")) << merged.output;
    EXPECT_EQ(fileBytes(folder / "merged.png"), fileBytes(folder / "whole.png"));

    const Outcome gap = render({"--merge", folder / "top.exr", folder / "lost.exr", "-o", folder / "gap.png"}, folder);
    EXPECT_EQ(gap.status, 1) << gap.output;
    EXPECT_TRUE(contains(gap.output, "lost.exr: missing")) << gap.output;
    EXPECT_TRUE(contains(gap.output, "384 pixels are in no tile")) << gap.output;
    EXPECT_FALSE(fs::exists(folder / "gap.png"));
    const Outcome png = render({scene, "-o", folder / "tile.png", "--tile", "1/2"}, folder);
    EXPECT_EQ(png.status, 1) << png.output;
    EXPECT_TRUE(contains(png.output, "only EXR files hold a tile's place")) << png.output;
    EXPECT_EQ(render({scene, "-o", folder / "t.exr", "--tile", "2/2"}, folder).status, 2);
}

TEST(RenderCli, AKilledCheckpointedRenderResumesToTheUninterruptedImage) {
    const fs::path folder = outputFolder("checkpoint");
    const fs::path scene = writeScene(folder, "s.json", kSmallScene);
    const std::vector<std::string> image = {scene, "--spp", "600", "--pixel-format", "float", "--quiet"};
    const auto with = [&](std::vector<std::string> more) {
        more.insert(more.begin(), image.begin(), image.end());
        return more;
    };
    ASSERT_EQ(render(with({"-o", folder / "reference.exr"}), folder).status, 0);

    const fs::path checkpoint = folder / "out.ckpt";
    const std::vector<std::string> resumable = with({"-o", folder / "out.exr", "--checkpoint", checkpoint, "--checkpoint-every", "5"});
    const pid_t pid = start(resumable, folder / "killed.txt");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(pid, SIGKILL);
    EXPECT_EQ(finish(pid, folder / "killed.txt").status, 128 + SIGKILL);
    ASSERT_TRUE(fs::exists(checkpoint));
    ASSERT_FALSE(fs::exists(folder / "out.exr")) << "the render ended before it was killed";

    const Outcome resumed = render(resumable, folder);
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_TRUE(contains(resumed.output, "resuming from")) << resumed.output;
    EXPECT_FALSE(fs::exists(checkpoint)) << "removed once the image is written";
    EXPECT_EQ(engine::readImage(folder / "out.exr").pixels, engine::readImage(folder / "reference.exr").pixels);

    std::ofstream(checkpoint) << "ENGCKPT\n but then nothing a checkpoint holds";
    const Outcome corrupt = render(resumable, folder);
    EXPECT_EQ(corrupt.status, 1) << corrupt.output;
    EXPECT_TRUE(contains(corrupt.output, "out.ckpt: is a checkpoint of version")) << corrupt.output;
}

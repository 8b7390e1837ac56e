// Baking through the render command: `render SCENE --bake A-B --cache DIR` writes the states,
// `render SCENE --cache DIR` reads them, bit for bit the image a render from the start gives,
// and every damaged or mismatched cache is refused with a message naming the file.

#include "process_support.h"

#include <engine/image.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

namespace {

namespace fs = std::filesystem;
using engine_test::Outcome;

const std::string kChainScene = R"({"version": 1,
  "render": {"width": 40, "height": 30, "spp": 2, "fps": 24},
  "geometries": {"chain": {"type": "test_spring_chain", "masses": 12, "seed": 5}},
  "cameras": [{"name": "c", "type": "perspective", "from": [1.5, -1, 6], "to": [1.5, -1, 0]}],
  "environment": {"type": "constant", "radiance": 0.8},
  "nodes": [{"name": "chain", "geometry": "chain"}]})";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Folder {
    fs::path path;
    fs::path scene;
    fs::path cache;
};

Folder prepare(const std::string& test) {
    Folder folder;
    folder.path = engine_test::freshFolder(SIMULATION_TEST_OUTPUT, test);
    folder.scene = folder.path / "chain.json";
    std::ofstream(folder.scene) << kChainScene;
    folder.cache = folder.path / "cache";
    return folder;
}

Outcome render(const Folder& folder, std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), {folder.scene.string(), "--plugin-path", SPRING_CHAIN_PLUGIN_DIR});
    return engine_test::runProgram(RENDER_BINARY, arguments, folder.path);
}

Outcome bake(const Folder& folder, const std::string& frames = "0-12") {
    return render(folder, {"--bake", frames, "--cache", folder.cache.string()});
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// Renders frame 12 from the cache, expecting an error that contains `message`.
void expectCacheError(const Folder& folder, const std::string& message) {
    const Outcome run = render(folder, {"--frames", "12", "--cache", folder.cache.string(), "-o", (folder.path / "out.png").string()});
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_TRUE(contains(run.output, message)) << "wanted \"" << message << "\" in:\n" << run.output;
    EXPECT_FALSE(fs::exists(folder.path / "out.0012.png"));
}

TEST(SimulationBake, WritesAStateFilePerFrameAndAManifest) {
    const Folder folder = prepare("bake_files");
    const Outcome run = bake(folder, "0-12:4");
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_TRUE(contains(run.output, "baked 4 frames of 1 simulated geometry")) << run.output;
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(folder.cache)) files.push_back(entry.path().filename().string());
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files, (std::vector<std::string>{"chain.0000.state", "chain.0004.state", "chain.0008.state", "chain.0012.state",
                                               "manifest.json"}));
    const std::string manifest = readFile(folder.cache / "manifest.json");
    EXPECT_TRUE(contains(manifest, "\"state_format\": \"test-spring-chain/1\"")) << manifest;
    EXPECT_TRUE(contains(manifest, "\"scene_hash\": \"fnv1a64:")) << manifest;
}

TEST(SimulationBake, ABakedFrameRendersBitForBitAsOneSimulatedFromTheStart) {
    const Folder folder = prepare("bake_equal");
    ASSERT_EQ(bake(folder).status, 0);
    const Outcome cached = render(folder, {"--frames", "12", "--cache", folder.cache.string(), "-o", (folder.path / "cached.png").string(),
                                           "--pixel-format", "uint16"});
    ASSERT_EQ(cached.status, 0) << cached.output;
    EXPECT_TRUE(contains(cached.output, "0 simulation steps, 1 baked states read")) << cached.output;
    const Outcome simulated = render(folder, {"--frames", "12", "-o", (folder.path / "simulated.png").string(), "--pixel-format", "uint16"});
    ASSERT_EQ(simulated.status, 0) << simulated.output;
    EXPECT_TRUE(contains(simulated.output, "120 simulation steps, 0 baked states read")) << simulated.output;
    EXPECT_EQ(engine::readImage(folder.path / "cached.0012.png").pixels, engine::readImage(folder.path / "simulated.0012.png").pixels);
    // The chain moves: frame 0 looks different.
    ASSERT_EQ(render(folder, {"--frames", "0", "-o", (folder.path / "first.png").string(), "--pixel-format", "uint16"}).status, 0);
    EXPECT_NE(engine::readImage(folder.path / "first.0000.png").pixels, engine::readImage(folder.path / "simulated.0012.png").pixels);
}

TEST(SimulationBake, AFrameBetweenBakedOnesStepsOnFromTheOneBefore) {
    const Folder folder = prepare("bake_between");
    ASSERT_EQ(bake(folder, "0-12:4").status, 0);
    const Outcome run = render(folder, {"--frames", "6", "--cache", folder.cache.string(), "-o", (folder.path / "out.png").string()});
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_TRUE(contains(run.output, "20 simulation steps, 1 baked states read")) << run.output;  // from frame 4
}

TEST(SimulationBake, DamagedCacheFilesAreErrorsNamingTheFile) {
    const Folder folder = prepare("bake_damaged");
    ASSERT_EQ(bake(folder).status, 0);
    const fs::path state = folder.cache / "chain.0012.state";
    const std::string good = readFile(state);

    std::string flipped = good;
    flipped[good.size() - 20] ^= 0x5a;  // a payload byte
    writeFile(state, flipped);
    expectCacheError(folder, state.string() + " is corrupt (its checksum does not match)");

    writeFile(state, good.substr(0, good.size() / 2));
    expectCacheError(folder, state.string() + " is truncated");

    writeFile(state, good + "extra");
    expectCacheError(folder, state.string() + " is corrupt");

    writeFile(state, "not a state file at all, but long enough to have a header");
    expectCacheError(folder, state.string() + " is not a simulation state file");

    std::string otherFormat = good;
    otherFormat[16 + std::string("test-spring-chain/").size()] = '9';  // "test-spring-chain/9"
    writeFile(state, otherFormat);
    expectCacheError(folder, state.string() + " holds state format \"test-spring-chain/9\"");

    fs::remove(state);
    expectCacheError(folder, "simulation cache file " + state.string() + " is missing");
}

TEST(SimulationBake, MismatchedOrUnfinishedCachesAreRefused) {
    const Folder folder = prepare("bake_mismatch");
    ASSERT_EQ(bake(folder).status, 0);
    const fs::path manifestPath = folder.cache / "manifest.json";
    const std::string manifest = readFile(manifestPath);

    std::string otherFormat = manifest;
    otherFormat.replace(otherFormat.find("test-spring-chain/1"), 19, "test-spring-chain/0");
    writeFile(manifestPath, otherFormat);
    expectCacheError(folder, "was baked with state format \"test-spring-chain/0\"");

    writeFile(manifestPath, manifest.substr(0, manifest.size() / 2));
    expectCacheError(folder, manifestPath.string() + ": not a valid manifest");

    writeFile(manifestPath, manifest);
    std::ofstream(folder.scene, std::ios::app) << "\n";  // the scene file changed since the bake
    expectCacheError(folder, manifestPath.string() + ": the cache was baked from another version of the scene file");

    fs::remove(manifestPath);
    expectCacheError(folder, manifestPath.string() + " is missing: the bake into " + folder.cache.string() + " did not finish");

    expectCacheError(Folder{folder.path, folder.scene, folder.path / "nowhere"}, "does not exist");
}

TEST(SimulationBake, WrongBakeCommandLinesAreUsageErrors) {
    const Folder folder = prepare("bake_usage");
    for (const std::vector<std::string>& arguments :
         {std::vector<std::string>{"--bake", "0-4"}, {"--bake", "4-0", "--cache", "c"}, {"--bake", "0-4", "--cache", "c", "-o", "x.png"},
          {"--bake", "0-4", "--cache", "c", "--frames", "1"}}) {
        const Outcome run = render(folder, arguments);
        EXPECT_EQ(run.status, 2) << run.output;
        EXPECT_TRUE(contains(run.output, "--bake")) << run.output;
    }
}

TEST(SimulationBake, ASceneWithoutSimulationsHasNothingToBake) {
    Folder folder = prepare("bake_nothing");
    std::ofstream(folder.scene) << R"({"version": 1, "geometries": {"ball": {"type": "sphere", "radius": 1}},
      "cameras": [{"name": "c", "type": "perspective", "from": [0, 0, 5], "to": [0, 0, 0]}],
      "nodes": [{"name": "ball", "geometry": "ball"}]})";
    const Outcome run = engine_test::runProgram(RENDER_BINARY, {folder.scene.string(), "--bake", "0-2", "--cache", folder.cache.string()},
                                                folder.path);
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_TRUE(contains(run.output, "no simulated geometry")) << run.output;
}

}  // namespace

// The pieces of render --tile, --merge and --checkpoint: regions that reproduce the whole
// render's pixels, sample sums that make passes equal one pass, tile bands, merging and its
// refusals, and checkpoint files and their refusals.

#include "checkpoint.h"
#include "options.h"
#include "tiles.h"

#include "render_support.h"

#include <engine/render.h>

#include <gtest/gtest.h>

#include <fstream>

using engine_test::loadSceneText;

namespace {

namespace fs = std::filesystem;

const char* const kScene = R"({"version": 1,
  "render": {"width": 40, "height": 30, "spp": 3, "max_depth": 3},
  "geometries": {"ball": {"type": "sphere", "radius": 0.8}},
  "cameras": [{"name": "c", "type": "perspective", "from": [0, 0.5, 4], "to": [0, 0, 0]}],
  "environment": {"type": "constant", "radiance": 1},
  "lights": [{"type": "point", "position": [2, 3, 3], "intensity": 20}],
  "nodes": [{"name": "ball", "geometry": "ball"}]})";

std::string usageErrorOf(std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), "render");
    try {
        render_cli::parseOptions(arguments);
    } catch (const render_cli::UsageError& e) {
        return e.what();
    }
    return "(no error)";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The pixels of `whole` inside `rect`.
engine::Image crop(const engine::Image& whole, const engine::PixelRect& rect) {
    engine::Image part(rect.width, rect.height, whole.channels);
    for (int y = 0; y < rect.height; ++y)
        for (int x = 0; x < rect.width; ++x)
            std::copy_n(whole.at(rect.x + x, rect.y + y), whole.channels, part.at(x, y));
    return part;
}

// Writes a tile of a 8x6 picture, every channel of every pixel `value`.
fs::path writeTile(const fs::path& folder, const std::string& name, engine::PixelRect rect, float value,
                   const std::string& source = "frame 0", int fullWidth = 8) {
    engine::Image image(rect.width, rect.height, 3);
    image.channelNames = {"R", "G", "B"};
    std::fill(image.pixels.begin(), image.pixels.end(), value);
    engine::WriteOptions options{engine::PixelFormat::Float, false};
    options.originX = rect.x, options.originY = rect.y;
    options.fullWidth = fullWidth, options.fullHeight = 6;
    options.attributes = {{render_cli::kTileSourceAttribute, source}};
    const fs::path path = folder / name;
    engine::writeImage(path, image, options);
    return path;
}

std::string mergeErrorOf(const std::vector<fs::path>& tiles) {
    try {
        render_cli::mergeTiles(tiles);
    } catch (const render_cli::TileMergeError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(RenderFarm, ARegionHasExactlyTheWholeRendersPixels) {
    const auto scene = loadSceneText(kScene, "farm-region");
    engine::Renderer renderer(*scene, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    request.aovs = {engine::Aov::Depth, engine::Aov::Coverage};
    const engine::RenderResult whole = renderer.render(request);
    // A region across the renderer's 32-pixel tiles, not aligned to them.
    request.region = {5, 7, 33, 20};
    const engine::RenderResult part = renderer.render(request);
    ASSERT_EQ(part.color.width, 33);
    ASSERT_EQ(part.color.height, 20);
    EXPECT_EQ(part.color.pixels, crop(whole.color, request.region).pixels);
    for (std::size_t a = 0; a < whole.aovs.size(); ++a)
        EXPECT_EQ(part.aovs[a].second.pixels, crop(whole.aovs[a].second, request.region).pixels) << engine::aovName(whole.aovs[a].first);

    request.region = {30, 0, 11, 5};  // one column too wide
    EXPECT_THROW(renderer.render(request), engine::Error);
}

TEST(RenderFarm, PassesAddedToSampleSumsEqualOnePassBitForBit) {
    const auto scene = loadSceneText(kScene, "farm-sums");
    engine::Renderer renderer(*scene, engine_test::fullRegistry());
    engine::RenderRequest request;
    request.settings = scene->settings;
    request.settings.samplesPerPixel = 5;
    request.aovs = {engine::Aov::Coverage};
    request.region = {3, 4, 20, 10};
    const engine::RenderResult once = renderer.render(request);

    engine::SampleSums sums(20, 10);
    request.sums = &sums;
    engine::RenderResult passes;
    for (int samples : {2, 1, 2}) {
        request.settings.samplesPerPixel = samples;
        request.firstSample = sums.samples;
        passes = renderer.render(request);
    }
    EXPECT_EQ(sums.samples, 5);
    EXPECT_EQ(passes.color.pixels, once.color.pixels);
    EXPECT_EQ(passes.aovs[0].second.pixels, once.aovs[0].second.pixels);  // coverage over all 5 samples

    request.firstSample = 0;  // sums of 5 samples cannot start at sample 0
    EXPECT_THROW(renderer.render(request), engine::Error);
}

TEST(RenderFarm, TileBandsCoverEveryRowOnce) {
    for (int count : {1, 3, 7, 30}) {
        int next = 0;
        for (int index = 0; index < count; ++index) {
            const engine::PixelRect band = render_cli::tileBand({index, count}, 40, 30);
            EXPECT_EQ(band.y, next);
            EXPECT_EQ(band.width, 40);
            EXPECT_GE(band.height, 1);
            next = band.y + band.height;
        }
        EXPECT_EQ(next, 30) << count;
    }
    EXPECT_THROW(render_cli::tileBand({0, 31}, 40, 30), engine::Error);
}

TEST(RenderFarm, BadTileRequestsAreUsageErrors) {
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile", "4/4"}), "--tile: the tile index in '4/4' must be in [0, 3]"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile", "0/0"}), "tile count"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile", "1-4"}), "expected I/N"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile", "1/4x"}), "expected I/N"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile-rect", "0,0,8"}), "expected x,y,width,height"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile-rect", "0,0,0,8"}), "at least 1x1"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile-rect", "-1,0,4,8"}), "must not be negative"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile", "0/2", "--tile-rect", "0,0,4,4"}), "give one"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--tile", "0/2", "--mask", "m.png"}), "drop --mask"));
    EXPECT_TRUE(contains(usageErrorOf({"--merge", "a.exr"}), "--merge needs -o"));
    EXPECT_TRUE(contains(usageErrorOf({"--merge", "-o", "x.png"}), "needs the tile files"));
    EXPECT_TRUE(contains(usageErrorOf({"--merge", "-o", "x.png", "a.exr", "--spp", "4"}), "drop --spp"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--checkpoint-every", "0"}), "--checkpoint-every"));
    EXPECT_TRUE(contains(usageErrorOf({"s.json", "--checkpoint-every", "xs"}), "expected a number"));

    const render_cli::Options merge = render_cli::parseOptions({"render", "--merge", "a.exr", "-o", "x.png", "b.exr"});
    EXPECT_EQ(merge.tiles, (std::vector<fs::path>{"a.exr", "b.exr"}));
    EXPECT_EQ(render_cli::parseCheckpointInterval("30s").seconds, 30.0);
    EXPECT_EQ(render_cli::parseCheckpointInterval("8").passes, 8);
}

TEST(RenderFarm, MergeAssemblesTilesAndListsEveryProblem) {
    const fs::path folder = engine_test::testOutputFolder("farm-merge");
    const fs::path top = writeTile(folder, "top.exr", {0, 0, 8, 2}, 0.25f);
    const fs::path bottom = writeTile(folder, "bottom.exr", {0, 2, 8, 4}, 0.75f);
    const render_cli::MergedImage merged = render_cli::mergeTiles({top, bottom});
    ASSERT_EQ(merged.image.width, 8);
    ASSERT_EQ(merged.image.height, 6);
    EXPECT_EQ(merged.source, "frame 0");
    EXPECT_EQ(merged.image.at(3, 1)[0], 0.25f);
    EXPECT_EQ(merged.image.at(3, 2)[0], 0.75f);

    const std::string missing = mergeErrorOf({top, folder / "gone.exr"});
    EXPECT_TRUE(contains(missing, "gone.exr: missing")) << missing;
    EXPECT_TRUE(contains(missing, "32 pixels are in no tile (within 8x4 at (0, 2))")) << missing;
    const fs::path overlapping = writeTile(folder, "overlap.exr", {2, 1, 3, 3}, 0.5f);
    EXPECT_TRUE(contains(mergeErrorOf({top, bottom, overlapping}), "overlap.exr: overlaps")) << mergeErrorOf({top, bottom, overlapping});
    const fs::path otherFrame = writeTile(folder, "other.exr", {0, 2, 8, 4}, 0.5f, "frame 1");
    EXPECT_TRUE(contains(mergeErrorOf({top, otherFrame}), "other.exr: rendered from 'frame 1', but")) << mergeErrorOf({top, otherFrame});
    const fs::path wider = writeTile(folder, "wider.exr", {0, 2, 8, 4}, 0.5f, "frame 0", 9);
    EXPECT_TRUE(contains(mergeErrorOf({top, wider}), "wider.exr: a tile of a 9x6 picture")) << mergeErrorOf({top, wider});
    std::ofstream(folder / "junk.exr") << "not an image";
    EXPECT_TRUE(contains(mergeErrorOf({top, bottom, folder / "junk.exr"}), "junk.exr")) << mergeErrorOf({top, folder / "junk.exr"});
}

TEST(RenderFarm, CheckpointsReadBackExactlyAndRefuseDamagedOrForeignFiles) {
    const fs::path folder = engine_test::testOutputFolder("farm-checkpoint");
    engine::SampleSums sums(5, 4);
    for (std::size_t i = 0; i < sums.radiance.size(); ++i) sums.radiance[i] = 0.1 * double(i) + 1e-17;
    for (std::size_t i = 0; i < sums.kept.size(); ++i) sums.kept[i] = std::uint32_t(i), sums.covered[i] = std::uint32_t(2 * i);
    sums.samples = 7;
    sums.discarded = 3;
    const fs::path path = folder / "c.ckpt";
    render_cli::writeCheckpoint(path, "frame 2", sums);
    const engine::SampleSums read = render_cli::readCheckpoint(path, "frame 2", 5, 4);
    EXPECT_EQ(read.radiance, sums.radiance);
    EXPECT_EQ(read.kept, sums.kept);
    EXPECT_EQ(read.covered, sums.covered);
    EXPECT_EQ(read.samples, 7);
    EXPECT_EQ(read.discarded, 3u);

    const auto errorOf = [&](const fs::path& file, const std::string& source, int width) -> std::string {
        try {
            render_cli::readCheckpoint(file, source, width, 4);
        } catch (const engine::Error& e) {
            return e.what();
        }
        return "(no error)";
    };
    EXPECT_TRUE(contains(errorOf(path, "frame 3", 5), "holds the samples of another render ('frame 2', not 'frame 3')"));
    EXPECT_TRUE(contains(errorOf(path, "frame 2", 6), "truncated or damaged"));

    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const auto withBytes = [&](const std::string& name, const std::string& content) {
        std::ofstream(folder / name, std::ios::binary) << content;
        return folder / name;
    };
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x10;
    EXPECT_TRUE(contains(errorOf(withBytes("flipped.ckpt", flipped), "frame 2", 5), "its checksum does not match"));
    EXPECT_TRUE(contains(errorOf(withBytes("short.ckpt", bytes.substr(0, bytes.size() - 9)), "frame 2", 5), "truncated"));
    EXPECT_TRUE(contains(errorOf(withBytes("png.ckpt", "\x89PNG\r\n\x1a\n and more bytes"), "frame 2", 5), "is not a render checkpoint"));
    // A source length far beyond the file is refused before anything is allocated.
    std::string huge = bytes;
    huge[12] = '\xff', huge[13] = '\xff', huge[14] = '\xff', huge[15] = '\x7f';
    EXPECT_TRUE(contains(errorOf(withBytes("huge.ckpt", huge), "frame 2", 5), "truncated"));
}

#include "options.h"

#include <gtest/gtest.h>

using render_cli::Options;
using render_cli::parseFrameRange;
using render_cli::parseOptions;
using render_cli::UsageError;

namespace {

Options parse(std::vector<std::string> arguments) {
    arguments.insert(arguments.begin(), "render");
    return parseOptions(arguments);
}

std::string usageErrorOf(std::vector<std::string> arguments) {
    try {
        parse(std::move(arguments));
    } catch (const UsageError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(RenderOptions, ReadsEveryFlag) {
    const Options o = parse({"scene.json", "-o", "out.exr", "--spp", "64", "--width", "320", "--height", "200",
                             "--frames", "2-10:4", "--threads", "3", "--integrator", "whitted", "--aov",
                             "depth,normal", "--mask", "m.png", "--plugin-path", "a:b", "--quiet",
                             "--pixel-format", "float", "--strict-import"});
    EXPECT_EQ(o.scene, "scene.json");
    EXPECT_EQ(o.output, "out.exr");
    EXPECT_EQ(o.samplesPerPixel, 64);
    EXPECT_EQ(o.width, 320);
    EXPECT_EQ(o.height, 200);
    ASSERT_TRUE(o.frames);
    EXPECT_EQ(o.frames->frames(), (std::vector<int>{2, 6, 10}));
    EXPECT_EQ(o.threads, 3);
    EXPECT_EQ(o.integrator, "whitted");
    EXPECT_EQ(o.aovs, (std::vector<engine::Aov>{engine::Aov::Depth, engine::Aov::Normal}));
    EXPECT_EQ(o.mask, std::filesystem::path("m.png"));
    EXPECT_EQ(o.pluginPaths, (std::vector<std::filesystem::path>{"a", "b"}));
    EXPECT_TRUE(o.quiet);
    EXPECT_EQ(o.pixelFormat, engine::PixelFormat::Float);
    EXPECT_TRUE(o.strictImport);
    EXPECT_FALSE(parse({"scene.json"}).strictImport);
}

TEST(RenderOptions, ReadsBakeAndCache) {
    const Options bake = parse({"s.json", "--bake", "0-8:2", "--cache", "sim", "--threads", "2"});
    ASSERT_TRUE(bake.bake);
    EXPECT_EQ(bake.bake->frames(), (std::vector<int>{0, 2, 4, 6, 8}));
    EXPECT_EQ(bake.cache, std::filesystem::path("sim"));
    const Options read = parse({"s.json", "--frames", "3", "--cache", "sim"});
    EXPECT_FALSE(read.bake);
    EXPECT_EQ(read.cache, std::filesystem::path("sim"));
    EXPECT_NE(usageErrorOf({"s.json", "--bake", "0-8"}).find("--bake needs --cache"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--bake", "8-0", "--cache", "c"}).find("--bake: the range 8-0 ends before it starts"),
              std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--bake", "0-8", "--cache", "c", "--spp", "4"}).find("drop --spp"), std::string::npos);
}

TEST(RenderOptions, HelpAndListPluginsNeedNoScene) {
    EXPECT_TRUE(parse({"--help"}).help);
    EXPECT_TRUE(parse({"--version"}).version);
    EXPECT_TRUE(parse({"--list-plugins"}).listPlugins);
}

TEST(RenderOptions, RefusesBadCommandLines) {
    EXPECT_NE(usageErrorOf({}).find("no scene file"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--spp", "0"}).find("--spp: 0 must be in [1, 65536]"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--spp", "-3"}).find("--spp"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--width", "abc"}).find("--width: expected an integer, got 'abc'"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--width", "0"}).find("--width"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--height", "100000"}).find("--height: 100000 must be in [1, 16384]"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--width", "99999999999"}).find("out of range"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--spp"}).find("--spp: missing value"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--bogus"}).find("unknown option --bogus"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "t.json"}).find("more than one scene"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--aov", "depth,colour"}).find("unknown AOV 'colour'"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--pixel-format", "int"}).find("unknown format 'int'"), std::string::npos);
    EXPECT_NE(usageErrorOf({"s.json", "--threads", "0"}).find("--threads"), std::string::npos);
}

TEST(FrameRange, ParsesSingleFramesRangesAndSteps) {
    EXPECT_EQ(parseFrameRange("7").frames(), std::vector<int>{7});
    EXPECT_EQ(parseFrameRange("1-4").frames(), (std::vector<int>{1, 2, 3, 4}));
    EXPECT_EQ(parseFrameRange("0-10:5").frames(), (std::vector<int>{0, 5, 10}));
    EXPECT_EQ(parseFrameRange("1-4:10").frames(), std::vector<int>{1});
    EXPECT_EQ(parseFrameRange("-3--1").frames(), (std::vector<int>{-3, -2, -1}));
}

TEST(FrameRange, RefusesMalformedRanges) {
    EXPECT_THROW(parseFrameRange("5-2"), UsageError);
    EXPECT_THROW(parseFrameRange("1-4:0"), UsageError);
    EXPECT_THROW(parseFrameRange("a-b"), UsageError);
    EXPECT_THROW(parseFrameRange("1-"), UsageError);
    EXPECT_THROW(parseFrameRange(""), UsageError);
    EXPECT_THROW(parseFrameRange("0-2000000000"), UsageError);  // refused before listing frames
}

TEST(FramePath, NumbersFramesWithFourDigits) {
    EXPECT_EQ(render_cli::framePath("out/anim.png", 7), std::filesystem::path("out/anim.0007.png"));
    EXPECT_EQ(render_cli::framePath("anim.exr", 12345), std::filesystem::path("anim.12345.exr"));
    EXPECT_EQ(render_cli::taggedPath("out/a.png", "depth", ".exr"), std::filesystem::path("out/a.depth.exr"));
}

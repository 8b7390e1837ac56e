// The fic command end to end: encode, decode and info, their messages and exit codes.

#include "fic_test_support.h"
#include "process_support.h"

#include <fic/colour.h>

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

using RunResult = engine_test::Outcome;

std::vector<RunResult> runAll(const std::vector<std::string>& argumentLists) { return engine_test::runTogether(FIC_BINARY, argumentLists); }

RunResult run(const std::string& arguments) { return engine_test::runOnce(FIC_BINARY, arguments); }

std::string path(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// The number between `before` and `after` in `text` ("PSNR 31.2 dB"), if the text has one
// there. (Not std::regex: GCC 12 warns falsely inside it under the sanitizers' -O2 build.)
std::optional<double> numberBetween(const std::string& text, const std::string& before, const std::string& after) {
    const std::size_t start = text.find(before);
    if (start == std::string::npos) return std::nullopt;
    const std::size_t first = start + before.size();
    const std::size_t end = text.find_first_not_of("0123456789.", first);
    if (end == first || end == std::string::npos || text.compare(end, after.size(), after) != 0) return std::nullopt;
    return std::stod(text.substr(first, end - first));
}

TEST(FicCli, EncodesDecodesAndDescribesAFile) {
    const std::filesystem::path fic = fic_test::outputFolder() / "cli-camera.fic";
    const std::filesystem::path png = fic_test::outputFolder() / "cli-camera.png";
    const RunResult encode = run("encode " + path(fic_test::imagePath("camera_256.png")) + " -o " + path(fic) + " --ratio 10");
    ASSERT_EQ(encode.status, 0) << encode.output;
    EXPECT_LE(std::filesystem::file_size(fic), std::uintmax_t(256 * 256 / 10));
    const std::optional<double> reported = numberBetween(encode.output, "PSNR ", " dB");
    ASSERT_TRUE(reported) << encode.output;

    const RunResult decode = run("decode " + path(fic) + " -o " + path(png));
    ASSERT_EQ(decode.status, 0) << decode.output;
    EXPECT_TRUE(numberBetween(decode.output, "256x256, ", " iterations")) << decode.output;
    const engine::Image decoded = engine::readDataImage(png);
    ASSERT_EQ(decoded.channels, 1);
    const double measured = fic::psnr(fic::channelPlanes(fic_test::loadImage("camera_256.png"))[0], fic::channelPlanes(decoded)[0]);
    EXPECT_NEAR(measured, *reported, 0.1);  // the PNG holds the decoded 8-bit levels

    const RunResult info = run("info " + path(fic));
    ASSERT_EQ(info.status, 0) << info.output;
    EXPECT_NE(info.output.find("256x256"), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("grey"), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("ranges"), std::string::npos) << info.output;
}

TEST(FicCli, DecodesAtAScaleOrAWidth) {
    const std::filesystem::path fic = fic_test::outputFolder() / "cli-coffee.fic";
    ASSERT_EQ(run("encode " + path(fic_test::imagePath("coffee_256.png")) + " -o " + path(fic) + " --tolerance 10 --quiet").status, 0);
    const std::filesystem::path twice = fic_test::outputFolder() / "cli-coffee-2x.png";
    const RunResult scaled = run("decode " + path(fic) + " -o " + path(twice) + " --scale 2 --iterations 8");
    ASSERT_EQ(scaled.status, 0) << scaled.output;
    EXPECT_EQ(engine::readDataImage(twice).width, 512);
    const std::filesystem::path wide = fic_test::outputFolder() / "cli-coffee-w300.png";
    ASSERT_EQ(run("decode " + path(fic) + " -o " + path(wide) + " --width 300 --quiet").status, 0);
    const engine::Image w300 = engine::readDataImage(wide);
    EXPECT_EQ(w300.width, 300);
    EXPECT_EQ(w300.height, 300);
}

TEST(FicCli, WrongCommandLinesExitWithTwo) {
    const std::string image = path(fic_test::imagePath("camera_256.png"));
    const std::string out = path(fic_test::outputFolder() / "unused.fic");
    const std::pair<std::string, std::string> cases[] = {
        {"", "no command"},
        {"compress " + image, "unknown command \"compress\""},
        {"encode " + image, "no output file"},
        {"encode " + image + " -o " + out + " --ratio x", "--ratio: expected a number"},
        {"encode " + image + " -o " + out + " --ratio -3", "--ratio: must be positive"},
        {"encode " + image + " -o " + out + " --ratio 8 --psnr 30", "one of --ratio, --psnr and --tolerance"},
        {"encode " + image + " -o " + out + " --min-range 2", "--min-range: expected a whole number in 4..64"},
        {"encode " + image + " -o " + out + " --max-range 12", "--max-range: 12 is not a power of two"},
        {"encode " + image + " -o " + out + " --frobnicate 1", "unknown option \"--frobnicate\""},
        {"decode x.fic -o y.png --scale 0", "--scale: must be positive"},
        {"decode x.fic -o y.png --scale 2 --width 9", "one of --scale and --width"},
        {"decode x.fic -o y.png --iterations 0", "--iterations: expected a whole number in 1..1000"},
    };
    std::vector<std::string> arguments;
    for (const auto& c : cases) arguments.push_back(c.first);
    const std::vector<RunResult> results = runAll(arguments);
    for (std::size_t i = 0; i < results.size(); ++i) {
        EXPECT_EQ(results[i].status, 2) << arguments[i] << "\n" << results[i].output;
        EXPECT_NE(results[i].output.find(cases[i].second), std::string::npos) << arguments[i] << "\n" << results[i].output;
    }
}

TEST(FicCli, BadFilesExitWithOneAndSayWhy) {
    const std::filesystem::path notFic = fic_test::outputFolder() / "cli-not-a.fic";
    std::ofstream(notFic) << "hello, I am text";
    const RunResult info = run("info " + path(notFic));
    EXPECT_EQ(info.status, 1) << info.output;
    EXPECT_NE(info.output.find("not a .fic file"), std::string::npos) << info.output;
    const RunResult decode = run("decode " + path(notFic) + " -o " + path(fic_test::outputFolder() / "never.png"));
    EXPECT_EQ(decode.status, 1) << decode.output;
    EXPECT_FALSE(std::filesystem::exists(fic_test::outputFolder() / "never.png"));
    const RunResult missing = run("encode " + path(fic_test::outputFolder() / "missing.png") + " -o " + path(notFic));
    EXPECT_EQ(missing.status, 1) << missing.output;
    EXPECT_NE(missing.output.find("file not found"), std::string::npos) << missing.output;
    const RunResult badOutput = run("decode x.fic -o " + path(fic_test::outputFolder() / "no-such-folder" / "out.png"));
    EXPECT_EQ(badOutput.status, 1) << badOutput.output;
    EXPECT_NE(badOutput.output.find("does not exist"), std::string::npos) << badOutput.output;
}

}  // namespace

#pragma once

// Shared by the anim2d tests: the test images, a fresh folder per test and files written
// from strings.

#include <engine/error.h>
#include <engine/image.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace anim2dtest {

inline engine::Image testImage(const std::string& name) { return engine::readImage(std::filesystem::path(ANIM2D_TEST_IMAGES) / name); }

// An empty folder under the build tree named after the running test.
inline std::filesystem::path testFolder() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::filesystem::path folder = std::filesystem::path(ANIM2D_TEST_OUTPUT) / (std::string(test->test_suite_name()) + "." + test->name());
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    return folder;
}

inline std::filesystem::path writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
    return path;
}

// The message of the engine::Error that `action` throws, or a failure if it throws none.
template <class Action>
std::string errorOf(const Action& action) {
    try {
        action();
    } catch (const engine::Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return {};
}

// A width x height image of `channels` channels whose every pixel is value(x, y, channel).
template <class Value>
engine::Image makeImage(int width, int height, int channels, const Value& value) {
    engine::Image image(width, height, channels);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c) image.at(x, y)[c] = value(x, y, c);
    return image;
}

}  // namespace anim2dtest

#pragma once

// Shared by the fic tests: the test images and an output folder.

#include <fic/encoder.h>

#include <engine/image.h>

#include <filesystem>
#include <string>

namespace fic_test {

inline std::filesystem::path imagePath(const std::string& name) { return std::filesystem::path(FIC_TEST_IMAGES) / name; }

inline engine::Image loadImage(const std::string& name) { return engine::readDataImage(imagePath(name)); }

inline std::filesystem::path outputFolder() {
    const std::filesystem::path folder(FIC_TEST_OUTPUT);
    std::filesystem::create_directories(folder);
    return folder;
}

// A quick encode: Fisher's tolerance rule.
inline fic::EncodeResult encodeWithTolerance(const engine::Image& image, double tolerance) {
    fic::EncodeOptions options;
    options.target = fic::Target::Tolerance;
    options.value = tolerance;
    return fic::encode(image, options);
}

}  // namespace fic_test

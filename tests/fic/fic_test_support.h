#pragma once

// Shared by the fic tests: the test images and an output folder.

#include <fic/encoder.h>

#include <engine/image.h>

#include <filesystem>
#include <string>

namespace fic_test {

inline std::filesystem::path imagePath(const std::string& name) { return std::filesystem::path(FIC_TEST_IMAGES) / name; }

inline engine::Image loadImage(const std::string& name) { return engine::readDataImage(imagePath(name)); }

// The test images are grey: a colour one made from one of them, each channel different.
inline engine::Image colourImage(const std::string& name) {
    const engine::Image grey = loadImage(name);
    engine::Image colour(grey.width, grey.height, 3);
    for (int y = 0; y < grey.height; ++y)
        for (int x = 0; x < grey.width; ++x) {
            const float v = grey.at(x, y)[0];
            colour.at(x, y)[0] = v;
            colour.at(x, y)[1] = 0.6f * v + 0.2f * float(x) / float(grey.width);
            colour.at(x, y)[2] = 1.0f - v;
        }
    return colour;
}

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

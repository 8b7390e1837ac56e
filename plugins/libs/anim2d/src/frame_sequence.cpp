// Numbered image sequences.

#include <anim2d/frame_sequence.h>
#include <anim2d/limits.h>

#include <engine/error.h>
#include <engine/image.h>

#include <algorithm>
#include <cctype>
#include <string>

namespace anim2d {

std::filesystem::path framePath(const std::filesystem::path& pattern, int frame) {
    const std::string name = pattern.filename().string();
    const std::size_t last = name.find_last_of('#');
    if (last == std::string::npos) return pattern;
    std::size_t first = last;
    while (first > 0 && name[first - 1] == '#') --first;
    std::string number = std::to_string(frame);
    const std::size_t width = last - first + 1;
    if (number.size() < width) number.insert(0, width - number.size(), '0');
    return pattern.parent_path() / (name.substr(0, first) + number + name.substr(last + 1));
}

namespace {

void checkFrameCount(int count) {
    if (count < 1 || count > kMaxFrames)
        throw engine::Error(std::to_string(count) + " frames: between 1 and " + std::to_string(kMaxFrames) + " are allowed");
}

}  // namespace

void writeFrameSequence(const std::filesystem::path& pattern, int count, const engine::WriteOptions& options,
                        const std::function<engine::Image(int frame)>& render) {
    checkFrameCount(count);
    if (count > 1 && pattern.filename().string().find('#') == std::string::npos)
        throw engine::Error(pattern.string() + ": " + std::to_string(count) + " frames need a run of '#' in the name for the frame number");
    engine::checkImageOutput(framePath(pattern, 0), options);
    for (int frame = 0; frame < count; ++frame) engine::writeImage(framePath(pattern, frame), render(frame), options);
}

bool isAnimationFile(const std::filesystem::path& output) {
    std::string extension = output.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return extension == ".gif";
}

void writeFrames(const std::filesystem::path& output, int count, double framesPerSecond, const engine::WriteOptions& options,
                 const std::function<engine::Image(int frame)>& render) {
    if (!isAnimationFile(output)) return writeFrameSequence(output, count, options, render);
    checkFrameCount(count);
    engine::writeAnimation(output, count, framesPerSecond, render, options);
}

}  // namespace anim2d

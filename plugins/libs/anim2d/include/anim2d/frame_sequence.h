#pragma once

// Numbered image sequences ("walk_####.png" names frame 7 "walk_0007.png"), or one animated
// image file (walk.gif).

#include <engine/image.h>

#include <filesystem>
#include <functional>

namespace anim2d {

// The pattern with its last run of '#' replaced by the frame number, zero-padded to the run's
// length; a pattern without '#' is returned as it is.
std::filesystem::path framePath(const std::filesystem::path& pattern, int frame);

// Writes frames [0, count) of render() to framePath(pattern, i) with `options`, each
// atomically, through OpenImageIO. Throws engine::Error before rendering anything if count is not in
// [1, kMaxFrames], the pattern has no '#' for several frames, or no image can be written
// there.
void writeFrameSequence(const std::filesystem::path& pattern, int count, const engine::WriteOptions& options,
                        const std::function<engine::Image(int frame)>& render);

// True if `output` names one animated image file (a .gif, whatever '#' it holds) rather than
// a pattern of numbered images.
bool isAnimationFile(const std::filesystem::path& output);

// Writes frames [0, count) of render(): to one animated file at framesPerSecond if
// isAnimationFile(output) (engine::writeAnimation), else as writeFrameSequence does. Throws
// engine::Error before rendering anything if count is not in [1, kMaxFrames] or the output
// or frame rate cannot be written.
void writeFrames(const std::filesystem::path& output, int count, double framesPerSecond, const engine::WriteOptions& options,
                 const std::function<engine::Image(int frame)>& render);

}  // namespace anim2d

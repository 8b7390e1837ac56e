#pragma once

// render --checkpoint FILE: the sample sums of an unfinished render, saved now and then so
// that a render killed (a farm node lost, a job pre-empted) and started again with the same
// arguments continues from them and ends with the image an uninterrupted render makes.

#include <engine/render.h>

#include <filesystem>
#include <string>

namespace render_cli {

// Writes `sums` atomically (engine::writeAtomically), tagged with `source`: what they are
// samples of (scene contents, frame, settings, region), checked when they are read back.
void writeCheckpoint(const std::filesystem::path& path, const std::string& source, const engine::SampleSums& sums);

// Reads a checkpoint of `source` with sums of width x height. Throws engine::Error naming the
// file if it is not a checkpoint, is truncated or damaged (its checksum), or holds the samples
// of another render; sizes are checked against the file's size before anything is allocated.
engine::SampleSums readCheckpoint(const std::filesystem::path& path, const std::string& source, int width, int height);

}  // namespace render_cli

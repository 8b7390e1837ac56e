#pragma once

// Reading the generator's keys from a scene object (shared by the plugin and terrain-gen, so
// that both check them the same way and name the key in every error).

#include <terrain/heightfield.h>

#include <engine/properties.h>

#include <filesystem>
#include <optional>

namespace terrain {

// "seed": a whole number in [0, 2^53] (default 1), the most a JSON number holds exactly.
std::uint64_t readSeed(const engine::Properties& properties);

// The generator keys: size | exponent, H, d, seed, boundary, method, threads, and for the
// noise methods frequency, lacunarity, octaves (and offset, gain for "ridged").
FractalParams readFractalParams(const engine::Properties& properties);

// A height field as a scene describes it: the generator, an optional base map and sea level.
struct HeightFieldConfig {
    FractalParams fractal;
    std::optional<std::filesystem::path> baseFile;  // "base": {"file", "scale"}
    float baseScale = 1.0f;
    std::optional<float> seaLevel;
};
HeightFieldConfig readHeightFieldConfig(const engine::Properties& properties);

// Generates the configured grid (reads the base map). Errors in the base file are SceneErrors
// at "base.file".
HeightGrid buildHeightGrid(const HeightFieldConfig& config, const engine::Properties& properties);

}  // namespace terrain

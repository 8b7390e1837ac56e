#include <terrain/terrain_params.h>

#include <engine/image.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace terrain {

namespace {

std::string megabytes(std::size_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.0f MB", double(bytes) / 1e6);
    return text;
}

std::string memoryLimitText() {
    return "the limit is exponent " + std::to_string(kMaxExponent) + " (size " +
           std::to_string(sizeForExponent(kMaxExponent)) + ", " + megabytes(heightBytes(kMaxExponent)) + " of heights)";
}

int readExponent(const engine::Properties& properties) {
    const bool hasSize = properties.has("size"), hasExponent = properties.has("exponent");
    if (hasSize && hasExponent) throw properties.error("exponent", "give either \"size\" or \"exponent\", not both");
    if (hasExponent) {
        const int exponent = properties.getRequired<int>("exponent");
        if (exponent < kMinExponent)
            throw properties.error("exponent", "must be >= " + std::to_string(kMinExponent) + " (size 2^n + 1 >= 3)");
        if (exponent > kMaxExponent)
            throw properties.error("exponent", "a grid of exponent " + std::to_string(exponent) + " would exceed the memory limit: " +
                                                   memoryLimitText());
        return exponent;
    }
    if (!hasSize) return 6;  // the notes' 64 x 64 cells
    const double size = properties.getRequired<double>("size");
    if (size != std::floor(size) || size < 3.0)
        throw properties.error("size", "must be a whole number 2^n + 1 >= 3 (e.g. 65, 257, 4097)");
    if (size > double(sizeForExponent(kMaxExponent))) {
        const double bytes = size * size * sizeof(float);
        throw properties.error("size", "a grid of " + std::to_string((long long)size) + "^2 heights (" + megabytes(std::size_t(bytes)) +
                                           ") would exceed the memory limit: " + memoryLimitText());
    }
    const int exponent = exponentForSize((long long)size);
    if (exponent < 0) {
        // Name the two sizes around the one given: sizes are never rounded silently.
        int below = kMinExponent;
        while (sizeForExponent(below + 1) < size) ++below;
        throw properties.error("size", "must be 2^n + 1 (diamond-square halves the grid at every stage); " +
                                           std::to_string((long long)size) + " lies between " +
                                           std::to_string(sizeForExponent(below)) + " and " +
                                           std::to_string(sizeForExponent(below + 1)));
    }
    return exponent;
}

}  // namespace

std::uint64_t readSeed(const engine::Properties& properties) {
    const double seed = properties.get<double>("seed", 1.0, engine::Range{0.0, 9007199254740992.0});
    if (seed != std::floor(seed)) throw properties.error("seed", "must be a whole number");
    return std::uint64_t(seed);
}

FractalParams readFractalParams(const engine::Properties& properties) {
    FractalParams params;
    params.exponent = readExponent(properties);
    params.H = properties.get<double>("H", params.H, engine::Range::positive());
    params.d = properties.get<double>("d", params.d, engine::Range::nonNegative());
    params.seed = readSeed(properties);
    params.boundary = properties.getEnum("boundary", "edge", {"edge", "wrap"}) == "wrap" ? Boundary::Wrap : Boundary::Edge;
    const std::string method = properties.getEnum("method", "diamond-square", {"diamond-square", "fbm", "ridged"});
    params.method = method == "fbm" ? Method::Fbm : method == "ridged" ? Method::Ridged : Method::DiamondSquare;
    params.threads = properties.get<int>("threads", 0, engine::Range{0, 1024});
    if (params.method != Method::DiamondSquare) {
        params.frequency = properties.get<int>("frequency", params.frequency, engine::Range{1, 1 << 20});
        params.lacunarity = properties.get<double>("lacunarity", params.lacunarity, engine::Range{1.0, 16.0, true});
        params.octaves = properties.get<int>("octaves", params.octaves, engine::Range{0, 30});
        if (params.boundary == Boundary::Wrap && params.lacunarity != std::floor(params.lacunarity))
            throw properties.error("lacunarity", "must be a whole number when \"boundary\" is \"wrap\" (every octave must tile)");
        if (params.method == Method::Ridged) {
            params.offset = properties.get<double>("offset", params.offset, engine::Range{0.0, 10.0});
            params.gain = properties.get<double>("gain", params.gain, engine::Range{0.0, 100.0});
        }
    }
    return params;
}

HeightFieldConfig readHeightFieldConfig(const engine::Properties& properties) {
    HeightFieldConfig config;
    config.fractal = readFractalParams(properties);
    if (const std::optional<engine::Properties> base = properties.getOptionalObject("base")) {
        config.baseFile = base->getPath("file");
        config.baseScale = base->get<float>("scale", 1.0f);
    }
    config.seaLevel = properties.getOptional<float>("sea_level");
    return config;
}

HeightGrid buildHeightGrid(const HeightFieldConfig& config, const engine::Properties& properties) {
    HeightGrid grid = generate(config.fractal);
    if (config.baseFile) {
        engine::Image image;
        try {
            image = engine::readDataImage(*config.baseFile);
        } catch (const engine::Error& e) {
            throw properties.getObject("base").error("file", e.what());
        }
        if (image.width < 2 || image.height < 2 || image.channels < 1)
            throw properties.getObject("base").error("file", config.baseFile->string() + ": a base map needs at least 2 x 2 pixels");
        // A NaN or infinite height (float files can hold them) would spread through the
        // resampling into the whole grid and the BVH.
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                if (!std::isfinite(image.at(x, y)[0]))
                    throw properties.getObject("base").error(
                        "file", config.baseFile->string() + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                    ") is not a finite number");
        // The first channel: grey height maps have one, RGB exports repeat it.
        addBase(grid, image.pixels.data(), image.width, image.height, image.channels, config.baseScale);
    }
    if (config.seaLevel) clampToSeaLevel(grid, *config.seaLevel);
    return grid;
}

}  // namespace terrain

#include "tiles.h"

#include "options.h"

#include <algorithm>
#include <charconv>

namespace render_cli {

namespace {

// Integers separated by `separator`, exactly `count` of them.
std::vector<int> parseIntegers(const std::string& text, char separator, std::size_t count, const std::string& flag,
                               const std::string& form) {
    std::vector<int> values;
    const char* cursor = text.data();
    const char* end = text.data() + text.size();
    while (true) {
        int value = 0;
        const auto [next, error] = std::from_chars(cursor, end, value);
        if (error != std::errc()) break;
        values.push_back(value);
        cursor = next;
        if (cursor == end || *cursor != separator) break;
        ++cursor;
    }
    if (cursor != end || values.size() != count) throw UsageError(flag + ": expected " + form + ", got '" + text + "'");
    return values;
}

std::string describe(const engine::PixelRect& r) {
    return std::to_string(r.width) + "x" + std::to_string(r.height) + " at (" + std::to_string(r.x) + ", " + std::to_string(r.y) + ")";
}

std::string attribute(const engine::ImageTile& tile, const std::string& name) {
    for (const auto& [key, value] : tile.attributes)
        if (key == name) return value;
    return {};
}

std::string joinLines(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& line : lines) text += (text.empty() ? "" : "\n") + line;
    return text;
}

}  // namespace

TileMergeError::TileMergeError(std::vector<std::string> problems)
    : engine::Error(joinLines(problems)), problems_(std::move(problems)) {}

TileIndex parseTileIndex(const std::string& text, const std::string& flag) {
    const std::vector<int> values = parseIntegers(text, '/', 2, flag, "I/N (tile I of N, from 0)");
    constexpr int kMaxTiles = 1 << 16;
    if (values[1] < 1 || values[1] > kMaxTiles)
        throw UsageError(flag + ": the tile count in '" + text + "' must be in [1, " + std::to_string(kMaxTiles) + "]");
    if (values[0] < 0 || values[0] >= values[1])
        throw UsageError(flag + ": the tile index in '" + text + "' must be in [0, " + std::to_string(values[1] - 1) + "]");
    return {values[0], values[1]};
}

engine::PixelRect parseTileRect(const std::string& text, const std::string& flag) {
    const std::vector<int> v = parseIntegers(text, ',', 4, flag, "x,y,width,height");
    if (v[0] < 0 || v[1] < 0) throw UsageError(flag + ": the corner in '" + text + "' must not be negative");
    if (v[2] < 1 || v[3] < 1) throw UsageError(flag + ": the size in '" + text + "' must be at least 1x1");
    return {v[0], v[1], v[2], v[3]};
}

engine::PixelRect tileBand(TileIndex tile, int width, int height) {
    if (tile.count > height)
        throw engine::Error("--tile: " + std::to_string(tile.count) + " tiles of whole rows need at least as many rows, and the image has " +
                            std::to_string(height));
    const auto row = [&](int index) { return int(std::int64_t(index) * height / tile.count); };
    return {0, row(tile.index), width, row(tile.index + 1) - row(tile.index)};
}

MergedImage mergeTiles(const std::vector<std::filesystem::path>& paths) {
    std::vector<std::string> problems;
    std::vector<std::pair<std::filesystem::path, engine::ImageTile>> tiles;
    for (const std::filesystem::path& path : paths) {
        if (!std::filesystem::exists(path)) {
            problems.push_back(path.string() + ": missing");
            continue;
        }
        try {
            tiles.emplace_back(path, engine::readImageTile(path, {kTileSourceAttribute}));
        } catch (const engine::Error& e) {
            problems.push_back(e.what());
        }
    }
    if (tiles.empty()) {
        problems.push_back("no tile to merge");
        throw TileMergeError(problems);
    }

    // Every tile is compared with the first one read.
    const auto& [firstPath, first] = tiles.front();
    const std::string source = attribute(first, kTileSourceAttribute);
    const int width = first.fullWidth, height = first.fullHeight;
    MergedImage merged{engine::Image(width, height, first.image.channels), source};
    merged.image.channelNames = first.image.channelNames;
    // Which tile wrote each pixel (-1: none yet), to report overlaps and gaps.
    std::vector<int> owner(std::size_t(width) * std::size_t(height), -1);

    for (std::size_t t = 0; t < tiles.size(); ++t) {
        const auto& [path, tile] = tiles[t];
        const std::string name = path.string();
        if (tile.fullWidth != width || tile.fullHeight != height) {
            problems.push_back(name + ": a tile of a " + std::to_string(tile.fullWidth) + "x" + std::to_string(tile.fullHeight) +
                               " picture, but " + firstPath.string() + " is of a " + std::to_string(width) + "x" +
                               std::to_string(height) + " one");
            continue;
        }
        if (tile.image.channelNames != first.image.channelNames) {
            problems.push_back(name + ": other channels than " + firstPath.string());
            continue;
        }
        if (attribute(tile, kTileSourceAttribute) != source) {
            problems.push_back(name + ": rendered from '" + attribute(tile, kTileSourceAttribute) + "', but " + firstPath.string() +
                               " from '" + source + "' (another scene, frame or settings)");
            continue;
        }
        const engine::PixelRect& w = tile.window;
        if (w.x < 0 || w.y < 0 || w.x > width - w.width || w.y > height - w.height) {
            problems.push_back(name + ": its pixels, " + describe(w) + ", are not all inside the picture");
            continue;
        }
        int overlapped = -1;
        for (int y = 0; y < w.height; ++y)
            for (int x = 0; x < w.width; ++x) {
                int& pixelOwner = owner[std::size_t(w.y + y) * std::size_t(width) + std::size_t(w.x + x)];
                if (pixelOwner >= 0 && overlapped < 0) overlapped = pixelOwner;
                pixelOwner = int(t);
                std::copy_n(tile.image.at(x, y), tile.image.channels, merged.image.at(w.x + x, w.y + y));
            }
        if (overlapped >= 0)
            problems.push_back(name + ": overlaps " + tiles[std::size_t(overlapped)].first.string() + " (" + describe(w) + " and " +
                               describe(tiles[std::size_t(overlapped)].second.window) + ")");
    }

    engine::PixelRect gap{width, height, 0, 0};  // the bounding box of the uncovered pixels, as corners
    std::size_t uncovered = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (owner[std::size_t(y) * std::size_t(width) + std::size_t(x)] < 0) {
                ++uncovered;
                gap = {std::min(gap.x, x), std::min(gap.y, y), std::max(gap.width, x + 1), std::max(gap.height, y + 1)};
            }
    if (uncovered > 0)
        problems.push_back(std::to_string(uncovered) + " pixels are in no tile (within " +
                           describe({gap.x, gap.y, gap.width - gap.x, gap.height - gap.y}) + "): a tile is missing");
    if (!problems.empty()) throw TileMergeError(problems);
    return merged;
}

}  // namespace render_cli

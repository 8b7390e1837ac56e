#pragma once

// Tiles of one image for a render farm: which pixels a tile holds (render --tile I/N,
// --tile-rect), and putting the tile files back together (render --merge).

#include <engine/error.h>
#include <engine/image.h>

#include <filesystem>
#include <string>
#include <vector>

namespace render_cli {

// The header attribute naming what a tile is a part of (scene contents, frame, settings):
// tiles that disagree on it belong to different images and are never merged.
inline constexpr char kTileSourceAttribute[] = "engine:render";

// --tile I/N: 0 <= I < N.
struct TileIndex {
    int index = 0;
    int count = 1;
};
// "I/N"; throws UsageError naming `flag`.
TileIndex parseTileIndex(const std::string& text, const std::string& flag = "--tile");
// "x,y,w,h" with x, y >= 0 and w, h >= 1; throws UsageError naming `flag`.
engine::PixelRect parseTileRect(const std::string& text, const std::string& flag = "--tile-rect");

// Tile I of N: rows [I H / N, (I + 1) H / N) of a W x H image, whole rows so that a tile's
// pixels are contiguous in memory and any N up to H works. Throws engine::Error if N > H.
engine::PixelRect tileBand(TileIndex tile, int width, int height);

// What merging found wrong with a set of tiles: every problem, one per line.
class TileMergeError : public engine::Error {
public:
    explicit TileMergeError(std::vector<std::string> problems);
    const std::vector<std::string>& problems() const { return problems_; }

private:
    std::vector<std::string> problems_;
};

struct MergedImage {
    engine::Image image;
    std::string source;  // the tiles' kTileSourceAttribute
};

// Reads every tile and assembles the picture. Throws TileMergeError listing all that is wrong
// at once: missing or unreadable files, tiles of another picture size, channels or source,
// tiles that overlap, and pixels no tile covers.
MergedImage mergeTiles(const std::vector<std::filesystem::path>& tiles);

}  // namespace render_cli

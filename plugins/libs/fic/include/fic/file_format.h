#pragma once

// The .fic file (docs/fic.md): a 24-byte header, the arithmetic-coded maps, a CRC-32.
//
//   offset  size  field
//   0       4     magic 0x89 'F' 'I' 'C'
//   4       2     version (kFormatVersion), little endian like every field
//   6       1     colour model (0 grey, 1 YCbCr 4:2:0)
//   7       1     smallest range, log2 (2..6)
//   8       1     largest range, log2 (smallest..6)
//   9       1     domain step shift (0..3)
//   10      1     brightness step (1..16)
//   11      1     reserved, 0
//   12      4     width  (1..engine::kMaxImageSide)
//   16      4     height (1..engine::kMaxImageSide), width * height <= engine::kMaxImagePixels
//   20      4     payload size in bytes
//   24      n     payload
//   24 + n  4     CRC-32 (IEEE 802.3) of every byte before it

#include <fic/ifs.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <engine/error.h>

namespace fic {

inline constexpr std::uint16_t kFormatVersion = 1;
inline constexpr std::size_t kHeaderBytes = 24;
inline constexpr std::size_t kChecksumBytes = 4;

// A file that is not a valid .fic file; the message says what is wrong.
class FormatError : public engine::Error {
public:
    using engine::Error::Error;
};

std::vector<std::uint8_t> serialize(const EncodedImage& image);
// Throws FormatError (message prefixed with `name`) for anything but a valid file.
EncodedImage parse(const std::vector<std::uint8_t>& bytes, const std::string& name = "fic data");

// Whole files. readFile refuses files larger than kMaxFileBytes before reading them.
inline constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(1) << 30;
EncodedImage readFile(const std::filesystem::path& path);
void writeFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes);  // atomically

// What `fic info` prints: the header fields, without decoding.
struct FileInfo {
    std::uint16_t version = 0;
    ColourModel colour = ColourModel::Grey;
    CodingParameters parameters;
    int width = 0, height = 0;
    std::size_t payloadBytes = 0;
    std::size_t fileBytes = 0;
};
FileInfo parseInfo(const std::vector<std::uint8_t>& bytes, const std::string& name = "fic data");

}  // namespace fic

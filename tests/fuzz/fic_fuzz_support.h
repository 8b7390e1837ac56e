#pragma once

// The .fic targets' inputs: a header, maps and a CRC-32 (docs/fic.md). Random mutations
// almost never keep the payload size and the checksum right, and would stop at those two
// checks, so the targets first make both agree with the bytes they got ("forged", as the
// parser's comment calls such files) and fuzz what lies behind them.

#include "fuzz_support.h"

#include <fic/file_format.h>

#include "crc32.h"

#include <vector>

namespace engine_fuzz {

inline std::vector<std::uint8_t> forgedFic(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> bytes(data, data + size);
    if (bytes.size() < fic::kHeaderBytes + fic::kChecksumBytes) return bytes;
    const auto put32 = [&](std::size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) bytes[at + std::size_t(i)] = std::uint8_t(v >> (8 * i));
    };
    put32(20, std::uint32_t(bytes.size() - fic::kHeaderBytes - fic::kChecksumBytes));
    put32(bytes.size() - fic::kChecksumBytes, fic::crc32(bytes.data(), bytes.size() - fic::kChecksumBytes));
    return bytes;
}

// Decoding runs the maps over every pixel for up to 50 iterations: images larger than this
// are parsed but not decoded, or a fuzzer spends its time on one large input.
inline constexpr long kMaxDecodedPixels = 128 * 128;

}  // namespace engine_fuzz

#pragma once

// FNV-1a, 64 bits: the checksum of the engine's own binary files (baked simulation states,
// render checkpoints) and the hash that names a scene file's contents. Not cryptographic: it
// catches damaged and mismatched files, not forged ones.

#include <cstddef>
#include <cstdint>

namespace engine {

inline constexpr std::uint64_t kFnv1a64Start = 0xcbf29ce484222325ULL;

// `hash` continues a hash of earlier bytes, so that a file can be hashed piece by piece.
inline std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash = kFnv1a64Start) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ std::uint64_t(bytes[i])) * 0x100000001b3ULL;
    return hash;
}

}  // namespace engine

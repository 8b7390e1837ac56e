#include "checkpoint.h"

#include <engine/atomic_file.h>
#include <engine/error.h>
#include <engine/hash.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>

namespace render_cli {

namespace {

// Layout, numbers little-endian: magic, version, source length and text, width, height,
// samples, discarded, then per pixel the radiance sums (3 doubles), the kept counts and the
// covered counts (uint32 each), and last the FNV-1a 64 of every byte before it.
constexpr char kMagic[8] = {'E', 'N', 'G', 'C', 'K', 'P', 'T', '\n'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kMaxSourceLength = 4096;
static_assert(std::endian::native == std::endian::little, "checkpoints store the machine's bytes, little-endian");

template <class T>
void put(std::string& bytes, const T& value) {
    bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}
template <class T>
void putArray(std::string& bytes, const std::vector<T>& values) {
    bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

std::size_t headerSize(std::size_t sourceLength) { return sizeof kMagic + 2 * 4 + sourceLength + 2 * 4 + 2 * 8; }
std::size_t pixelBytes(std::size_t pixels) { return pixels * (3 * sizeof(double) + 2 * sizeof(std::uint32_t)); }

// Reads values from the checked bytes of a file in order.
class ByteReader {
public:
    explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
    template <class T>
    T get() {
        T value;
        std::memcpy(&value, bytes_.data() + offset_, sizeof value);
        offset_ += sizeof value;
        return value;
    }
    template <class T>
    void getArray(std::vector<T>& values) {
        std::memcpy(values.data(), bytes_.data() + offset_, values.size() * sizeof(T));
        offset_ += values.size() * sizeof(T);
    }
    std::string getText(std::size_t length) {
        std::string text = bytes_.substr(offset_, length);
        offset_ += length;
        return text;
    }

private:
    const std::string& bytes_;
    std::size_t offset_ = 0;
};

}  // namespace

void writeCheckpoint(const std::filesystem::path& path, const std::string& source, const engine::SampleSums& sums) {
    std::string bytes;
    bytes.reserve(headerSize(source.size()) + pixelBytes(sums.kept.size()) + 8);
    bytes.append(kMagic, sizeof kMagic);
    put(bytes, kVersion);
    put(bytes, std::uint32_t(source.size()));
    bytes += source;
    put(bytes, std::int32_t(sums.width));
    put(bytes, std::int32_t(sums.height));
    put(bytes, std::int64_t(sums.samples));
    put(bytes, std::uint64_t(sums.discarded));
    putArray(bytes, sums.radiance);
    putArray(bytes, sums.kept);
    putArray(bytes, sums.covered);
    put(bytes, engine::fnv1a64(bytes.data(), bytes.size()));
    engine::writeAtomically(path, [&](const std::filesystem::path& temporary) {
        std::ofstream out(temporary, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        out.close();
        if (!out) throw engine::Error(path.string() + ": cannot write the checkpoint");
    });
}

engine::SampleSums readCheckpoint(const std::filesystem::path& path, const std::string& source, int width, int height) {
    const auto fail = [&](const std::string& what) {
        return engine::Error(path.string() + ": " + what + "; remove it to render from the start");
    };
    std::ifstream in(path, std::ios::binary);
    if (!in) throw engine::Error(path.string() + ": cannot read the checkpoint");
    // The expected size follows from the arguments, so a file of any other size is refused
    // before its pixels are read (a checkpoint holds at most the largest image's sums).
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    const std::size_t expected = headerSize(source.size()) + pixelBytes(pixels) + 8;
    const auto fileSize = std::filesystem::file_size(path);
    if (fileSize < sizeof kMagic + 8) throw fail("is not a render checkpoint (too short)");
    std::string bytes(std::size_t(std::min<std::uintmax_t>(fileSize, expected + 1)), '\0');
    in.read(bytes.data(), std::streamsize(bytes.size()));
    if (!in) throw fail("cannot be read whole");

    ByteReader reader(bytes);
    if (reader.getText(sizeof kMagic) != std::string(kMagic, sizeof kMagic)) throw fail("is not a render checkpoint");
    if (const auto version = reader.get<std::uint32_t>(); version != kVersion)
        throw fail("is a checkpoint of version " + std::to_string(version) + ", not " + std::to_string(kVersion));
    const auto sourceLength = reader.get<std::uint32_t>();
    if (sourceLength > kMaxSourceLength || headerSize(sourceLength) > bytes.size()) throw fail("is truncated");
    if (const std::string written = reader.getText(sourceLength); written != source)
        throw fail("holds the samples of another render ('" + written + "', not '" + source + "')");
    if (fileSize != expected) throw fail("has " + std::to_string(fileSize) + " bytes, not " + std::to_string(expected) + " (truncated or damaged)");
    const std::uint64_t checksum = [&] {
        std::uint64_t value;
        std::memcpy(&value, bytes.data() + expected - 8, 8);
        return value;
    }();
    if (checksum != engine::fnv1a64(bytes.data(), expected - 8)) throw fail("is damaged (its checksum does not match)");

    if (reader.get<std::int32_t>() != width || reader.get<std::int32_t>() != height)
        throw fail("holds the samples of an image of another size");
    engine::SampleSums sums(width, height);
    sums.samples = reader.get<std::int64_t>();
    sums.discarded = reader.get<std::uint64_t>();
    if (sums.samples < 0) throw fail("holds a negative sample count");
    reader.getArray(sums.radiance);
    reader.getArray(sums.kept);
    reader.getArray(sums.covered);
    return sums;
}

}  // namespace render_cli

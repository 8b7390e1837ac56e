// The .fic format: a round trip, and a corpus of broken files made from a valid one
// (truncations, flipped bytes, forged headers with a correct checksum), each of which must
// give its own clear error, never a crash, a hang or a huge allocation.

#include "fic_test_support.h"

#include "crc32.h"

#include <fic/decoder.h>
#include <fic/file_format.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace {

const std::vector<std::uint8_t>& validFile() {
    static const std::vector<std::uint8_t> bytes = fic_test::encodeWithTolerance(fic_test::loadImage("camera_256.png"), 10.0).bytes;
    return bytes;
}

void putLittleEndian32(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t value) {
    for (int i = 0; i < 4; ++i) bytes[at + std::size_t(i)] = std::uint8_t(value >> (8 * i));
}

// A forged file: its checksum matches its (changed) contents.
std::vector<std::uint8_t> withChecksum(std::vector<std::uint8_t> bytes) {
    putLittleEndian32(bytes, bytes.size() - 4, fic::crc32(bytes.data(), bytes.size() - 4));
    return bytes;
}

// The message of the FormatError that reading `bytes` from a file gives ("" if none).
std::string errorOf(const std::vector<std::uint8_t>& bytes, const std::string& name) {
    const std::filesystem::path file = fic_test::outputFolder() / ("broken-" + name + ".fic");
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    try {
        const fic::EncodedImage image = fic::readFile(file);
        fic::decode(image);  // whatever parses must decode without trouble
    } catch (const fic::FormatError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(file.string()), std::string::npos) << "the error names the file: " << message;
        return message;
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(FicFormat, RoundTripsTheMaps) {
    const fic::EncodeResult encoded = fic_test::encodeWithTolerance(fic_test::loadImage("coffee_256.png"), 7.0);
    const fic::EncodedImage parsed = fic::parse(encoded.bytes);
    ASSERT_EQ(parsed.planes.size(), 1u);
    const auto& a = encoded.encoded.planes[0].transforms;
    const auto& b = parsed.planes[0].transforms;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].x, b[i].x);
        EXPECT_EQ(a[i].y, b[i].y);
        EXPECT_EQ(a[i].sizeLog2, b[i].sizeLog2);
        EXPECT_EQ(a[i].domainX, b[i].domainX);
        EXPECT_EQ(a[i].domainY, b[i].domainY);
        EXPECT_EQ(a[i].isometry, b[i].isometry);
        EXPECT_EQ(a[i].scaleIndex, b[i].scaleIndex);
        EXPECT_EQ(a[i].offsetIndex, b[i].offsetIndex);
    }
    EXPECT_EQ(fic::serialize(parsed), encoded.bytes);
}

TEST(FicFormat, TruncatedFilesSayTheyAreTruncated) {
    const std::vector<std::uint8_t>& valid = validFile();
    for (const std::size_t size : {std::size_t(5), std::size_t(20), fic::kHeaderBytes, fic::kHeaderBytes + 10, valid.size() / 2,
                                   valid.size() - 5, valid.size() - 1}) {
        const std::string error = errorOf({valid.begin(), valid.begin() + std::ptrdiff_t(size)}, "cut-" + std::to_string(size));
        EXPECT_TRUE(contains(error, "truncated")) << size << " bytes: " << error;
    }
    EXPECT_TRUE(contains(errorOf({}, "empty"), "not a .fic file"));
}

TEST(FicFormat, FlippedBytesFailTheChecksum) {
    const std::vector<std::uint8_t>& valid = validFile();
    for (const std::size_t at : {std::size_t(6), std::size_t(13), std::size_t(21), fic::kHeaderBytes, valid.size() / 2, valid.size() - 5}) {
        std::vector<std::uint8_t> bytes = valid;
        bytes[at] ^= 0x5A;
        const std::string error = errorOf(bytes, "flip-" + std::to_string(at));
        // A flip in the payload size reads as a cut or overlong file; elsewhere the CRC fails.
        EXPECT_TRUE(contains(error, "checksum mismatch") || contains(error, "truncated") || contains(error, "more than the header"))
            << "byte " << at << ": " << error;
    }
    std::vector<std::uint8_t> magic = valid;
    magic[1] = 'X';
    EXPECT_TRUE(contains(errorOf(magic, "magic"), "not a .fic file"));
    std::vector<std::uint8_t> longer = valid;
    longer.push_back(0);
    EXPECT_TRUE(contains(errorOf(longer, "longer"), "more than the header announces"));
}

TEST(FicFormat, ForgedHeadersAreCheckedAgainstTheLimits) {
    const std::vector<std::uint8_t>& valid = validFile();
    std::vector<std::uint8_t> huge = valid;
    putLittleEndian32(huge, 12, 0xFFFFFFFFu);
    EXPECT_TRUE(contains(errorOf(withChecksum(huge), "huge-width"), "outside the limits")) << errorOf(withChecksum(huge), "huge-width");
    std::vector<std::uint8_t> area = valid;
    putLittleEndian32(area, 12, 16384);
    putLittleEndian32(area, 16, 16384);
    EXPECT_TRUE(contains(errorOf(withChecksum(area), "huge-area"), "outside the limits"));
    std::vector<std::uint8_t> zero = valid;
    putLittleEndian32(zero, 16, 0);
    EXPECT_TRUE(contains(errorOf(withChecksum(zero), "zero-height"), "outside the limits"));
    std::vector<std::uint8_t> version = valid;
    version[4] = 9;
    EXPECT_TRUE(contains(errorOf(withChecksum(version), "version"), "version 9 is not supported"));
    std::vector<std::uint8_t> colour = valid;
    colour[6] = 7;
    EXPECT_TRUE(contains(errorOf(withChecksum(colour), "colour"), "unknown colour model 7"));
    std::vector<std::uint8_t> ranges = valid;
    ranges[8] = 9;
    EXPECT_TRUE(contains(errorOf(withChecksum(ranges), "ranges"), "largest range size"));
    // The largest allowed image from a file of a few hundred bytes: the coded maps run out
    // long before anything of that size is allocated.
    std::vector<std::uint8_t> big = valid;
    putLittleEndian32(big, 12, 8192);
    putLittleEndian32(big, 16, 8192);
    EXPECT_TRUE(contains(errorOf(withChecksum(big), "big"), "truncated: the coded maps end early"));
}

TEST(FicFormat, ForgedPayloadsDecodeOrFailCleanly) {
    // Random payloads behind a valid header and checksum: every symbol the models give is a
    // valid one, so these either decode (to some image) or run out of data.
    const std::vector<std::uint8_t>& valid = validFile();
    std::uint32_t state = 1;
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<std::uint8_t> bytes = valid;
        for (std::size_t i = fic::kHeaderBytes; i + 4 < bytes.size(); ++i) {
            state = state * 1664525u + 1013904223u;
            bytes[i] = std::uint8_t(state >> 24);
        }
        const std::string error = errorOf(withChecksum(bytes), "random-" + std::to_string(trial));
        EXPECT_TRUE(error.empty() || contains(error, "truncated")) << error;
    }
}

TEST(FicFormat, InfoReadsTheHeader) {
    const fic::FileInfo info = fic::parseInfo(validFile());
    EXPECT_EQ(info.width, 256);
    EXPECT_EQ(info.height, 256);
    EXPECT_EQ(info.colour, fic::ColourModel::Grey);
    EXPECT_EQ(info.version, fic::kFormatVersion);
    EXPECT_EQ(info.fileBytes, validFile().size());
}

}  // namespace

#include "text_file.h"

#include <engine/error.h>

#include <cstdint>
#include <fstream>

namespace meshio {

namespace {

enum class Utf16 { None, LittleEndian, BigEndian };

// A byte order mark, or ASCII text as UTF-16 (every other byte zero) without one.
Utf16 detectUtf16(const std::string& bytes, bool& hasMark) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
    hasMark = bytes.size() >= 2 && ((byte(0) == 0xFF && byte(1) == 0xFE) || (byte(0) == 0xFE && byte(1) == 0xFF));
    if (hasMark) return byte(0) == 0xFF ? Utf16::LittleEndian : Utf16::BigEndian;
    if (bytes.size() < 4) return Utf16::None;
    if (byte(0) != 0 && byte(1) == 0 && byte(2) != 0 && byte(3) == 0) return Utf16::LittleEndian;
    if (byte(0) == 0 && byte(1) != 0 && byte(2) == 0 && byte(3) != 0) return Utf16::BigEndian;
    return Utf16::None;
}

void appendUtf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
        out += char(code);
    } else if (code < 0x800) {
        out += char(0xC0 | (code >> 6));
        out += char(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
        out += char(0xE0 | (code >> 12));
        out += char(0x80 | ((code >> 6) & 0x3F));
        out += char(0x80 | (code & 0x3F));
    } else {
        out += char(0xF0 | (code >> 18));
        out += char(0x80 | ((code >> 12) & 0x3F));
        out += char(0x80 | ((code >> 6) & 0x3F));
        out += char(0x80 | (code & 0x3F));
    }
}

std::string decodeUtf16(const std::string& bytes, std::size_t start, Utf16 order, const std::filesystem::path& file) {
    if ((bytes.size() - start) % 2 != 0)
        throw engine::Error(file.string() + ": the file looks like UTF-16 but has an odd number of bytes");
    const auto unit = [&](std::size_t i) {
        const auto first = static_cast<unsigned char>(bytes[i]), second = static_cast<unsigned char>(bytes[i + 1]);
        return order == Utf16::LittleEndian ? std::uint32_t(first | (second << 8)) : std::uint32_t((first << 8) | second);
    };
    std::string out;
    out.reserve((bytes.size() - start) / 2);
    for (std::size_t i = start; i < bytes.size(); i += 2) {
        std::uint32_t code = unit(i);
        if (code >= 0xD800 && code < 0xDC00 && i + 3 < bytes.size() && unit(i + 2) >= 0xDC00 && unit(i + 2) < 0xE000) {
            code = 0x10000 + ((code - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
            i += 2;
        } else if (code >= 0xD800 && code < 0xE000) {
            throw engine::Error(file.string() + ": malformed UTF-16: an unpaired surrogate at byte " + std::to_string(i));
        }
        appendUtf8(out, code);
    }
    return out;
}

}  // namespace

std::string readFileBytes(const std::filesystem::path& file) {
    std::ifstream stream(file, std::ios::binary);
    if (!stream) throw engine::Error(file.string() + ": cannot open the file");
    stream.seekg(0, std::ios::end);
    const std::streamoff size = stream.tellg();
    if (size < 0) throw engine::Error(file.string() + ": cannot read the file");
    std::string data(static_cast<std::size_t>(size), '\0');
    stream.seekg(0, std::ios::beg);
    if (!stream.read(data.data(), size)) throw engine::Error(file.string() + ": cannot read the file");
    return data;
}

std::string decodeText(std::string bytes, const std::filesystem::path& file, ImportReport& report) {
    if (bytes.rfind("\xEF\xBB\xBF", 0) == 0) {
        report.warn(file, 1, "the file starts with a UTF-8 byte order mark", "skipped");
        return bytes.substr(3);
    }
    bool hasMark = false;
    const Utf16 order = detectUtf16(bytes, hasMark);
    if (order == Utf16::None) return bytes;
    report.warn(file, 1,
                std::string("the file is UTF-16 (") + (order == Utf16::LittleEndian ? "little" : "big") + "-endian" +
                    (hasMark ? "" : ", without a byte order mark") + ")",
                "decoded to UTF-8");
    return decodeUtf16(bytes, hasMark ? 2 : 0, order, file);
}

}  // namespace meshio

#include "ply_reader.h"

#include "text_file.h"

#include <engine/error.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meshio {

namespace {

namespace fs = std::filesystem;

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct ScalarInfo {
    std::string_view name;
    Scalar type;
    std::size_t size;
    double min, max;  // range of the integer types
};

constexpr double kFloatRange = std::numeric_limits<double>::infinity();
constexpr std::array<ScalarInfo, 16> kScalars{{
    {"char", Scalar::Int8, 1, -128.0, 127.0},
    {"int8", Scalar::Int8, 1, -128.0, 127.0},
    {"uchar", Scalar::UInt8, 1, 0.0, 255.0},
    {"uint8", Scalar::UInt8, 1, 0.0, 255.0},
    {"short", Scalar::Int16, 2, -32768.0, 32767.0},
    {"int16", Scalar::Int16, 2, -32768.0, 32767.0},
    {"ushort", Scalar::UInt16, 2, 0.0, 65535.0},
    {"uint16", Scalar::UInt16, 2, 0.0, 65535.0},
    {"int", Scalar::Int32, 4, -2147483648.0, 2147483647.0},
    {"int32", Scalar::Int32, 4, -2147483648.0, 2147483647.0},
    {"uint", Scalar::UInt32, 4, 0.0, 4294967295.0},
    {"uint32", Scalar::UInt32, 4, 0.0, 4294967295.0},
    {"float", Scalar::Float32, 4, -kFloatRange, kFloatRange},
    {"float32", Scalar::Float32, 4, -kFloatRange, kFloatRange},
    {"double", Scalar::Float64, 8, -kFloatRange, kFloatRange},
    {"float64", Scalar::Float64, 8, -kFloatRange, kFloatRange},
}};

const ScalarInfo* findScalar(std::string_view name) {
    for (const ScalarInfo& info : kScalars)
        if (info.name == name) return &info;
    return nullptr;
}

bool isInteger(const ScalarInfo& info) { return info.type != Scalar::Float32 && info.type != Scalar::Float64; }

struct Property {
    std::string name;
    const ScalarInfo* type = nullptr;       // of the value, or of a list's items
    const ScalarInfo* countType = nullptr;  // set for lists only
    bool isList() const { return countType != nullptr; }
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
    int line = 0;  // where the header declares it

    std::optional<std::size_t> find(std::string_view property) const {
        for (std::size_t i = 0; i < properties.size(); ++i)
            if (properties[i].name == property) return i;
        return std::nullopt;
    }
};

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    std::size_t dataOffset = 0;
    int dataLine = 0;  // line on which the data starts (ascii)
};

// A problem in the data; the element loop adds where it happened.
struct DataFailure {
    std::string message;
};

std::string inQuotes(std::string_view text) {
    constexpr std::size_t kMaxShown = 40;
    std::string shown(text.substr(0, kMaxShown));
    if (text.size() > kMaxShown) shown += "...";
    return "\"" + shown + "\"";
}

std::vector<std::string_view> splitWords(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

class PlyParser {
public:
    PlyParser(const fs::path& file, std::string_view data, ImportReport& report)
        : path_(file), file_(file.string()), data_(data), report_(report) {}

    ImportedMesh parse() {
        const Header header = parseHeader();
        checkSizes(header);
        if (header.format == Format::Ascii) {
            AsciiSource source{data_, header.dataOffset, header.dataLine};
            readBody(header, source);
        } else {
            const bool swap = (header.format == Format::BinaryBigEndian) != (std::endian::native == std::endian::big);
            BinarySource source{data_, header.dataOffset, swap};
            readBody(header, source);
        }
        return finish();
    }

private:
    [[noreturn]] void fail(const std::string& where, const std::string& message) const {
        throw engine::Error(file_ + ": " + (where.empty() ? "" : where + ": ") + message);
    }
    [[noreturn]] void failAtLine(int line, const std::string& message) const {
        fail("line " + std::to_string(line), message);
    }

    Header parseHeader() {
        Header header;
        std::size_t pos = 0;
        int line = 0;
        bool haveFormat = false;
        for (;;) {
            if (pos >= data_.size()) {
                failAtLine(std::max(line, 1), line == 0 ? "the file is empty" : "the header has no end_header line");
            }
            const std::size_t end = std::min(data_.find('\n', pos), data_.size());
            std::string_view text = data_.substr(pos, end - pos);
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            pos = end + 1;
            ++line;

            if (line == 1) {
                if (text != "ply") failAtLine(1, "not a PLY file: the first line must be \"ply\"");
                continue;
            }
            const std::vector<std::string_view> words = splitWords(text);
            if (words.empty()) continue;
            const std::string_view keyword = words[0];
            if (keyword == "comment" || keyword == "obj_info") continue;
            if (keyword == "format") {
                if (haveFormat) failAtLine(line, "a second format line");
                if (words.size() != 3) failAtLine(line, "expected \"format <ascii|binary_little_endian|binary_big_endian> 1.0\"");
                if (words[1] == "ascii") header.format = Format::Ascii;
                else if (words[1] == "binary_little_endian") header.format = Format::BinaryLittleEndian;
                else if (words[1] == "binary_big_endian") header.format = Format::BinaryBigEndian;
                else failAtLine(line, "unknown format " + inQuotes(words[1]) + "; expected ascii, binary_little_endian or binary_big_endian");
                if (words[2] != "1.0") failAtLine(line, "unsupported PLY version " + inQuotes(words[2]) + "; expected 1.0");
                haveFormat = true;
            } else if (keyword == "element") {
                if (!haveFormat) failAtLine(line, "element before the format line");
                if (words.size() != 3) failAtLine(line, "expected \"element <name> <count>\"");
                Element element;
                element.name = std::string(words[1]);
                element.line = line;
                for (const Element& other : header.elements)
                    if (other.name == element.name) failAtLine(line, "element " + inQuotes(element.name) + " is declared twice");
                const char* const countEnd = words[2].data() + words[2].size();
                const auto [ptr, ec] = std::from_chars(words[2].data(), countEnd, element.count);
                if (ec == std::errc::invalid_argument || ptr != countEnd) {
                    failAtLine(line, "the count of element " + inQuotes(element.name) + " is not a whole number: " +
                                         inQuotes(words[2]));
                }
                if (ec == std::errc::result_out_of_range || element.count > kMaxPlyElementCount) {
                    failAtLine(line, "element " + inQuotes(element.name) + " has " + std::string(words[2]) +
                                         " items; at most " + std::to_string(kMaxPlyElementCount) + " are supported");
                }
                header.elements.push_back(std::move(element));
            } else if (keyword == "property") {
                if (header.elements.empty()) failAtLine(line, "property before any element");
                Element& element = header.elements.back();
                Property property;
                if (words.size() >= 2 && words[1] == "list") {
                    if (words.size() != 5) failAtLine(line, "expected \"property list <count type> <item type> <name>\"");
                    property.countType = findScalar(words[2]);
                    if (!property.countType) failAtLine(line, "unknown type " + inQuotes(words[2]));
                    if (!isInteger(*property.countType)) failAtLine(line, "a list count must have an integer type, not " + inQuotes(words[2]));
                    property.type = findScalar(words[3]);
                    if (!property.type) failAtLine(line, "unknown type " + inQuotes(words[3]));
                    property.name = std::string(words[4]);
                } else {
                    if (words.size() != 3) failAtLine(line, "expected \"property <type> <name>\"");
                    property.type = findScalar(words[1]);
                    if (!property.type) failAtLine(line, "unknown type " + inQuotes(words[1]));
                    property.name = std::string(words[2]);
                }
                if (element.find(property.name)) failAtLine(line, "property " + inQuotes(property.name) + " is declared twice");
                element.properties.push_back(std::move(property));
            } else if (keyword == "end_header") {
                if (!haveFormat) failAtLine(line, "the header has no format line");
                header.dataOffset = std::min(pos, data_.size());
                header.dataLine = line + 1;
                return header;
            } else {
                report_.warn(path_, line, "a header line with the unknown keyword " + inQuotes(keyword), "skipped");
            }
        }
    }

    // Refuses counts the file cannot hold before any of them is used to allocate.
    void checkSizes(const Header& header) const {
        const std::uint64_t available = data_.size() - header.dataOffset;
        std::uint64_t needed = 0;
        for (const Element& element : header.elements) {
            // The fewest bytes one item can take: binary, its fixed-size fields and list counts
            // (lists may be empty); ascii, one digit and one separator per value.
            std::uint64_t itemBytes = 0;
            for (const Property& property : element.properties) {
                if (header.format == Format::Ascii) itemBytes += 2;
                else itemBytes += property.isList() ? property.countType->size : property.type->size;
            }
            needed += element.count * itemBytes;
            // The last ascii value may end the file without a separator.
            const std::uint64_t slack = header.format == Format::Ascii ? 1 : 0;
            if (needed > available + slack) {
                failAtLine(element.line, "element " + inQuotes(element.name) + " declares " + std::to_string(element.count) +
                                             " items, which need at least " + std::to_string(needed) +
                                             " bytes of data with the elements before it, but the file has " +
                                             std::to_string(available) + " after the header");
            }
        }
    }

    struct AsciiSource {
        std::string_view data;
        std::size_t pos;
        int line;

        std::string_view token() {
            while (pos < data.size() && (data[pos] == ' ' || data[pos] == '\t' || data[pos] == '\r' || data[pos] == '\n')) {
                if (data[pos] == '\n') ++line;
                ++pos;
            }
            if (pos >= data.size()) throw DataFailure{"the file ends inside the data"};
            const std::size_t start = pos;
            while (pos < data.size() && data[pos] != ' ' && data[pos] != '\t' && data[pos] != '\r' && data[pos] != '\n') ++pos;
            return data.substr(start, pos - start);
        }

        double scalar(const ScalarInfo& type) {
            const std::string_view word = token();
            std::string_view digits = word;
            if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
            double x = 0.0;
            const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
            if (ec != std::errc() || ptr != digits.data() + digits.size()) {
                throw DataFailure{"expected a number, got " + inQuotes(word)};
            }
            if (isInteger(type) && (x != std::floor(x) || x < type.min || x > type.max)) {
                throw DataFailure{inQuotes(word) + " is not a valid " + std::string(type.name)};
            }
            return x;
        }

        std::string location() const { return "line " + std::to_string(line); }
    };

    struct BinarySource {
        std::string_view data;
        std::size_t pos;
        bool swap;  // the file's byte order differs from the machine's

        template <class T>
        double read() {
            unsigned char bytes[sizeof(T)];
            std::memcpy(bytes, data.data() + pos, sizeof(T));
            pos += sizeof(T);
            if (swap) std::reverse(bytes, bytes + sizeof(T));
            T value;
            std::memcpy(&value, bytes, sizeof(T));
            return static_cast<double>(value);
        }

        double scalar(const ScalarInfo& type) {
            if (data.size() - pos < type.size) throw DataFailure{"the file ends inside the data"};
            switch (type.type) {
                case Scalar::Int8: return read<std::int8_t>();
                case Scalar::UInt8: return read<std::uint8_t>();
                case Scalar::Int16: return read<std::int16_t>();
                case Scalar::UInt16: return read<std::uint16_t>();
                case Scalar::Int32: return read<std::int32_t>();
                case Scalar::UInt32: return read<std::uint32_t>();
                case Scalar::Float32: return read<float>();
                case Scalar::Float64: return read<double>();
            }
            throw DataFailure{"unknown scalar type"};
        }

        std::string location() const { return "byte " + std::to_string(pos); }
    };

    // Which property of the vertex element feeds which attribute.
    struct VertexLayout {
        std::array<std::size_t, 3> position{};
        std::optional<std::array<std::size_t, 3>> normal;
        std::optional<std::array<std::size_t, 2>> uv;
        std::optional<std::array<std::size_t, 3>> color;
    };

    VertexLayout vertexLayout(const Element& element) const {
        auto scalarProperty = [&](std::string_view name) -> std::optional<std::size_t> {
            const std::optional<std::size_t> index = element.find(name);
            if (index && element.properties[*index].isList()) {
                failAtLine(element.line, "vertex property " + inQuotes(name) + " must be a number, not a list");
            }
            return index;
        };
        VertexLayout layout;
        const char* axes[3] = {"x", "y", "z"};
        for (int axis = 0; axis < 3; ++axis) {
            const std::optional<std::size_t> index = scalarProperty(axes[axis]);
            if (!index) failAtLine(element.line, std::string("element \"vertex\" has no property ") + inQuotes(axes[axis]));
            layout.position[std::size_t(axis)] = *index;
        }
        const std::optional<std::size_t> nx = scalarProperty("nx"), ny = scalarProperty("ny"), nz = scalarProperty("nz");
        if (nx && ny && nz) layout.normal = std::array<std::size_t, 3>{*nx, *ny, *nz};
        else if (nx || ny || nz) failAtLine(element.line, "element \"vertex\" has some but not all of nx, ny, nz");
        constexpr std::array<std::array<std::string_view, 2>, 4> kUvNames{
            {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}}};
        for (const auto& [uName, vName] : kUvNames) {
            const std::optional<std::size_t> u = scalarProperty(uName), v = scalarProperty(vName);
            if (u && v) {
                layout.uv = std::array<std::size_t, 2>{*u, *v};
                break;
            }
        }
        constexpr std::array<std::array<std::string_view, 3>, 2> kColorNames{
            {{"red", "green", "blue"}, {"diffuse_red", "diffuse_green", "diffuse_blue"}}};
        for (const auto& [r, g, b] : kColorNames) {
            const std::optional<std::size_t> red = scalarProperty(r), green = scalarProperty(g), blue = scalarProperty(b);
            if (red && green && blue) {
                layout.color = std::array<std::size_t, 3>{*red, *green, *blue};
                break;
            }
        }
        return layout;
    }

    std::size_t faceIndexProperty(const Element& element) const {
        std::optional<std::size_t> index = element.find("vertex_indices");
        if (!index) index = element.find("vertex_index");
        if (!index) failAtLine(element.line, "element \"face\" has no list property \"vertex_indices\" or \"vertex_index\"");
        const Property& property = element.properties[*index];
        if (!property.isList()) failAtLine(element.line, "face property " + inQuotes(property.name) + " must be a list");
        if (!isInteger(*property.type)) {
            failAtLine(element.line, "face property " + inQuotes(property.name) + " must have an integer item type, not " +
                                         inQuotes(property.type->name));
        }
        return *index;
    }

    // Reads a value or a whole list and returns the value (lists: their count).
    template <class Source>
    static std::uint64_t readListCount(Source& source, const Property& property) {
        const double count = source.scalar(*property.countType);
        if (count < 0.0) throw DataFailure{"negative list length " + std::to_string(static_cast<long long>(count))};
        return static_cast<std::uint64_t>(count);
    }

    template <class Source>
    static void skip(Source& source, const Property& property) {
        if (!property.isList()) {
            source.scalar(*property.type);
            return;
        }
        // Every item read consumes at least one byte or throws at the end of the file, so a
        // huge count cannot run for longer than the file is long.
        for (std::uint64_t n = readListCount(source, property); n > 0; --n) source.scalar(*property.type);
    }

    static float toFloat(double x, const char* what) {
        if (!(std::fabs(x) <= double(std::numeric_limits<float>::max()))) {
            char shown[32];
            std::snprintf(shown, sizeof shown, "%g", x);
            throw DataFailure{std::string(what) + " " + shown + " is not a finite float"};
        }
        return static_cast<float>(x);
    }

    template <class Source>
    void readBody(const Header& header, Source& source) {
        const Element* vertices = nullptr;
        const Element* faces = nullptr;
        for (const Element& element : header.elements) {
            if (element.name == "vertex") vertices = &element;
            if (element.name == "face") faces = &element;
        }
        if (!vertices) fail("", "the file has no element \"vertex\"");
        const VertexLayout layout = vertexLayout(*vertices);
        const std::size_t indexProperty = faces ? faceIndexProperty(*faces) : 0;
        vertexCount_ = vertices->count;

        for (const Element& element : header.elements) {
            std::uint64_t item = 0;
            try {
                if (&element == vertices) {
                    readVertices(element, layout, source, item);
                } else if (&element == faces) {
                    readFaces(element, indexProperty, source, item);
                } else {
                    for (; item < element.count; ++item)
                        for (const Property& property : element.properties) skip(source, property);
                }
            } catch (const DataFailure& failure) {
                fail(source.location() + ": " + element.name + " " + std::to_string(item), failure.message);
            }
        }
    }

    template <class Source>
    void readVertices(const Element& element, const VertexLayout& layout, Source& source, std::uint64_t& item) {
        mesh_.positions.resize(element.count);
        if (layout.normal) mesh_.normals.resize(element.count);
        if (layout.uv) mesh_.uvs.resize(element.count);
        if (layout.color) colors_.resize(element.count);
        std::vector<double> values(element.properties.size());
        for (; item < element.count; ++item) {
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const Property& property = element.properties[p];
                if (property.isList()) skip(source, property);
                else values[p] = source.scalar(*property.type);
            }
            glm::vec3& position = mesh_.positions[item];
            for (int axis = 0; axis < 3; ++axis) position[axis] = toFloat(values[layout.position[std::size_t(axis)]], "coordinate");
            if (layout.normal) {
                glm::vec3& normal = mesh_.normals[item];
                for (int axis = 0; axis < 3; ++axis) normal[axis] = toFloat(values[(*layout.normal)[std::size_t(axis)]], "normal component");
            }
            if (layout.uv) {
                mesh_.uvs[item] = glm::vec2(toFloat(values[(*layout.uv)[0]], "texture coordinate"),
                                            toFloat(values[(*layout.uv)[1]], "texture coordinate"));
            }
            if (layout.color) {
                for (int channel = 0; channel < 3; ++channel) {
                    const std::size_t p = (*layout.color)[std::size_t(channel)];
                    colors_[item][channel] = linearColor(values[p], *element.properties[p].type);
                }
            }
        }
    }

    // PLY colours are sRGB: integers scaled by their type's maximum, floats taken as 0..1.
    static float linearColor(double value, const ScalarInfo& type) {
        const double encoded = std::clamp(isInteger(type) ? value / type.max : value, 0.0, 1.0);
        return static_cast<float>(encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4));
    }

    template <class Source>
    void readFaces(const Element& element, std::size_t indexProperty, Source& source, std::uint64_t& item) {
        std::vector<std::uint32_t> corners;
        for (; item < element.count; ++item) {
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const Property& property = element.properties[p];
                if (p != indexProperty) {
                    skip(source, property);
                    continue;
                }
                corners.clear();
                for (std::uint64_t n = readListCount(source, property); n > 0; --n) {
                    const double index = source.scalar(*property.type);
                    if (index < 0.0 || index >= double(vertexCount_)) {
                        throw DataFailure{"refers to vertex " + std::to_string(static_cast<long long>(index)) +
                                          ", but there are " + std::to_string(vertexCount_) + " vertices"};
                    }
                    corners.push_back(static_cast<std::uint32_t>(index));
                }
                if (corners.size() < 3) {
                    throw DataFailure{"a face needs at least 3 vertices, this one has " + std::to_string(corners.size())};
                }
                // A fan around the first corner keeps the polygon's winding.
                for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
                    mesh_.indices.insert(mesh_.indices.end(), {corners[0], corners[k], corners[k + 1]});
                }
            }
        }
    }

    ImportedMesh finish() {
        // Normals that cannot be normalised (zero, from some exporters) would shade as NaN:
        // then the whole mesh falls back to flat shading.
        for (glm::vec3& normal : mesh_.normals) {
            const float length = glm::length(normal);
            if (!(length > 0.0f) || !std::isfinite(length)) {
                mesh_.normals.clear();
                break;
            }
            normal /= length;
        }
        ImportedMesh result;
        if (!mesh_.indices.empty()) {
            result.mesh = std::move(mesh_);
            return result;
        }
        // No faces: the vertices are a point cloud.
        if (mesh_.positions.empty()) fail("", "the file has no faces and no vertices");
        result.points.positions = std::move(mesh_.positions);
        result.points.colors = std::move(colors_);
        return result;
    }

    fs::path path_;
    std::string file_;
    std::string_view data_;
    ImportReport& report_;
    std::uint64_t vertexCount_ = 0;
    engine::TriangleMesh mesh_;
    std::vector<glm::vec3> colors_;  // linear RGB, one per vertex if the file has colours
};

}  // namespace

ImportedMesh readPly(const fs::path& file, ImportReport& report) {
    const std::string data = decodeText(readFileBytes(file), file, report);
    return PlyParser(file, data, report).parse();
}

}  // namespace meshio

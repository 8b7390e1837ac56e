#include "stl_reader.h"

#include "text_file.h"

#include <engine/error.h>

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace meshio {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kCountBytes = 4;
constexpr std::size_t kTriangleBytes = 50;  // normal, 3 corners (12 floats), attribute (uint16)

std::uint32_t readLittleEndian32(const char* bytes) {
    std::uint32_t value = 0;
    for (int i = 3; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(bytes[i]);
    return value;
}

float readFloat(const char* bytes) { return std::bit_cast<float>(readLittleEndian32(bytes)); }

// An ASCII file starts with "solid" (after a byte order mark, if any), has no zero bytes in
// the length of a binary header, and is not exactly the size of a binary file with the count
// its bytes 80..83 give.
bool isAscii(std::string_view data) {
    std::size_t start = data.starts_with("\xEF\xBB\xBF") ? 3 : 0;
    if (data.substr(0, kHeaderBytes + kCountBytes).find('\0') != std::string_view::npos) return false;
    while (start < data.size() && std::isspace(static_cast<unsigned char>(data[start]))) ++start;
    if (data.compare(start, 5, "solid") != 0) return false;
    if (data.size() < kHeaderBytes + kCountBytes) return true;
    const std::uint64_t count = readLittleEndian32(data.data() + kHeaderBytes);
    return kHeaderBytes + kCountBytes + count * kTriangleBytes != data.size();
}

std::vector<glm::vec3> readBinary(std::string_view data, const fs::path& file, ImportReport& report) {
    if (data.size() < kHeaderBytes + kCountBytes) {
        throw engine::Error(file.string() + ": not an STL file: it does not start with \"solid\" (ASCII) and has " +
                            std::to_string(data.size()) + " bytes, fewer than the 84 of a binary STL's header");
    }
    const std::uint64_t count = readLittleEndian32(data.data() + kHeaderBytes);
    const std::uint64_t needed = kHeaderBytes + kCountBytes + count * kTriangleBytes;
    if (needed > data.size()) {
        throw engine::Error(file.string() + ": the binary STL declares " + std::to_string(count) + " triangles, which need " +
                            std::to_string(needed) + " bytes, but the file has " + std::to_string(data.size()) +
                            " (truncated?)");
    }
    if (needed < data.size()) {
        report.warn(file, 0, std::to_string(data.size() - needed) + " bytes after the " + std::to_string(count) +
                                 " triangles the binary STL declares", "ignored");
    }
    std::vector<glm::vec3> corners;
    corners.reserve(std::size_t(count) * 3);
    for (std::uint64_t t = 0; t < count; ++t) {
        const char* triangle = data.data() + kHeaderBytes + kCountBytes + t * kTriangleBytes;
        for (int c = 0; c < 3; ++c) {
            const char* corner = triangle + 12 + 12 * c;  // after the facet normal
            const glm::vec3 p(readFloat(corner), readFloat(corner + 4), readFloat(corner + 8));
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw engine::Error(file.string() + ": triangle " + std::to_string(t) + " has a coordinate that is not finite");
            corners.push_back(p);
        }
    }
    return corners;
}

// The words of an ASCII STL with their line numbers.
class AsciiTokens {
public:
    AsciiTokens(std::string_view data, const fs::path& file) : data_(data), file_(file) {}

    bool atEnd() {
        skipSpace();
        return pos_ >= data_.size();
    }
    int line() const { return line_; }

    std::string_view next() {
        skipSpace();
        const std::size_t start = pos_;
        while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
        return data_.substr(start, pos_ - start);
    }
    // The rest of the current line (a solid's name), trimmed.
    std::string_view restOfLine() {
        while (pos_ < data_.size() && (data_[pos_] == ' ' || data_[pos_] == '\t')) ++pos_;
        const std::size_t start = pos_;
        while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
        std::string_view rest = data_.substr(start, pos_ - start);
        while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
        return rest;
    }
    void expect(std::string_view word) {
        const std::string_view got = next();
        if (got != word) fail("expected \"" + std::string(word) + "\", got " + shown(got));
    }
    float number() {
        const std::string_view word = next();
        float x = 0.0f;
        std::string_view digits = word;
        if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
        const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
        if (ec != std::errc() || ptr != digits.data() + digits.size() || !std::isfinite(x))
            fail("expected a finite number, got " + shown(word));
        return x;
    }
    [[noreturn]] void fail(const std::string& message) const {
        throw engine::Error(locationPrefix(file_, line_) + message);
    }
    static std::string shown(std::string_view word) {
        return word.empty() ? "the end of the file" : "\"" + std::string(word.substr(0, 40)) + "\"";
    }

private:
    void skipSpace() {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
            if (data_[pos_] == '\n') ++line_;
            ++pos_;
        }
    }

    std::string_view data_;
    const fs::path& file_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

std::vector<glm::vec3> readAscii(std::string_view data, const fs::path& file, ImportReport& report) {
    AsciiTokens tokens(data, file);
    std::vector<glm::vec3> corners;
    while (!tokens.atEnd()) {
        tokens.expect("solid");
        const int solidLine = tokens.line();
        const std::string name(tokens.restOfLine());
        std::size_t facets = 0;
        for (;;) {
            if (tokens.atEnd()) {
                report.warn(file, solidLine, "solid \"" + name + "\" has no \"endsolid\"", "it ends with the file");
                break;
            }
            const std::string_view word = tokens.next();
            if (word == "endsolid") {
                tokens.restOfLine();  // the name again, or nothing
                break;
            }
            if (word != "facet") tokens.fail("expected \"facet\" or \"endsolid\", got " + AsciiTokens::shown(word));
            tokens.expect("normal");
            for (int i = 0; i < 3; ++i) tokens.number();  // ignored: the winding decides
            tokens.expect("outer");
            tokens.expect("loop");
            for (int c = 0; c < 3; ++c) {
                tokens.expect("vertex");
                const float x = tokens.number(), y = tokens.number(), z = tokens.number();
                corners.emplace_back(x, y, z);
            }
            tokens.expect("endloop");
            tokens.expect("endfacet");
            ++facets;
        }
        if (facets == 0) report.warn(file, solidLine, "solid \"" + name + "\" is empty", "it adds nothing");
    }
    return corners;
}

struct CellHash {
    std::size_t operator()(const glm::ivec3& cell) const {
        std::size_t h = std::hash<int>()(cell.x);
        for (const int part : {cell.y, cell.z}) h ^= std::hash<int>()(part) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        return h;
    }
};

}  // namespace

engine::TriangleMesh weldTriangleSoup(const std::vector<glm::vec3>& corners, float tolerance, std::size_t& dropped) {
    engine::TriangleMesh mesh;
    dropped = 0;
    // A grid of cells the size of the tolerance: a corner can only weld to a vertex of its own
    // cell or of the 26 around it. Tolerance 0 (or one too small to make the cells smaller
    // than the coordinates' range allows) welds equal positions only.
    engine::Bounds3 bounds;
    for (const glm::vec3& p : corners) bounds.extend(p);
    const float extent = corners.empty() ? 0.0f : glm::length(bounds.upper - bounds.lower);
    const bool exactOnly = !(tolerance > 0.0f) || extent / tolerance > 1e9f;
    const float cellSize = exactOnly ? 1.0f : tolerance;
    std::unordered_map<glm::ivec3, std::vector<std::uint32_t>, CellHash> grid;
    auto cellOf = [&](const glm::vec3& p) { return glm::ivec3(glm::floor((p - bounds.lower) / cellSize)); };
    auto vertexFor = [&](const glm::vec3& p) {
        const glm::ivec3 cell = cellOf(p);
        const int reach = exactOnly ? 0 : 1;
        for (int dx = -reach; dx <= reach; ++dx)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dz = -reach; dz <= reach; ++dz) {
                    const auto it = grid.find(cell + glm::ivec3(dx, dy, dz));
                    if (it == grid.end()) continue;
                    for (const std::uint32_t v : it->second) {
                        const glm::vec3& q = mesh.positions[v];
                        if (exactOnly ? q == p : glm::distance(q, p) <= tolerance) return v;
                    }
                }
        const auto v = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(p);
        grid[cell].push_back(v);
        return v;
    };
    for (std::size_t t = 0; t + 2 < corners.size(); t += 3) {
        const std::array<std::uint32_t, 3> v{vertexFor(corners[t]), vertexFor(corners[t + 1]), vertexFor(corners[t + 2])};
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            ++dropped;
            continue;
        }
        mesh.indices.insert(mesh.indices.end(), v.begin(), v.end());
    }
    return mesh;
}

engine::TriangleMesh readStl(const fs::path& file, ImportReport& report) {
    std::string data = readFileBytes(file);
    std::vector<glm::vec3> corners;
    if (isAscii(data)) {
        data = decodeText(std::move(data), file, report);
        corners = readAscii(data, file, report);
    } else {
        corners = readBinary(data, file, report);
    }
    engine::Bounds3 bounds;
    for (const glm::vec3& p : corners) bounds.extend(p);
    const float diagonal = corners.empty() ? 0.0f : glm::length(bounds.upper - bounds.lower);
    std::size_t dropped = 0;
    engine::TriangleMesh mesh = weldTriangleSoup(corners, kStlWeldTolerance * diagonal, dropped);
    if (dropped > 0) {
        report.warn(file, 0, std::to_string(dropped) + " of " + std::to_string(corners.size() / 3) +
                                 " triangles are degenerate (two corners within the weld tolerance)",
                    "dropped");
    }
    if (mesh.indices.empty()) throw engine::Error(file.string() + ": the file has no triangles");
    return mesh;
}

}  // namespace meshio

#include <fic/file_format.h>

#include "arithmetic_coder.h"
#include "crc32.h"

#include <engine/atomic_file.h>
#include <engine/image.h>

#include <fstream>
#include <iterator>

namespace fic {

namespace {

constexpr std::uint8_t kMagic[4] = {0x89, 'F', 'I', 'C'};
// The arithmetic decoder reads 32 bits ahead; a code that needs more than this beyond its
// end was cut short.
constexpr std::size_t kAllowedBitsPastEnd = 64;

// The adaptive models of one plane: statistics differ between luma and chroma.
struct PlaneModels {
    std::vector<AdaptiveModel> split, scale;  // per range size
    AdaptiveModel isometry{8};
    AdaptiveModel flatOffset, mappedOffset;

    explicit PlaneModels(const CodingParameters& p)
        : flatOffset(offsetSymbols(p.offsetStep)), mappedOffset(offsetSymbols(p.offsetStep)) {
        const int levels = p.maxRangeLog2 - p.minRangeLog2 + 1;
        split.assign(std::size_t(levels), AdaptiveModel(2));
        scale.assign(std::size_t(levels), AdaptiveModel(2 * kMaxScaleIndex + 1));
    }
};

// Brightness is coded as the difference from the previous range's (modulo the symbol
// count): neighbouring ranges in quadtree order are mostly alike.
class OffsetPredictor {
public:
    explicit OffsetPredictor(int offsetStep)
        : symbols_(offsetSymbols(offsetStep)), previous_(int((kOffsetPivot - kOffsetLow) / offsetStep)) {}
    int residual(int offsetIndex) {
        const int r = (offsetIndex - previous_ + symbols_) % symbols_;
        previous_ = offsetIndex;
        return r;
    }
    int value(int residual) {
        previous_ = (previous_ + residual) % symbols_;
        return previous_;
    }

private:
    int symbols_;
    int previous_;
};

std::vector<int> planeSides(const EncodedImage& image) {
    if (image.colour == ColourModel::Grey) return {image.width, image.height};
    const int cw = (image.width + 1) / 2, ch = (image.height + 1) / 2;
    return {image.width, image.height, cw, ch, cw, ch};
}

// Writes the quadtree of one top block: a split flag for every block above the smallest
// size, then per range s, (domain, isometry if s != 0), o.
class PlaneWriter {
public:
    PlaneWriter(const EncodedPlane& plane, const CodingParameters& p, ArithmeticEncoder& out)
        : plane_(plane), p_(p), out_(out), models_(p), offsets_(p.offsetStep),
          paddedWidth_(paddedSide(plane.width, p)), paddedHeight_(paddedSide(plane.height, p)) {}

    void write() {
        const int side = 1 << p_.maxRangeLog2;
        for (int y = 0; y < paddedHeight_; y += side)
            for (int x = 0; x < paddedWidth_; x += side) block(x, y, p_.maxRangeLog2);
        if (next_ != plane_.transforms.size()) throw engine::Error("fic: the transforms do not tile the plane");
    }

private:
    void block(int x, int y, int log2) {
        if (next_ >= plane_.transforms.size()) throw engine::Error("fic: the transforms do not tile the plane");
        const Transform& t = plane_.transforms[next_];
        const int level = log2 - p_.minRangeLog2;
        const bool split = t.sizeLog2 < log2;
        if (log2 > p_.minRangeLog2) out_.encode(models_.split[std::size_t(level)], split ? 1 : 0);
        if (split) {
            const int h = 1 << (log2 - 1);
            for (int q = 0; q < 4; ++q) block(x + (q & 1) * h, y + (q >> 1) * h, log2 - 1);
            return;
        }
        if (t.x != x || t.y != y) throw engine::Error("fic: the transforms do not tile the plane");
        out_.encode(models_.scale[std::size_t(level)], t.scaleIndex + kMaxScaleIndex);
        if (t.scaleIndex != 0) {
            const DomainLattice lattice = domainLattice(paddedWidth_, paddedHeight_, log2, p_);
            out_.encodeUniform(std::uint32_t((t.domainY / lattice.step) * lattice.countX + t.domainX / lattice.step),
                               std::uint32_t(lattice.count()));
            out_.encode(models_.isometry, t.isometry);
        }
        out_.encode(t.scaleIndex == 0 ? models_.flatOffset : models_.mappedOffset, offsets_.residual(t.offsetIndex));
        ++next_;
    }

    const EncodedPlane& plane_;
    const CodingParameters& p_;
    ArithmeticEncoder& out_;
    PlaneModels models_;
    OffsetPredictor offsets_;
    int paddedWidth_, paddedHeight_;
    std::size_t next_ = 0;
};

class PlaneReader {
public:
    PlaneReader(EncodedPlane& plane, const CodingParameters& p, ArithmeticDecoder& in, const std::string& name)
        : plane_(plane), p_(p), in_(in), name_(name), models_(p), offsets_(p.offsetStep),
          paddedWidth_(paddedSide(plane.width, p)), paddedHeight_(paddedSide(plane.height, p)) {}

    void read() {
        const int side = 1 << p_.maxRangeLog2;
        for (int y = 0; y < paddedHeight_; y += side)
            for (int x = 0; x < paddedWidth_; x += side) block(x, y, p_.maxRangeLog2);
    }

private:
    void block(int x, int y, int log2) {
        // Every symbol is valid by construction of the models; only running out of data is
        // an error (checked per block, so a cut file stops early).
        if (in_.bitsPastEnd() > kAllowedBitsPastEnd) throw FormatError(name_ + ": truncated: the coded maps end early");
        const int level = log2 - p_.minRangeLog2;
        if (log2 > p_.minRangeLog2 && in_.decode(models_.split[std::size_t(level)]) == 1) {
            const int h = 1 << (log2 - 1);
            for (int q = 0; q < 4; ++q) block(x + (q & 1) * h, y + (q >> 1) * h, log2 - 1);
            return;
        }
        Transform t;
        t.x = x;
        t.y = y;
        t.sizeLog2 = log2;
        t.scaleIndex = in_.decode(models_.scale[std::size_t(level)]) - kMaxScaleIndex;
        if (t.scaleIndex != 0) {
            const DomainLattice lattice = domainLattice(paddedWidth_, paddedHeight_, log2, p_);
            if (lattice.count() == 0) throw FormatError(name_ + ": corrupt: a map refers to a domain in a plane too small for one");
            const int d = int(in_.decodeUniform(std::uint32_t(lattice.count())));
            t.domainX = d % lattice.countX * lattice.step;
            t.domainY = d / lattice.countX * lattice.step;
            t.isometry = in_.decode(models_.isometry);
        }
        t.offsetIndex = offsets_.value(in_.decode(t.scaleIndex == 0 ? models_.flatOffset : models_.mappedOffset));
        plane_.transforms.push_back(t);
    }

    EncodedPlane& plane_;
    const CodingParameters& p_;
    ArithmeticDecoder& in_;
    const std::string& name_;
    PlaneModels models_;
    OffsetPredictor offsets_;
    int paddedWidth_, paddedHeight_;
};

void put16(std::vector<std::uint8_t>& b, std::uint32_t v) {
    b.push_back(std::uint8_t(v));
    b.push_back(std::uint8_t(v >> 8));
}
void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
    put16(b, v & 0xFFFFu);
    put16(b, v >> 16);
}
std::uint32_t get16(const std::uint8_t* p) { return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8; }
std::uint32_t get32(const std::uint8_t* p) { return get16(p) | get16(p + 2) << 16; }

void checkParameters(const CodingParameters& p, const std::string& name) {
    const auto fail = [&](const std::string& what) { throw FormatError(name + ": corrupt header: " + what); };
    if (p.minRangeLog2 < kMinRangeLog2 || p.minRangeLog2 > kMaxRangeLog2)
        fail("smallest range size 2^" + std::to_string(p.minRangeLog2) + " outside 2^" + std::to_string(kMinRangeLog2) + "..2^" +
             std::to_string(kMaxRangeLog2));
    if (p.maxRangeLog2 < p.minRangeLog2 || p.maxRangeLog2 > kMaxRangeLog2)
        fail("largest range size 2^" + std::to_string(p.maxRangeLog2) + " outside 2^" + std::to_string(p.minRangeLog2) + "..2^" +
             std::to_string(kMaxRangeLog2));
    if (p.domainStepShift < 0 || p.domainStepShift > 3) fail("domain step shift " + std::to_string(p.domainStepShift) + " outside 0..3");
    if (p.offsetStep < 1 || p.offsetStep > 16) fail("brightness step " + std::to_string(p.offsetStep) + " outside 1..16");
}

}  // namespace

std::vector<std::uint8_t> serialize(const EncodedImage& image) {
    checkParameters(image.parameters, "fic");
    engine::checkImageSize(image.width, image.height);
    const std::vector<int> sides = planeSides(image);
    if (image.planes.size() * 2 != sides.size()) throw engine::Error("fic: wrong number of planes for the colour model");
    ArithmeticEncoder encoder;
    for (std::size_t p = 0; p < image.planes.size(); ++p) {
        if (image.planes[p].width != sides[2 * p] || image.planes[p].height != sides[2 * p + 1])
            throw engine::Error("fic: plane size does not match the image size");
        PlaneWriter(image.planes[p], image.parameters, encoder).write();
    }
    const std::vector<std::uint8_t> payload = encoder.finish();

    std::vector<std::uint8_t> bytes(std::begin(kMagic), std::end(kMagic));
    put16(bytes, kFormatVersion);
    bytes.push_back(std::uint8_t(image.colour));
    bytes.push_back(std::uint8_t(image.parameters.minRangeLog2));
    bytes.push_back(std::uint8_t(image.parameters.maxRangeLog2));
    bytes.push_back(std::uint8_t(image.parameters.domainStepShift));
    bytes.push_back(std::uint8_t(image.parameters.offsetStep));
    bytes.push_back(0);
    put32(bytes, std::uint32_t(image.width));
    put32(bytes, std::uint32_t(image.height));
    put32(bytes, std::uint32_t(payload.size()));
    bytes.insert(bytes.end(), payload.begin(), payload.end());
    put32(bytes, crc32(bytes.data(), bytes.size()));
    return bytes;
}

FileInfo parseInfo(const std::vector<std::uint8_t>& bytes, const std::string& name) {
    const std::size_t minimum = kHeaderBytes + kChecksumBytes;
    if (bytes.size() < 4 || !std::equal(std::begin(kMagic), std::end(kMagic), bytes.begin()))
        throw FormatError(name + ": not a .fic file (no 0x89 FIC magic number)");
    if (bytes.size() < minimum)
        throw FormatError(name + ": truncated: " + std::to_string(bytes.size()) + " bytes, a .fic file has at least " +
                          std::to_string(minimum));
    FileInfo info;
    info.version = std::uint16_t(get16(&bytes[4]));
    if (info.version != kFormatVersion)
        throw FormatError(name + ": format version " + std::to_string(info.version) + " is not supported (this reader knows version " +
                          std::to_string(kFormatVersion) + ")");
    const std::uint32_t payload = get32(&bytes[20]);
    info.fileBytes = bytes.size();
    if (payload > bytes.size() - minimum)
        throw FormatError(name + ": truncated: the header announces " + std::to_string(payload) + " bytes of coded maps, the file holds " +
                          std::to_string(bytes.size() - minimum));
    if (payload < bytes.size() - minimum)
        throw FormatError(name + ": corrupt: " + std::to_string(bytes.size() - minimum - payload) +
                          " bytes more than the header announces");
    const std::uint32_t stored = get32(&bytes[bytes.size() - kChecksumBytes]);
    if (crc32(bytes.data(), bytes.size() - kChecksumBytes) != stored) throw FormatError(name + ": corrupt: CRC-32 checksum mismatch");

    // From here on the file is as written, or forged with a matching checksum: check every
    // field against the limits before anything is allocated from it.
    if (bytes[6] > std::uint8_t(ColourModel::YCbCr420)) throw FormatError(name + ": corrupt header: unknown colour model " + std::to_string(bytes[6]));
    info.colour = ColourModel(bytes[6]);
    info.parameters.minRangeLog2 = bytes[7];
    info.parameters.maxRangeLog2 = bytes[8];
    info.parameters.domainStepShift = bytes[9];
    info.parameters.offsetStep = bytes[10];
    checkParameters(info.parameters, name);
    const std::uint32_t width = get32(&bytes[12]), height = get32(&bytes[16]);
    if (width == 0 || height == 0 || width > std::uint32_t(engine::kMaxImageSide) || height > std::uint32_t(engine::kMaxImageSide) ||
        std::uint64_t(width) * height > std::uint64_t(engine::kMaxImagePixels))
        throw FormatError(name + ": corrupt header: image size " + std::to_string(width) + "x" + std::to_string(height) +
                          " outside the limits (1.." + std::to_string(engine::kMaxImageSide) + " a side, " +
                          std::to_string(engine::kMaxImagePixels) + " pixels)");
    info.width = int(width);
    info.height = int(height);
    info.payloadBytes = payload;
    return info;
}

EncodedImage parse(const std::vector<std::uint8_t>& bytes, const std::string& name) {
    const FileInfo info = parseInfo(bytes, name);
    EncodedImage image;
    image.width = info.width;
    image.height = info.height;
    image.colour = info.colour;
    image.parameters = info.parameters;
    const std::vector<int> sides = planeSides(image);
    ArithmeticDecoder decoder(bytes.data() + kHeaderBytes, info.payloadBytes);
    for (std::size_t p = 0; p * 2 < sides.size(); ++p) {
        EncodedPlane& plane = image.planes.emplace_back();
        plane.width = sides[2 * p];
        plane.height = sides[2 * p + 1];
        PlaneReader(plane, image.parameters, decoder, name).read();
    }
    if (decoder.bitsPastEnd() > kAllowedBitsPastEnd) throw FormatError(name + ": truncated: the coded maps end early");
    return image;
}

EncodedImage readFile(const std::filesystem::path& path) {
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error) throw engine::Error(path.string() + ": cannot read: " + error.message());
    if (size > kMaxFileBytes)
        throw FormatError(path.string() + ": " + std::to_string(size) + " bytes, more than a .fic file may have (" +
                          std::to_string(kMaxFileBytes) + ")");
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
        throw engine::Error(path.string() + ": cannot read");
    return parse(bytes, path.string());
}

void writeFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
    engine::writeAtomically(path, [&](const std::filesystem::path& temporary) {
        std::ofstream out(temporary, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        out.close();
        if (!out) throw engine::Error(path.string() + ": cannot write");
    });
}

}  // namespace fic

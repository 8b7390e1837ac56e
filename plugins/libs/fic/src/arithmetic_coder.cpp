#include "arithmetic_coder.h"

namespace fic {

namespace {

constexpr std::uint32_t kHalf = 0x80000000u;
constexpr std::uint32_t kQuarter = 0x40000000u;
constexpr std::uint32_t kThreeQuarters = 0xC0000000u;
// encodeUniform codes values in pieces of at most 16 bits, so totals stay below 2^16 + 1.
constexpr int kUniformBits = 16;

}  // namespace

AdaptiveModel::AdaptiveModel(int symbols) : frequencies_(std::size_t(symbols), 1), total_(std::uint32_t(symbols)) {}

std::uint32_t AdaptiveModel::below(int symbol) const {
    std::uint32_t sum = 0;
    for (int i = 0; i < symbol; ++i) sum += frequencies_[std::size_t(i)];
    return sum;
}

int AdaptiveModel::find(std::uint32_t target, std::uint32_t& symbolLow) const {
    std::uint32_t sum = 0;
    const int last = symbols() - 1;
    for (int i = 0; i < last; ++i) {
        if (target < sum + frequencies_[std::size_t(i)]) {
            symbolLow = sum;
            return i;
        }
        sum += frequencies_[std::size_t(i)];
    }
    symbolLow = sum;
    return last;
}

void AdaptiveModel::update(int symbol) {
    frequencies_[std::size_t(symbol)] += kIncrement;
    total_ += kIncrement;
    if (total_ >= kMaxTotal) {
        total_ = 0;
        for (std::uint32_t& f : frequencies_) {
            f = (f + 1) / 2;
            total_ += f;
        }
    }
}

void ArithmeticEncoder::emit(int bit) {
    current_ = std::uint8_t((current_ << 1) | bit);
    if (++bitsInCurrent_ == 8) {
        bytes_.push_back(current_);
        current_ = 0;
        bitsInCurrent_ = 0;
    }
}

void ArithmeticEncoder::encodeInterval(std::uint32_t low, std::uint32_t high, std::uint32_t total) {
    const std::uint64_t range = std::uint64_t(high_) - low_ + 1;
    high_ = low_ + std::uint32_t(range * high / total - 1);
    low_ = low_ + std::uint32_t(range * low / total);
    for (;;) {
        if (high_ < kHalf) {
            emit(0);
            for (; pending_ > 0; --pending_) emit(1);
        } else if (low_ >= kHalf) {
            emit(1);
            for (; pending_ > 0; --pending_) emit(0);
            low_ -= kHalf;
            high_ -= kHalf;
        } else if (low_ >= kQuarter && high_ < kThreeQuarters) {
            ++pending_;
            low_ -= kQuarter;
            high_ -= kQuarter;
        } else {
            break;
        }
        low_ <<= 1;
        high_ = (high_ << 1) | 1u;
    }
}

void ArithmeticEncoder::encode(AdaptiveModel& model, int symbol) {
    const std::uint32_t low = model.below(symbol);
    encodeInterval(low, low + model.frequency(symbol), model.total());
    model.update(symbol);
}

void ArithmeticEncoder::encodeUniform(std::uint32_t value, std::uint32_t count) {
    // Most significant piece first; each piece is uniform over its own range.
    if (count <= (1u << kUniformBits)) {
        if (count > 1) encodeInterval(value, value + 1, count);
        return;
    }
    const std::uint32_t highCount = ((count - 1) >> kUniformBits) + 1;
    encodeInterval(value >> kUniformBits, (value >> kUniformBits) + 1, highCount);
    const std::uint32_t lowPart = value & ((1u << kUniformBits) - 1);
    encodeInterval(lowPart, lowPart + 1, 1u << kUniformBits);
}

std::vector<std::uint8_t> ArithmeticEncoder::finish() {
    ++pending_;
    if (low_ < kQuarter) {
        emit(0);
        for (; pending_ > 0; --pending_) emit(1);
    } else {
        emit(1);
        for (; pending_ > 0; --pending_) emit(0);
    }
    while (bitsInCurrent_ != 0) emit(0);
    return std::move(bytes_);
}

ArithmeticDecoder::ArithmeticDecoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    for (int i = 0; i < 32; ++i) value_ = (value_ << 1) | std::uint32_t(nextBit());
}

int ArithmeticDecoder::nextBit() {
    if (bitPosition_ >= size_ * 8) {
        ++bitsPastEnd_;
        return 0;
    }
    const int bit = (data_[bitPosition_ / 8] >> (7 - bitPosition_ % 8)) & 1;
    ++bitPosition_;
    return bit;
}

std::uint32_t ArithmeticDecoder::target(std::uint32_t total) const {
    const std::uint64_t range = std::uint64_t(high_) - low_ + 1;
    const std::uint64_t t = ((std::uint64_t(value_) - low_ + 1) * total - 1) / range;
    // Only a corrupt code can point past the total; keep the symbol in range.
    return t < total ? std::uint32_t(t) : total - 1;
}

void ArithmeticDecoder::consume(std::uint32_t low, std::uint32_t high, std::uint32_t total) {
    const std::uint64_t range = std::uint64_t(high_) - low_ + 1;
    high_ = low_ + std::uint32_t(range * high / total - 1);
    low_ = low_ + std::uint32_t(range * low / total);
    for (;;) {
        if (high_ < kHalf) {
        } else if (low_ >= kHalf) {
            low_ -= kHalf;
            high_ -= kHalf;
            value_ -= kHalf;
        } else if (low_ >= kQuarter && high_ < kThreeQuarters) {
            low_ -= kQuarter;
            high_ -= kQuarter;
            value_ -= kQuarter;
        } else {
            break;
        }
        low_ <<= 1;
        high_ = (high_ << 1) | 1u;
        value_ = (value_ << 1) | std::uint32_t(nextBit());
    }
}

int ArithmeticDecoder::decode(AdaptiveModel& model) {
    std::uint32_t low = 0;
    const int symbol = model.find(target(model.total()), low);
    consume(low, low + model.frequency(symbol), model.total());
    model.update(symbol);
    return symbol;
}

std::uint32_t ArithmeticDecoder::decodeUniform(std::uint32_t count) {
    if (count <= (1u << kUniformBits)) {
        if (count <= 1) return 0;
        const std::uint32_t v = target(count);
        consume(v, v + 1, count);
        return v;
    }
    const std::uint32_t highCount = ((count - 1) >> kUniformBits) + 1;
    const std::uint32_t high = target(highCount);
    consume(high, high + 1, highCount);
    const std::uint32_t low = target(1u << kUniformBits);
    consume(low, low + 1, 1u << kUniformBits);
    // A corrupt code may combine pieces beyond count; the caller's range check would not
    // know, so clamp here.
    const std::uint32_t value = (high << kUniformBits) | low;
    return value < count ? value : count - 1;
}

}  // namespace fic

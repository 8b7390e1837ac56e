#pragma once

// A small adaptive arithmetic coder: 32-bit integer arithmetic with bit output (Witten, Neal
// and Cleary, "Arithmetic coding for data compression", CACM 1987), and frequency models
// that learn as they code.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fic {

// Symbol frequencies that grow with every coded symbol and are halved when their total
// reaches kMaxTotal, so recent statistics count more.
class AdaptiveModel {
public:
    static constexpr std::uint32_t kMaxTotal = 1 << 16;
    explicit AdaptiveModel(int symbols);

    int symbols() const { return int(frequencies_.size()); }
    std::uint32_t total() const { return total_; }
    // Cumulative frequency of the symbols below `symbol`.
    std::uint32_t below(int symbol) const;
    std::uint32_t frequency(int symbol) const { return frequencies_[std::size_t(symbol)]; }
    // The symbol whose cumulative interval holds `target` (< total()).
    int find(std::uint32_t target, std::uint32_t& symbolLow) const;
    void update(int symbol);

private:
    static constexpr std::uint32_t kIncrement = 24;
    std::vector<std::uint32_t> frequencies_;
    std::uint32_t total_ = 0;
};

class ArithmeticEncoder {
public:
    void encode(AdaptiveModel& model, int symbol);
    // value < count with all values equally likely (count >= 1, any size).
    void encodeUniform(std::uint32_t value, std::uint32_t count);
    // Ends the code; the bytes are complete after this.
    std::vector<std::uint8_t> finish();

private:
    void encodeInterval(std::uint32_t low, std::uint32_t high, std::uint32_t total);
    void emit(int bit);
    std::uint32_t low_ = 0, high_ = 0xFFFFFFFFu;
    std::uint32_t pending_ = 0;
    std::vector<std::uint8_t> bytes_;
    std::uint8_t current_ = 0;
    int bitsInCurrent_ = 0;
};

class ArithmeticDecoder {
public:
    ArithmeticDecoder(const std::uint8_t* data, std::size_t size);
    int decode(AdaptiveModel& model);
    std::uint32_t decodeUniform(std::uint32_t count);
    // Bits read past the end of the data (the decoder looks 32 bits ahead; more than that
    // means the code was cut short).
    std::size_t bitsPastEnd() const { return bitsPastEnd_; }

private:
    std::uint32_t target(std::uint32_t total) const;
    void consume(std::uint32_t low, std::uint32_t high, std::uint32_t total);
    int nextBit();
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t bitPosition_ = 0;
    std::size_t bitsPastEnd_ = 0;
    std::uint32_t low_ = 0, high_ = 0xFFFFFFFFu, value_ = 0;
};

}  // namespace fic

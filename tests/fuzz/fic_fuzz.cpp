// .fic files (plugins/libs/fic): the header checks, the arithmetic-coded maps
// (file_format.cpp) and the decoder (decoder.cpp) at the file's size and at a size that
// resamples.

#include "fic_fuzz_support.h"

#include <fic/decoder.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::uint8_t> bytes = engine_fuzz::forgedFic(data, size);
    engine_fuzz::expectOnlyEngineErrors([&] {
        const fic::EncodedImage encoded = fic::parse(bytes);
        if (long(encoded.width) * encoded.height > engine_fuzz::kMaxDecodedPixels) return;
        fic::decode(encoded);
        fic::DecodeOptions resampled;
        resampled.width = 1 + int(size % 64);
        fic::decode(encoded, resampled);
    });
    return 0;
}

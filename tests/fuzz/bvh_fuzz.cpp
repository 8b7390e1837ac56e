// BVH motion capture (plugins/character/bvh_import.cpp).

#include "fuzz_support.h"

#include <bvh_import.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path file = engine_fuzz::writeInput("fuzz.bvh", data, size);
    engine_fuzz::expectOnlyEngineErrors([&] { character::importBvh(file); });
    return 0;
}

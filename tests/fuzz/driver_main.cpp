// The main of the fuzz targets when ENGINE_FUZZ_RUNTIME names a runtime that has libFuzzer
// without its main (docs/testing.md, "Fuzzing"): libFuzzer's own command line.

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int LLVMFuzzerRunDriver(int* argc, char*** argv, int (*callback)(const std::uint8_t*, std::size_t));

int main(int argc, char** argv) { return LLVMFuzzerRunDriver(&argc, &argv, LLVMFuzzerTestOneInput); }

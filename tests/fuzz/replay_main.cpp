// The main of the fuzz targets in the normal build (docs/testing.md, "Fuzzing"): every file of
// the folders and files named on the command line, in sorted order, runs once through
// LLVMFuzzerTestOneInput, as libFuzzer runs a corpus. A crash, a sanitizer report or an
// exception the target does not accept ends the process and fails the test; so does finding
// no input at all (a mistyped corpus path would otherwise pass).
//
// Memory is capped as libFuzzer caps it (-rss_limit_mb=2048, tools/fuzz), so that an input
// making a parser allocate what its file cannot justify fails here too instead of exhausting
// the machine: under AddressSanitizer an allocation over 2 GiB is an error, otherwise the
// process's address space is limited to 4 GiB (the largest image the engine allows is 1 GiB),
// so that such an allocation throws std::bad_alloc, which no target accepts.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <sys/resource.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=2048"; }
#endif

int main(int argc, char** argv) {
#if !defined(__SANITIZE_ADDRESS__)
    const rlimit limit{rlim_t(4) << 30, rlim_t(4) << 30};
    if (setrlimit(RLIMIT_AS, &limit) != 0) std::perror("setrlimit");
#endif
    std::vector<std::filesystem::path> inputs;
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path arg = argv[i];
        if (std::filesystem::is_directory(arg)) {
            for (const auto& entry : std::filesystem::recursive_directory_iterator(arg))
                if (entry.is_regular_file()) inputs.push_back(entry.path());
        } else if (std::filesystem::is_regular_file(arg)) {
            inputs.push_back(arg);
        } else {
            std::fprintf(stderr, "%s: no such file or folder\n", argv[i]);
            return 2;
        }
    }
    std::sort(inputs.begin(), inputs.end());
    if (inputs.empty()) {
        std::fprintf(stderr, "no inputs to replay\n");
        return 2;
    }
    for (const std::filesystem::path& path : inputs) {
        std::ifstream in(path, std::ios::binary);
        const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        std::fprintf(stderr, "replaying %s (%zu bytes)\n", path.c_str(), bytes.size());
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    std::printf("replayed %zu inputs\n", inputs.size());
    return 0;
}

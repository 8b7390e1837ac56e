// writeAtomically: the file appears whole when the writer succeeds, and neither it nor a
// temporary remains when the writer fails.

#include "shading_test_support.h"

#include <engine/atomic_file.h>
#include <engine/error.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

std::size_t entriesIn(const fs::path& folder) { return std::size_t(std::distance(fs::directory_iterator(folder), fs::directory_iterator())); }

TEST(AtomicFile, AppearsWholeOnlyWhenTheWriterSucceeds) {
    const engine::test::TempDir dir;
    const fs::path path = dir.path() / "out.txt";
    {
        std::ofstream(path) << "old";
    }
    fs::path seenTemporary;
    engine::writeAtomically(path, [&](const fs::path& temporary) {
        seenTemporary = temporary;
        EXPECT_EQ(temporary.parent_path(), path.parent_path()) << "in the same folder, so the rename is atomic";
        EXPECT_EQ(temporary.extension(), ".txt");
        EXPECT_FALSE(fs::exists(temporary));
        std::ofstream(temporary) << "new";
        std::ifstream current(path);
        EXPECT_EQ(std::string(std::istreambuf_iterator<char>(current), {}), "old") << "until renamed, the old file stays";
    });
    std::ifstream written(path);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(written), {}), "new");
    EXPECT_FALSE(fs::exists(seenTemporary));
    EXPECT_EQ(entriesIn(dir.path()), 1u);

    // A writer that fails half-way leaves the old file and no temporary.
    EXPECT_THROW(engine::writeAtomically(path,
                                         [](const fs::path& temporary) {
                                             std::ofstream(temporary) << "half";
                                             throw std::runtime_error("disk full");
                                         }),
                 std::runtime_error);
    std::ifstream kept(path);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "new");
    EXPECT_EQ(entriesIn(dir.path()), 1u);

    // A folder that does not exist: the error names the file, nothing is left.
    EXPECT_THROW(engine::writeAtomically(dir.path() / "missing" / "x.txt", [](const fs::path& temporary) { std::ofstream(temporary) << "x"; }),
                 engine::Error);
}

}  // namespace

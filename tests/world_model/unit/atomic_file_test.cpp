#include "octoclear/world_model/atomic_file.h"

#include <gtest/gtest.h>

#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReadsBackExactly) {
  const fs::path dir = octoclear::test::scratchDir("atomic_file");
  const std::string bytes("a\0b\nc", 5);
  octoclear::writeFileAtomic(dir / "x.bin", bytes);
  EXPECT_EQ(octoclear::readFile(dir / "x.bin"), bytes);
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, FailedWriterLeavesNoFile) {
  const fs::path dir = octoclear::test::scratchDir("atomic_file_fail");
  EXPECT_THROW(octoclear::writeViaTemporary(dir / "y.txt", [](const fs::path&) {
                 throw octoclear::Error("boom");
               }),
               octoclear::Error);
  EXPECT_FALSE(fs::exists(dir / "y.txt"));
}

TEST(AtomicFile, MissingFileNamesThePath) {
  try {
    octoclear::readFile("/nonexistent/octoclear.json");
    FAIL();
  } catch (const octoclear::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/octoclear.json"), std::string::npos);
  }
}

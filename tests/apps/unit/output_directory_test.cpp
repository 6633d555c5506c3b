// The --out directory of `scene` and `reach` (apps/src/core/output_directory.h): created when
// absent, an empty one accepted, a non-empty one only with --overwrite, a file refused.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/output_directory.h"
#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
using octoclear::apps::prepareOutputDirectory;

namespace {
std::string messageOf(const fs::path& out, bool overwrite) {
  try {
    prepareOutputDirectory(out, overwrite, "scene files");
  } catch (const octoclear::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(OutputDirectory, AnAbsentDirectoryIsCreatedWithItsParents) {
  const fs::path out = octoclear::test::scratchDir("output_directory_absent") / "a" / "b";
  prepareOutputDirectory(out, false, "files");
  EXPECT_TRUE(fs::is_directory(out));
}

TEST(OutputDirectory, ANonEmptyDirectoryNeedsOverwriteAndKeepsItsFiles) {
  const fs::path out = octoclear::test::scratchDir("output_directory_full");
  prepareOutputDirectory(out, false, "files");  // empty: accepted
  std::ofstream(out / "scene.json") << "{}";
  EXPECT_EQ(messageOf(out, false), "--out: '" + out.string() +
                                       "' exists and is not empty; pass --overwrite to replace its scene files");
  EXPECT_EQ(messageOf(out, true), "");
  EXPECT_TRUE(fs::exists(out / "scene.json"));  // the command replaces its files itself
}

TEST(OutputDirectory, AFileIsNoDirectory) {
  const fs::path file = octoclear::test::scratchDir("output_directory_file") / "plain";
  std::ofstream(file) << "x";
  EXPECT_EQ(messageOf(file, true), "--out: '" + file.string() + "' exists and is not a directory");
  EXPECT_EQ(messageOf(file / "below", false).rfind("--out: cannot create '" + (file / "below").string() + "': ", 0), 0u);
}

// The --out directory of every command (apps/src/core/output_directory.h): required, created
// when absent, an empty one taken, a non-empty one refused unless --overwrite (its own outputs
// removed) or --resume (kept), a file refused, and an input of the run never removed or named as
// an output, whatever the mode.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/output_directory.h"
#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
using octoclear::apps::ExistingOutput;
using octoclear::apps::prepareOutputDirectory;

namespace {
const std::vector<std::string> kOutputs{"plan.json", "plan.txt", "plan.png"};

/// The message prepareOutputDirectory throws, "" when it accepts.
std::string messageOf(const fs::path& dir, ExistingOutput mode, const std::vector<fs::path>& inputs = {}) {
  try {
    prepareOutputDirectory(dir, mode, kOutputs, inputs, "--overwrite to replace its plan files");
  } catch (const octoclear::Error& e) {
    return e.what();
  }
  return "";
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(OutputDirectory, AnEmptyPathIsRefused) {
  for (ExistingOutput mode : {ExistingOutput::Refuse, ExistingOutput::Overwrite, ExistingOutput::Resume})
    EXPECT_EQ(messageOf("", mode), "--out: an output directory is required, got ''");
}

TEST(OutputDirectory, AMissingDirectoryIsCreatedWithItsParents) {
  const fs::path out = octoclear::test::scratchDir("output_directory_missing") / "a" / "b";
  EXPECT_EQ(messageOf(out, ExistingOutput::Refuse), "");
  EXPECT_TRUE(fs::is_directory(out));
}

TEST(OutputDirectory, AnEmptyDirectoryIsTakenWithoutOverwrite) {
  const fs::path out = octoclear::test::scratchDir("output_directory_empty");
  EXPECT_EQ(messageOf(out, ExistingOutput::Refuse), "");
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(OutputDirectory, ANonEmptyDirectoryIsRefusedNamingWhatToPass) {
  const fs::path out = octoclear::test::scratchDir("output_directory_full");
  write(out / "notes.txt", "mine");
  write(out / "plan.json", "old");
  EXPECT_EQ(messageOf(out, ExistingOutput::Refuse),
            "--out: '" + out.string() +
                "' exists and is not empty; pass --overwrite to replace its plan files, or choose another --out");
  EXPECT_EQ(read(out / "notes.txt"), "mine");
  EXPECT_EQ(read(out / "plan.json"), "old");
}

TEST(OutputDirectory, OverwriteRemovesOnlyTheCommandsOutputsAndKeepsInputs) {
  const fs::path root = octoclear::test::scratchDir("output_directory_overwrite");
  const fs::path out = root / "out";
  fs::create_directories(out);
  write(out / "plan.json", "old");
  write(out / "plan.png", "old");
  write(out / "notes.txt", "mine");
  write(out / "scene.json", "the input");  // an input of the run inside --out, not an output name
  write(root / "elsewhere.txt", "kept");
  fs::create_symlink(root / "elsewhere.txt", out / "plan.txt");  // an output that links to a non-input
  EXPECT_EQ(messageOf(out, ExistingOutput::Overwrite, {out / "scene.json"}), "");
  EXPECT_FALSE(fs::exists(out / "plan.json"));
  EXPECT_FALSE(fs::exists(out / "plan.png"));
  EXPECT_FALSE(fs::exists(fs::symlink_status(out / "plan.txt")));  // the link goes, not what it names
  EXPECT_EQ(read(root / "elsewhere.txt"), "kept");
  EXPECT_EQ(read(out / "notes.txt"), "mine");
  EXPECT_EQ(read(out / "scene.json"), "the input");
}

TEST(OutputDirectory, ResumeKeepsEverything) {
  const fs::path out = octoclear::test::scratchDir("output_directory_resume");
  write(out / "plan.json", "half done");
  write(out / "notes.txt", "mine");
  EXPECT_EQ(messageOf(out, ExistingOutput::Resume), "");
  EXPECT_EQ(read(out / "plan.json"), "half done");
  EXPECT_EQ(read(out / "notes.txt"), "mine");
}

TEST(OutputDirectory, AFileInTheWayIsRefused) {
  const fs::path root = octoclear::test::scratchDir("output_directory_file");
  const fs::path file = root / "plain";
  write(file, "x");
  for (ExistingOutput mode : {ExistingOutput::Refuse, ExistingOutput::Overwrite, ExistingOutput::Resume})
    EXPECT_EQ(messageOf(file, mode),
              "--out: '" + file.string() + "' exists and is not a directory; choose another --out");
  EXPECT_EQ(messageOf(file / "below", ExistingOutput::Refuse),
            "--out: cannot create the directory '" + (file / "below").string() + "': Not a directory");
  EXPECT_EQ(read(file), "x");
}

TEST(OutputDirectory, AnInputNamedAsAnOutputIsRefusedInEveryMode) {
  const fs::path root = octoclear::test::scratchDir("output_directory_input");
  const fs::path out = root / "out";
  fs::create_directories(out);
  write(root / "scene.json", "the scene");
  write(out / "plan.json", "the scene, copied");
  fs::create_symlink(root / "scene.json", out / "plan.txt");
  fs::create_hard_link(root / "scene.json", out / "plan.png");
  for (ExistingOutput mode : {ExistingOutput::Refuse, ExistingOutput::Overwrite, ExistingOutput::Resume}) {
    // The input under its own name, through a symbolic link, through a hard link.
    EXPECT_EQ(messageOf(out, mode, {out / "plan.json"}),
              "--out: writing '" + (out / "plan.json").string() + "' would replace the input '" +
                  (out / "plan.json").string() +
                  "'; inputs are never overwritten (not even with --overwrite); choose another output");
    const std::string linked = messageOf(out, mode, {root / "scene.json"});
    EXPECT_EQ(linked.rfind("--out: writing '" + (out / "plan.txt").string() + "' would replace the input '" +
                               (root / "scene.json").string() + "'",
                           0),
              0u)
        << linked;
    fs::remove(out / "plan.txt");
    EXPECT_NE(messageOf(out, mode, {root / "scene.json"}).find("'" + (out / "plan.png").string() + "'"),
              std::string::npos);
    fs::create_symlink(root / "scene.json", out / "plan.txt");
  }
  EXPECT_EQ(read(out / "plan.json"), "the scene, copied");
  EXPECT_EQ(read(root / "scene.json"), "the scene");
  EXPECT_EQ(read(out / "plan.png"), "the scene");
}

TEST(OutputDirectory, AnOldOutputThatCannotBeRemovedIsNamed) {
  const fs::path out = octoclear::test::scratchDir("output_directory_stuck");
  fs::create_directories(out / "plan.png" / "inside");
  const std::string m = messageOf(out, ExistingOutput::Overwrite);
  EXPECT_EQ(m.rfind("--out: cannot remove the old output '" + (out / "plan.png").string() + "': ", 0), 0u) << m;
  EXPECT_TRUE(fs::is_directory(out / "plan.png" / "inside"));
}

#include "octoclear/world_model/file_guard.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
using octoclear::Error;

namespace {
std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FileGuard, SamePathSeesLinksDotsAndHardLinks) {
  const fs::path dir = octoclear::test::scratchDir("file_guard_same");
  octoclear::writeFileAtomic(dir / "a.json", "{}");
  fs::create_symlink(dir / "a.json", dir / "link.json");
  fs::create_hard_link(dir / "a.json", dir / "hard.json");
  fs::create_directories(dir / "sub");
  EXPECT_TRUE(octoclear::samePath(dir / "a.json", dir / "link.json"));
  EXPECT_TRUE(octoclear::samePath(dir / "a.json", dir / "hard.json"));
  EXPECT_TRUE(octoclear::samePath(dir / "sub" / ".." / "a.json", dir / "a.json"));
  EXPECT_FALSE(octoclear::samePath(dir / "a.json", dir / "b.json"));
  // A path that does not exist yet is compared by its resolved spelling.
  EXPECT_TRUE(octoclear::samePath(dir / "sub" / ".." / "new.txt", dir / "new.txt"));
  EXPECT_FALSE(octoclear::samePath("", dir / "a.json"));
}

TEST(FileGuard, RefusesOutputsThatAreInputs) {
  const fs::path dir = octoclear::test::scratchDir("file_guard_refuse");
  octoclear::writeFileAtomic(dir / "scene.json", "{}");
  fs::create_directories(dir / "out");
  fs::create_symlink(dir / "scene.json", dir / "out" / "plan.json");
  const std::string m = messageOf([&] {
    octoclear::refuseOverwritingInputs({dir / "out" / "plan.json"}, {dir / "scene.json"}, "--out");
  });
  EXPECT_NE(m.find("--out: writing '"), std::string::npos) << m;
  EXPECT_NE(m.find("would replace the input"), std::string::npos) << m;
  EXPECT_NO_THROW(octoclear::refuseOverwritingInputs({dir / "out" / "plan.txt"}, {dir / "scene.json"}, "--out"));
  EXPECT_THROW(octoclear::refuseInputDirectory(dir / "out" / "..", {dir / "scene.json"}, "--out"), Error);
  EXPECT_NO_THROW(octoclear::refuseInputDirectory(dir / "out", {dir / "scene.json"}, "--out"));
}

TEST(FileGuard, RefusesFifosAndDirectories) {
  const fs::path dir = octoclear::test::scratchDir("file_guard_fifo");
  ASSERT_EQ(::mkfifo((dir / "f.pcd").c_str(), 0600), 0);
  EXPECT_NE(messageOf([&] { octoclear::requireRegularFile(dir / "f.pcd", "--cloud"); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { (void)octoclear::readFile(dir / "f.pcd"); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(messageOf([&] { octoclear::requireRegularFile(dir, "--cloud"); }).find("is a directory"), std::string::npos);
  EXPECT_NE(messageOf([&] { octoclear::requireRegularFile(dir / "none", "--cloud"); }).find("file not found"),
            std::string::npos);
}

TEST(FileGuard, JsonNestingIsBoundedWithLineAndField) {
  EXPECT_NO_THROW(octoclear::checkJsonText(R"({"a": [[1, 2], {"b": "[[[[ in a string"}]})", "x.json"));
  const std::string deep = "{\n\"field_m\": " + std::string(500000, '[') + std::string(500000, ']') + "}";
  const std::string m = messageOf([&] { octoclear::checkJsonText(deep, "x.json"); });
  EXPECT_EQ(m.rfind("x.json:2: arrays and objects nested more than 100 deep (in field 'field_m')", 0), 0u) << m;
  std::string ok = std::string(100, '[') + std::string(100, ']');
  EXPECT_NO_THROW(octoclear::checkJsonText(ok, "x.json"));
  EXPECT_THROW(octoclear::checkJsonText("[" + ok + "]", "x.json"), Error);
}

TEST(FileGuard, JsonNumbersBeyondADoubleNameTheField) {
  const std::string m = messageOf([&] { octoclear::checkJsonText("{\n \"a\": 1,\n \"x_m\": -1e999\n}", "s.json"); });
  EXPECT_EQ(m, "s.json:3: field 'x_m': the number -1e999 is beyond the range of a double (about 1.8e308)");
  EXPECT_NO_THROW(octoclear::checkJsonText(R"({"tiny": 1e-400, "big": 1.7e308, "s": "1e999"})", "s.json"));
  EXPECT_THROW(octoclear::checkJsonText("[" + std::string(400, '9') + "]", "s.json"), Error);
}

// `bench --shard I/N` and `bench merge`: the shards partition the jobs, the merge equals the
// one-machine bench (time columns, host and command aside), a killed shard resumes, and shards
// of different settings, missing or repeated shards are refused.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "e2e_cli_support.h"

namespace octoclear::test {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> bench(const fs::path& out, const std::string& shard = "", const std::string& scenes = "3") {
  std::vector<std::string> a{"bench", "--objects", "15,20", "--scenes", scenes, "--methods", "ngr,srivastava",
                             "--motion", "point-arm", "--out", out.string()};
  if (!shard.empty()) {
    a.push_back("--shard");
    a.push_back(shard);
  }
  return a;
}

/// summary.md without what may differ between runs of the same settings: the command, the
/// host / jobs / wall time line and the time table.
std::string deterministicSummary(const fs::path& p) {
  std::string out;
  bool in_times = false;
  for (const auto& line : readLines(p)) {
    if (line.rfind("## ", 0) == 0) in_times = line.find("Time per run") != std::string::npos;
    if (in_times && line.rfind("| ", 0) == 0 && line.rfind("| method", 0) != 0) continue;
    if (line.rfind("- command:", 0) == 0 || line.rfind("- version", 0) == 0) continue;
    out += line + "\n";
  }
  return out;
}

std::set<std::string> jobKeys(const fs::path& csv) {
  std::set<std::string> keys;
  const auto lines = readLines(csv);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csvSplit(lines[i]);
    keys.insert(f[0] + "/" + f[1] + "/" + f[2]);
  }
  return keys;
}

class BenchShard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratchDir("bench_shard_" + std::to_string(::getpid())));
    local_ = new CommandResult(runOctoclear(bench(*dir_ / "local"), *dir_));
    for (int i = 1; i <= 2; ++i)
      shards_.push_back(runOctoclear(bench(*dir_ / ("s" + std::to_string(i)), std::to_string(i) + "/2"), *dir_));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    delete local_;
    shards_.clear();
  }
  static fs::path* dir_;
  static CommandResult* local_;
  static std::vector<CommandResult> shards_;
};
fs::path* BenchShard::dir_ = nullptr;
CommandResult* BenchShard::local_ = nullptr;
std::vector<CommandResult> BenchShard::shards_;

TEST_F(BenchShard, ShardsPartitionTheJobsAndMergeEqualsTheLocalRun) {
  ASSERT_EQ(local_->exit_code, 0) << local_->err;
  for (const auto& s : shards_) ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto k1 = jobKeys(*dir_ / "s1" / "runs.csv"), k2 = jobKeys(*dir_ / "s2" / "runs.csv");
  EXPECT_FALSE(k1.empty());
  EXPECT_FALSE(k2.empty());
  for (const auto& k : k1) EXPECT_EQ(k2.count(k), 0u) << k << " in both shards";
  std::set<std::string> both = k1;
  both.insert(k2.begin(), k2.end());
  EXPECT_EQ(both, jobKeys(*dir_ / "local" / "runs.csv"));
  EXPECT_FALSE(fs::exists(*dir_ / "s1" / "summary.md")) << "a shard makes no summary of its own";

  const fs::path merged = *dir_ / "merged";
  const auto m = runOctoclear({"bench", "merge", (*dir_ / "s2").string(), (*dir_ / "s1").string(), "--out",
                               merged.string()},
                              *dir_);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(deterministicCsv(merged / "runs.csv"), deterministicCsv(*dir_ / "local" / "runs.csv"));
  EXPECT_EQ(deterministicSummary(merged / "summary.md"), deterministicSummary(*dir_ / "local" / "summary.md"));
  EXPECT_TRUE(slurp(merged / "summary.png") == slurp(*dir_ / "local" / "summary.png")) << "summary.png differs";
  EXPECT_EQ(slurp(merged / "bench.json"), slurp(*dir_ / "local" / "bench.json"));
}

TEST_F(BenchShard, AKilledShardResumesFromItsJournal) {
  ASSERT_EQ(shards_[0].exit_code, 0) << shards_[0].err;
  const fs::path cut = *dir_ / "cut";
  fs::create_directories(cut);
  fs::copy_file(*dir_ / "s1" / "bench.json", cut / "bench.json");
  const auto journal = readLines(*dir_ / "s1" / "runs.journal");
  ASSERT_GE(journal.size(), 4u);
  {
    std::ofstream j(cut / "runs.journal", std::ios::binary);
    for (int i = 0; i < 3; ++i) j << journal[i] << "\n";
    j << journal[3].substr(0, 10);  // a half-written line, as a kill leaves it
  }
  auto args = bench(cut, "1/2");
  args.push_back("--resume");
  const auto r = runOctoclear(args, *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 of " + std::to_string(journal.size() - 1) + " jobs already in the journal"), std::string::npos)
      << r.err;
  EXPECT_EQ(deterministicCsv(cut / "runs.csv"), deterministicCsv(*dir_ / "s1" / "runs.csv"));
  // The other shard's settings are refused for this journal.
  auto other = bench(cut, "2/2");
  other.push_back("--resume");
  const auto o = runOctoclear(other, *dir_);
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("shard"), std::string::npos) << o.err;
}

TEST_F(BenchShard, MergeRefusesMismatchedMissingAndRepeatedShards) {
  ASSERT_EQ(shards_[0].exit_code, 0) << shards_[0].err;
  const fs::path d = *dir_ / "refuse";
  fs::create_directories(d);
  // A shard 2/2 of other settings (2 scenes per size instead of 3).
  const auto other = runOctoclear(bench(d / "other2", "2/2", "2"), d);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  auto merge = [&](const std::vector<fs::path>& dirs) {
    std::vector<std::string> a{"bench", "merge"};
    for (const auto& x : dirs) a.push_back(x.string());
    a.push_back("--out");
    a.push_back((d / "m").string());
    return runOctoclear(a, d);
  };
  auto r = merge({*dir_ / "s1", d / "other2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("scenes = 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("must share every setting"), std::string::npos) << r.err;
  r = merge({*dir_ / "s1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 2/2 is missing"), std::string::npos) << r.err;
  r = merge({*dir_ / "s1", *dir_ / "s1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("are both shard 1/2"), std::string::npos) << r.err;
  r = merge({*dir_ / "local"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a shard"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "m"));
  const auto bad = runOctoclear(bench(d / "x", "3/2"), d);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("expected I/N with 1 <= I <= N"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace octoclear::test

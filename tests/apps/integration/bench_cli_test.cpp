// `octoclear bench` from the command line: a tiny benchmark (2 sizes x 2 scenes x 2 methods),
// its files, --jobs 2 equal to --jobs 1, resuming after an interruption, refusing to mix
// results, --repeats and the put-down ratio's interval.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "e2e_cli_support.h"

extern char** environ;

namespace octoclear::test {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> tinyBench(const fs::path& out, int jobs) {
  // The point-arm motion level keeps this test of the bench machinery fast.
  return {"bench", "--objects", "15,20", "--scenes", "2", "--methods", "ngr,srivastava",
          "--motion", "point-arm", "--jobs", std::to_string(jobs), "--out", out.string()};
}

std::vector<std::string> tinyBenchRepeats(const fs::path& out, int repeats, int jobs = 1) {
  auto args = tinyBench(out, jobs);
  args.push_back("--repeats");
  args.push_back(std::to_string(repeats));
  return args;
}

/// runs.csv as rows of named fields.
std::vector<std::map<std::string, std::string>> csvRows(const fs::path& p) {
  const auto lines = readLines(p);
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const auto header = csvSplit(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csvSplit(lines[i]);
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < f.size(); ++c) row[header[c]] = f[c];
    rows.push_back(row);
  }
  return rows;
}

/// The put-down ratio ngr / srivastava at `objects` from runs.csv: paired (scene, repeat) units,
/// the number of units and of distinct scenes, the sums of put-downs.
struct CsvRatio {
  int units = 0, scenes = 0;
  double ngr = 0, srivastava = 0;
};
CsvRatio ratioFromCsv(const fs::path& csv, const std::string& objects) {
  std::map<std::pair<std::string, std::string>, std::map<std::string, double>> by_unit;
  for (const auto& r : csvRows(csv))
    if (r.at("objects") == objects && r.at("validated") == "1")
      by_unit[{r.at("scene"), r.at("repeat")}][r.at("method")] = std::stod(r.at("obstacle_moves"));
  CsvRatio out;
  std::set<std::string> scenes;
  for (const auto& [unit, m] : by_unit)
    if (m.size() == 2) {
      ++out.units;
      scenes.insert(unit.first);
      out.ngr += m.at("ngr");
      out.srivastava += m.at("srivastava");
    }
  out.scenes = static_cast<int>(scenes.size());
  return out;
}

/// Checks summary.md's ratio row at `objects` against the runs: "| 15 | n | scenes | r [lo, hi] |"
/// with r = the ratio of the paired means and lo <= r <= hi, or "–" when it is undefined.
void expectRatioRow(const std::string& md, const CsvRatio& c, const std::string& objects) {
  ASSERT_NE(md.find("### Put-down ratio vs srivastava [95% CI]"), std::string::npos) << md;
  const std::string prefix = "| " + objects + " | " + std::to_string(c.units) + " | " +
                             std::to_string(c.scenes) + " | ";
  const auto at = md.find(prefix, md.find("### Put-down ratio vs srivastava"));
  ASSERT_NE(at, std::string::npos) << "expected '" << prefix << "' in\n" << md;
  const std::string cell = md.substr(at + prefix.size(), md.find('\n', at) - at - prefix.size());
  if (c.scenes < 2 || c.srivastava == 0) {
    EXPECT_EQ(cell, "– |") << md;
    return;
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_match(cell, m, std::regex(R"(([0-9.]+) \[([0-9.]+), ([0-9.]+|–)\] \|)")))
      << "not 'ratio [low, high]': '" << cell << "'";
  char expected[32];
  std::snprintf(expected, sizeof expected, "%.2f", c.ngr / c.srivastava);
  EXPECT_EQ(m[1].str(), expected) << md;
  EXPECT_LE(std::stod(m[2].str()), std::stod(m[1].str())) << cell;
  if (m[3].str() != "–") {
    EXPECT_GE(std::stod(m[3].str()), std::stod(m[1].str())) << cell;
  }
}

/// The reference run, made once for the whole suite (it is the slowest part).
class BenchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs each test in its own process, in parallel.
    ref_dir_ = new fs::path(scratchDir("bench_cli_ref_" + std::to_string(::getpid())));
    const fs::path out = *ref_dir_ / "out";
    ref_result_ = new CommandResult(runOctoclear(tinyBench(out, 1), *ref_dir_));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*ref_dir_, ec);
    delete ref_dir_;
    delete ref_result_;
  }
  static fs::path refOut() { return *ref_dir_ / "out"; }
  static fs::path* ref_dir_;
  static CommandResult* ref_result_;
};
fs::path* BenchCli::ref_dir_ = nullptr;
CommandResult* BenchCli::ref_result_ = nullptr;

// The paired comparison keeps only the scenes where every method's plan was validated; the
// columns added later come after "host", so older readers of runs.csv keep working.
TEST_F(BenchCli, SummaryHasAPairedComparisonAndAppendedColumns) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const auto lines = readLines(refOut() / "runs.csv");
  ASSERT_GT(lines.size(), 1u);
  const auto header = csvSplit(lines[0]);
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(col("host"), header.size());
  EXPECT_EQ(col("time_capped"), col("host") + 1);
  EXPECT_EQ(col("obstructions_dropped"), col("host") + 2);
  EXPECT_EQ(col("base_moves_merged"), col("host") + 3);
  EXPECT_EQ(col("repeat"), col("host") + 4);
  EXPECT_EQ(col("plan_seed"), col("host") + 5);
  // scene -> method -> moved, validated rows of 15 objects
  std::map<std::string, std::map<std::string, double>> by_scene;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csvSplit(lines[i]);
    EXPECT_EQ(f[col("time_capped")], "0") << lines[i];
    EXPECT_EQ(f[col("repeat")], "0") << "one repeat by default: " << lines[i];
    EXPECT_EQ(f[col("plan_seed")], f[col("seed")]) << "repeat 0 plans with the scene's seed: " << lines[i];
    if (f[col("objects")] == "15" && f[col("validated")] == "1")
      by_scene[f[col("scene")]][f[col("method")]] = std::stod(f[col("obstacles_moved")]);
  }
  int n = 0;
  double ngr = 0, sri = 0;
  for (const auto& [scene, m] : by_scene)
    if (m.size() == 2) {
      ++n;
      ngr += m.at("ngr");
      sri += m.at("srivastava");
    }
  const std::string md = slurp(refOut() / "summary.md");
  EXPECT_NE(md.find("## Paired comparison"), std::string::npos) << md;
  char row[128];
  if (n > 0)
    std::snprintf(row, sizeof row, "| 15 | %d | %.2f / ", n, ngr / n);
  else
    std::snprintf(row, sizeof row, "| 15 | 0 | – |");
  EXPECT_NE(md.find(row), std::string::npos) << "expected '" << row << "' in\n" << md;
  if (n > 0) {
    std::snprintf(row, sizeof row, "| %.2f / ", sri / n);
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
  // The ratio of put-downs with its interval, in summary.md and on the terminal.
  for (const char* objects : {"15", "20"})
    expectRatioRow(md, ratioFromCsv(refOut() / "runs.csv", objects), objects);
  EXPECT_NE(ref_result_->out.find("put-down ratio vs srivastava [95% CI]"), std::string::npos)
      << ref_result_->out;
  EXPECT_EQ(md.find("repeats:"), std::string::npos) << "no repeats line for one repeat";
}

// Every scene planned twice by every method: repeat 0 is the bench without --repeats, repeat 1
// plans the same scene with its own seed, and the pairs are (scene, repeat).
TEST_F(BenchCli, RepeatsPlanTheSameScenesAgainWithTheirOwnSeeds) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_repeats");
  const auto r = runOctoclear(tinyBenchRepeats(dir / "out", 2, 2), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csvRows(dir / "out" / "runs.csv");
  ASSERT_EQ(rows.size(), 2u * 2 * 2 * 2) << "one row per size, scene, repeat and method";
  // Job order: objects, scene, repeat, method; the scene's seed for both repeats.
  const char* order[][4] = {{"15", "0", "0", "ngr"}, {"15", "0", "0", "srivastava"},
                            {"15", "0", "1", "ngr"}, {"15", "0", "1", "srivastava"},
                            {"15", "1", "0", "ngr"}};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(rows[i].at("objects"), order[i][0]) << i;
    EXPECT_EQ(rows[i].at("scene"), order[i][1]) << i;
    EXPECT_EQ(rows[i].at("repeat"), order[i][2]) << i;
    EXPECT_EQ(rows[i].at("method"), order[i][3]) << i;
  }
  int repeat1 = 0;
  for (const auto& row : rows) {
    const std::uint64_t seed = std::stoull(row.at("seed")), rep = std::stoull(row.at("repeat"));
    EXPECT_EQ(row.at("plan_seed"), std::to_string(seed + 1000003ull * rep)) << "documented rule";
    EXPECT_EQ(row.at("seed"), std::to_string(1000 * std::stoi(row.at("objects")) + std::stoi(row.at("scene")) + 1))
        << "the scene's seed does not change with the repeat";
    EXPECT_NE(row.at("status"), "error");
    EXPECT_NE(row.at("status"), "internal_error");
    repeat1 += rep == 1;
  }
  EXPECT_EQ(repeat1, 8);
  // Repeat 0 is the run without --repeats, field for field (times and host aside).
  const auto all = deterministicCsv(dir / "out" / "runs.csv");
  const auto header = csvSplit(readLines(dir / "out" / "runs.csv")[0]);
  const auto repeat_col = std::find(header.begin(), header.end(), "repeat") - header.begin();
  std::vector<std::string> repeat0{all[0]};
  const auto lines = readLines(dir / "out" / "runs.csv");
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (csvSplit(lines[i])[repeat_col] == "0") repeat0.push_back(all[i]);
  EXPECT_EQ(repeat0, deterministicCsv(refOut() / "runs.csv"));
  // The settings and the journal name the repeats.
  EXPECT_NE(slurp(dir / "out" / "bench.json").find("\"repeats\": 2"), std::string::npos);
  const auto journal = readLines(dir / "out" / "runs.journal");
  ASSERT_EQ(journal.size(), 17u);
  EXPECT_EQ(journal[0].rfind("octoclear.bench.journal/2 config=", 0), 0u) << journal[0];
  // The summary pairs (scene, repeat) and bootstraps over scenes.
  const std::string md = slurp(dir / "out" / "summary.md");
  EXPECT_NE(md.find("--repeats 2"), std::string::npos) << "the command line";
  EXPECT_NE(md.find("repeats: every scene planned 2 times"), std::string::npos) << md;
  EXPECT_NE(md.find("(scene, repeat) units"), std::string::npos) << md;
  const std::string success = md.substr(md.find("## Success"));
  EXPECT_TRUE(std::regex_search(success, std::regex(R"(\| ngr \(paper's method\) \| \d / \d / 4 \| \d / \d / 4 \|)")))
      << "success counts every repeat: " << success;
  for (const char* objects : {"15", "20"}) {
    const CsvRatio c = ratioFromCsv(dir / "out" / "runs.csv", objects);
    EXPECT_LE(c.scenes, 2);
    EXPECT_LE(c.units, 4);
    expectRatioRow(md, c, objects);
  }
  EXPECT_NE(r.out.find("put-down ratio vs srivastava [95% CI]"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(" repeat=1 "), std::string::npos) << "progress names the repeat: " << r.err;
}

TEST_F(BenchCli, ResumesABenchWithRepeats) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_repeats_resume");
  const auto full = runOctoclear(tinyBenchRepeats(dir / "full", 2), dir);
  ASSERT_EQ(full.exit_code, 0) << full.err;
  // Interrupted after 5 rows: the first scene's 4 plannings and one of the next.
  fs::create_directories(dir / "cut");
  fs::copy_file(dir / "full" / "bench.json", dir / "cut" / "bench.json");
  const auto journal = readLines(dir / "full" / "runs.journal");
  ASSERT_EQ(journal.size(), 17u);
  {
    std::ofstream j(dir / "cut" / "runs.journal", std::ios::binary);
    for (int i = 0; i < 6; ++i) j << journal[i] << "\n";
  }
  auto args = tinyBenchRepeats(dir / "cut", 2);
  args.push_back("--resume");
  const auto r = runOctoclear(args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("5 of 16 jobs already in the journal"), std::string::npos) << r.err;
  EXPECT_EQ(deterministicCsv(dir / "cut" / "runs.csv"), deterministicCsv(dir / "full" / "runs.csv"));
}

TEST_F(BenchCli, RefusesToResumeWithOtherRepeats) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_other_repeats");
  fs::copy(refOut(), dir / "out");
  auto args = tinyBenchRepeats(dir / "out", 2);
  args.push_back("--resume");
  const auto r = runOctoclear(args, dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("repeats = 1, this command has 2"), std::string::npos) << r.err;
  EXPECT_EQ(deterministicCsv(dir / "out" / "runs.csv"), deterministicCsv(refOut() / "runs.csv"))
      << "the results are left alone";
}

TEST_F(BenchCli, WritesRowsSummaryAndPicture) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  for (const char* f : {"bench.json", "runs.journal", "runs.csv", "summary.md", "summary.png"})
    EXPECT_TRUE(fs::exists(refOut() / f)) << f;
  const auto lines = readLines(refOut() / "runs.csv");
  ASSERT_EQ(lines.size(), 1u + 2 * 2 * 2) << "header + one row per size, scene and method";
  const auto header = csvSplit(lines[0]);
  for (const char* col : {"objects", "scene", "method", "seed", "success", "validated",
                          "obstacles_moved", "moved_twice", "replans", "task_planner_calls",
                          "motion_planner_calls", "t_plan_ms", "t_total_ms", "version", "host"})
    EXPECT_NE(std::find(header.begin(), header.end(), col), header.end()) << col;
  // Rows in job order: objects, then scene, then method as given; seeds by the documented rule.
  const auto r0 = csvSplit(lines[1]), r1 = csvSplit(lines[2]), r7 = csvSplit(lines[8]);
  EXPECT_EQ(r0[0], "15");
  EXPECT_EQ(r0[1], "0");
  EXPECT_EQ(r0[2], "ngr");
  EXPECT_EQ(r0[3], "15001");
  EXPECT_EQ(r1[2], "srivastava");
  EXPECT_EQ(r1[3], "15001") << "every method runs on the same scene";
  EXPECT_EQ(r7[0], "20");
  EXPECT_EQ(r7[1], "1");
  EXPECT_EQ(r7[3], "20002");
  // Every job reached the planner: no generation or internal errors.
  const auto status_col = std::find(header.begin(), header.end(), "status") - header.begin();
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csvSplit(lines[i]);
    EXPECT_NE(f[status_col], "error") << lines[i];
    EXPECT_NE(f[status_col], "internal_error") << lines[i];
  }
  // summary.md's cell for (15, ngr) is the mean and sample std of the validated rows.
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::vector<double> moved;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csvSplit(lines[i]);
    if (f[col("objects")] == "15" && f[col("method")] == "ngr" && f[col("validated")] == "1")
      moved.push_back(std::stod(f[col("obstacles_moved")]));
  }
  std::string expected_cell = "–";
  if (!moved.empty()) {
    double mean = 0, var = 0;
    for (double m : moved) mean += m / moved.size();
    for (double m : moved) var += (m - mean) * (m - mean);
    const double sd = moved.size() > 1 ? std::sqrt(var / (moved.size() - 1)) : 0.0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f ± %.2f", mean, sd);
    expected_cell = buf;
  }
  const std::string md = slurp(refOut() / "summary.md");
  EXPECT_NE(md.find("| ngr (paper's method) | " + expected_cell + " |"), std::string::npos)
      << "expected the 15-object ngr cell " << expected_cell << " in\n" << md;
  EXPECT_NE(md.find("| method | 15 | 20 |"), std::string::npos) << md;
  EXPECT_NE(md.find("3.0"), std::string::npos) << "the paper's figure at 15 objects";
  EXPECT_NE(md.find("3.4"), std::string::npos) << "Srivastava's figure at 15 objects";
  const std::string png = slurp(refOut() / "summary.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Three 700-pixel panels (the third the put-down ratio, since srivastava is in the bench):
  // the IHDR width, big-endian at byte 16.
  const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[i])); };
  EXPECT_EQ((byte(16) << 24) | (byte(17) << 16) | (byte(18) << 8) | byte(19), 2100u);
  // The non-terminal progress display: one line per finished job.
  std::size_t progress_lines = 0;
  for (std::size_t p = ref_result_->err.find("bench: "); p != std::string::npos;
       p = ref_result_->err.find("bench: ", p + 1))
    ++progress_lines;
  EXPECT_EQ(progress_lines, 8u) << ref_result_->err;
}

TEST_F(BenchCli, TwoJobsGiveTheSameRowsAsOne) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_jobs2");
  const auto r = runOctoclear(tinyBench(dir / "out", 2), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(deterministicCsv(dir / "out" / "runs.csv"), deterministicCsv(refOut() / "runs.csv"));
}

// The larger scenes run first (the journal is in finishing order), runs.csv stays in job order.
TEST_F(BenchCli, LargerScenesRunFirstAndRunsCsvKeepsJobOrder) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const auto journal = readLines(refOut() / "runs.journal");
  ASSERT_EQ(journal.size(), 9u);
  std::vector<std::string> ran;
  for (std::size_t i = 1; i < journal.size(); ++i) ran.push_back(csvSplit(journal[i]).at(0));
  EXPECT_EQ(ran, (std::vector<std::string>{"20", "20", "20", "20", "15", "15", "15", "15"}));
  std::vector<std::string> listed;
  for (const auto& row : csvRows(refOut() / "runs.csv")) listed.push_back(row.at("objects") + "/" + row.at("scene"));
  EXPECT_EQ(listed, (std::vector<std::string>{"15/0", "15/0", "15/1", "15/1", "20/0", "20/0", "20/1", "20/1"}));
}

TEST_F(BenchCli, ResumeRedoesAHalfWrittenLineAndKeepsTheRest) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_resume_cut");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  // An interrupted run: bench.json, and a journal of 3 finished rows plus half of a fourth.
  fs::copy_file(refOut() / "bench.json", out / "bench.json");
  const auto journal = readLines(refOut() / "runs.journal");
  ASSERT_EQ(journal.size(), 9u);
  {
    std::ofstream j(out / "runs.journal", std::ios::binary);
    for (int i = 0; i < 4; ++i) j << journal[i] << "\n";
    j << journal[4].substr(0, journal[4].size() / 2);  // cut off mid-line
  }
  auto args = tinyBench(out, 1);
  args.push_back("--resume");
  const auto r = runOctoclear(args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 of 8 jobs already in the journal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("incomplete line"), std::string::npos) << r.err;
  EXPECT_EQ(deterministicCsv(out / "runs.csv"), deterministicCsv(refOut() / "runs.csv"));
  EXPECT_EQ(readLines(out / "runs.journal").size(), 9u) << "header + 8 whole rows, no fragment";
}

TEST_F(BenchCli, ResumesAfterTheProcessIsKilled) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_kill");
  const fs::path out = dir / "out";
  auto args = tinyBench(out, 1);
  std::vector<std::string> argv_s{octoclearBinary().string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Kill it (no chance to clean up) once two jobs are in the journal.
  bool killed = false;
  for (int i = 0; i < 6000; ++i) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) break;  // finished before we could kill it
    if (fs::exists(out / "runs.journal") && readLines(out / "runs.journal").size() >= 3) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!killed) GTEST_SKIP() << "the tiny bench finished before it could be killed";
  EXPECT_FALSE(fs::exists(out / "runs.csv")) << "no results file after a killed run";
  // Without --resume the directory is refused; with it the run completes.
  auto again = runOctoclear(args, dir);
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  args.push_back("--resume");
  const auto r = runOctoclear(args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("already in the journal"), std::string::npos) << r.err;
  EXPECT_EQ(deterministicCsv(out / "runs.csv"), deterministicCsv(refOut() / "runs.csv"));
}

TEST_F(BenchCli, RefusesToResumeWithOtherSettings) {
  ASSERT_EQ(ref_result_->exit_code, 0) << ref_result_->err;
  const fs::path dir = scratchDir("bench_cli_other");
  fs::copy(refOut(), dir / "out");
  const auto r = runOctoclear({"bench", "--objects", "15,25", "--scenes", "2", "--methods",
                               "ngr,srivastava", "--motion", "point-arm", "--out",
                               (dir / "out").string(), "--resume"},
                              dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("objects"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[15,20]"), std::string::npos) << r.err;
}

// optimal takes the ngr plan of the same scene and seed from the bench instead of planning it
// again: its rows are the same as in a bench without ngr.
TEST(BenchCliOptimal, OptimalRowsAreTheSameWithOrWithoutNgrBeforeIt) {
  const fs::path dir = scratchDir("bench_cli_optimal_ngr");
  auto bench = [&](const std::string& methods, const std::string& out) {
    return std::vector<std::string>{"bench", "--objects", "15,20", "--scenes", "2", "--methods", methods,
                                    "--motion", "point-arm", "--jobs", "1", "--out", (dir / out).string()};
  };
  const auto with = runOctoclear(bench("ngr,optimal", "with"), dir);
  ASSERT_EQ(with.exit_code, 0) << with.err;
  const auto alone = runOctoclear(bench("optimal", "alone"), dir);
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  auto optimalRows = [](const fs::path& csv) {
    std::vector<std::string> rows;
    for (const auto& r : deterministicCsv(csv))
      if (r.find("|optimal|") != std::string::npos) rows.push_back(r);
    return rows;
  };
  const auto a = optimalRows(dir / "with" / "runs.csv");
  EXPECT_EQ(a.size(), 4u);
  EXPECT_EQ(a, optimalRows(dir / "alone" / "runs.csv"));
}

TEST(BenchCliInput, RefusesANonEmptyOutputDirectory) {
  const fs::path dir = scratchDir("bench_cli_nonempty");
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "notes.txt") << "mine\n";
  const auto r = runOctoclear(tinyBench(dir / "out", 1), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not empty"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir / "out" / "notes.txt"), "mine\n");
}

TEST(BenchCliInput, BadFlagsAreBadInput) {
  const fs::path dir = scratchDir("bench_cli_bad");
  EXPECT_EQ(runOctoclear({"bench", "--methods", "astar", "--out", (dir / "o").string()}, dir).exit_code, 2);
  EXPECT_EQ(runOctoclear({"bench", "--scenes", "0", "--out", (dir / "o").string()}, dir).exit_code, 2);
  EXPECT_EQ(runOctoclear({"bench", "--objects", "15,x", "--out", (dir / "o").string()}, dir).exit_code, 2);
  EXPECT_EQ(runOctoclear({"bench", "--scenes", "1"}, dir).exit_code, 2) << "--out is required";
  EXPECT_EQ(runOctoclear({"bench", "--seed-base", "-1", "--out", (dir / "o").string()}, dir).exit_code, 2);
  const auto r = runOctoclear({"bench", "--overwrite", "--resume", "--out", (dir / "o").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
}

TEST(BenchCliInput, RepeatsMustBeAWholeNumberFromOne) {
  const fs::path dir = scratchDir("bench_cli_bad_repeats");
  for (const char* bad : {"0", "abc", "-1", "1.5", ""}) {
    const auto r = runOctoclear({"bench", "--scenes", "1", "--objects", "15", "--motion", "point-arm",
                                 "--repeats", bad, "--out", (dir / "o").string()},
                                dir);
    EXPECT_EQ(r.exit_code, 2) << "--repeats '" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("--repeats"), std::string::npos) << r.err;
    if (*bad) {
      EXPECT_NE(r.err.find("expected a whole number from 1"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "o" / "runs.csv")) << bad;
  }
}

TEST(BenchCliInput, HelpListsEveryFlagWithItsDefault) {
  const fs::path dir = scratchDir("bench_cli_help");
  const auto r = runOctoclear({"bench", "--help"}, dir);
  ASSERT_EQ(r.exit_code, 0);
  for (const char* flag : {"--objects", "--scenes", "--methods", "--perceive", "--preset",
                           "--seed-base", "--jobs", "--repeats", "--time-budget", "--max-replans", "--out",
                           "--overwrite", "--resume"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  EXPECT_NE(r.out.find("15,20,25,30,35,40"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seconds"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace octoclear::test

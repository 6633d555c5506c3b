// `plan --method optimal` and `bench --methods ...,optimal` end to end (point arm: fast).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace {

namespace fs = std::filesystem;
using octoclear::test::octoclearBinary;
using octoclear::test::scratchDir;

int runCli(const std::string& args, const fs::path& log) {
  const std::string cmd = octoclearBinary().string() + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(OptimalCli, PlanProvesTheOptimumAndValidates) {
  const fs::path dir = scratchDir("optimal_cli_plan");
  auto c = octoclear::world_model::generatorPreset("paper");
  c.objects = 20;
  c.seed = 11;
  const fs::path scene = dir / "scene.json";
  octoclear::world_model::saveScene(scene, octoclear::world_model::generateScene(c));
  const std::string args = "plan --scene " + scene.string() + " --motion point-arm --method optimal --no-timing --out ";
  ASSERT_EQ(runCli(args + (dir / "a").string(), dir / "log.txt"), 0) << octoclear::readFile(dir / "log.txt");
  const std::string log = octoclear::readFile(dir / "log.txt");
  EXPECT_NE(log.find("validator: valid"), std::string::npos) << log;
  EXPECT_NE(log.find("optimum: proven"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(octoclear::readFile(dir / "a" / "plan.json"));
  EXPECT_EQ(j["method"], "optimal");
  ASSERT_TRUE(j.contains("optimum"));
  EXPECT_TRUE(j["optimum"]["proven"].get<bool>());
  EXPECT_EQ(j["optimum"]["lower_bound"], j["optimum"]["upper_bound"]);
  EXPECT_EQ(j["optimum"]["upper_bound"], j["stats"]["obstacles_moved"]);
  EXPECT_NE(octoclear::readFile(dir / "a" / "plan.txt").find("Optimum: proven"), std::string::npos);
  // Same inputs, byte-identical files.
  ASSERT_EQ(runCli(args + (dir / "b").string(), dir / "log2.txt"), 0);
  EXPECT_EQ(octoclear::readFile(dir / "a" / "plan.json"), octoclear::readFile(dir / "b" / "plan.json"));
}

TEST(OptimalCli, ATinyBenchHasTheOptimumColumns) {
  const fs::path dir = scratchDir("optimal_cli_bench");
  fs::remove_all(dir / "b");
  const int rc = runCli("bench --objects 15 --scenes 2 --methods ngr,optimal --motion point-arm --jobs 1 --out " +
                            (dir / "b").string(),
                        dir / "log.txt");
  const std::string log = octoclear::readFile(dir / "log.txt");
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("against the optimum"), std::string::npos) << log;
  const std::string csv = octoclear::readFile(dir / "b" / "runs.csv");
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("opt_lower,opt_upper,opt_proven"), std::string::npos) << header;
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::string f;
    std::istringstream ls(line);
    while (std::getline(ls, f, ',')) out.push_back(f);
    return out;
  };
  const std::vector<std::string> cols = fields(header);
  const auto proven_col = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "opt_proven") - cols.begin());
  ASSERT_LT(proven_col, cols.size()) << header;
  int optimal_rows = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find(",optimal,") != std::string::npos) {
      ++optimal_rows;
      const std::vector<std::string> f = fields(line);
      ASSERT_LT(proven_col, f.size()) << line;
      EXPECT_EQ(f[proven_col], "1") << line;  // proven
    }
  EXPECT_EQ(optimal_rows, 2);
  const std::string md = octoclear::readFile(dir / "b" / "summary.md");
  EXPECT_NE(md.find("## Against the optimum"), std::string::npos);
}

}  // namespace

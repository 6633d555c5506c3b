// The IPC benchmark folder (../shared/pddl/ipc): every file parses and round-trips through
// the writer; the two smallest problems of each domain are solved and their plans validated.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "octoclear/pddl/pddl.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear_test_paths.h"

using namespace octoclear::pddl;
namespace fs = std::filesystem;

namespace {

struct DomainDir {
  fs::path dir;
  std::vector<fs::path> domains;   // files with "domain" in the name
  std::vector<fs::path> problems;  // the others, sorted
};

std::vector<DomainDir> ipcDomains() {
  std::vector<DomainDir> out;
  const fs::path root = octoclear::test::ipcDir();
  if (!fs::is_directory(root)) return out;
  for (const auto& e : fs::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    DomainDir d;
    d.dir = e.path();
    for (const auto& f : fs::directory_iterator(e.path())) {
      if (f.path().extension() != ".pddl") continue;
      (f.path().filename().string().find("domain") != std::string::npos ? d.domains : d.problems).push_back(f.path());
    }
    std::sort(d.domains.begin(), d.domains.end());
    std::sort(d.problems.begin(), d.problems.end());
    out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.dir < b.dir; });
  return out;
}

TEST(PddlIpc, EveryFileParsesAndRoundTrips) {
  auto dirs = ipcDomains();
  if (dirs.empty()) GTEST_SKIP() << "no IPC folder at " << octoclear::test::ipcDir() << " (shared data absent)";
  std::size_t problems = 0;
  for (const auto& d : dirs) {
    ASSERT_FALSE(d.domains.empty()) << d.dir;
    for (const auto& df : d.domains) {
      Domain dom = loadDomain(df);
      const std::string text = writeDomain(dom);
      EXPECT_TRUE(parseDomain(text, "written") == dom) << df;
      EXPECT_EQ(writeDomain(parseDomain(text, "written")), text) << df;
    }
    const Domain dom = loadDomain(d.dir / "domain.pddl");
    for (const auto& pf : d.problems) {
      Problem p = loadProblem(pf, dom);
      Problem q = parseProblem(writeProblem(p), "written", dom);
      EXPECT_TRUE(p == q) << pf;
      ++problems;
    }
  }
  EXPECT_GT(problems, 0u);
}

TEST(PddlIpc, SmallestProblemsSolveWithValidPlans) {
  auto dirs = ipcDomains();
  if (dirs.empty()) GTEST_SKIP() << "no IPC folder at " << octoclear::test::ipcDir() << " (shared data absent)";
  for (const auto& d : dirs) {
    const Domain dom = loadDomain(d.dir / "domain.pddl");
    std::vector<fs::path> probs = d.problems;
    std::stable_sort(probs.begin(), probs.end(), [](const fs::path& a, const fs::path& b) {
      return fs::file_size(a) < fs::file_size(b);
    });
    probs.resize(std::min<std::size_t>(2, probs.size()));
    for (const auto& pf : probs) {
      const Problem p = loadProblem(pf, dom);
      SearchConfig c;
      c.timeout_s = 60;
      SolveResult r = solve(dom, p, c);
      ASSERT_EQ(r.status, SolveStatus::Solved) << pf << ": " << r.message;
      ValidationResult v = validatePlan(dom, p, r.plan);
      EXPECT_TRUE(v.valid) << pf << ": " << v.reason;
      // The plan survives the IPC format.
      EXPECT_EQ(parsePlan(formatPlan(r.plan), "plan"), r.plan);
    }
  }
}

// A* finds the optimal plan length on the smallest gripper problem (11 = 4 balls: 2 trips
// of pick, pick, move, drop, drop, plus the move back between them).
TEST(PddlIpc, AstarIsOptimalOnSmallGripper) {
  const fs::path dir = octoclear::test::ipcDir() / "gripper";
  if (!fs::exists(dir / "prob01.pddl")) GTEST_SKIP() << "no gripper problems in the shared data";
  Domain d = loadDomain(dir / "domain.pddl");
  Problem p = loadProblem(dir / "prob01.pddl", d);
  SearchConfig c;
  c.planner = "astar";
  SolveResult r = solve(d, p, c);
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_EQ(r.plan.size(), 11u);
  EXPECT_TRUE(validatePlan(d, p, r.plan).valid);
}

}  // namespace

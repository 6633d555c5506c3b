// `octoclear pddl solve | validate` end to end, including the external planner adapter with
// small fake planner scripts written by the test.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "octoclear_test_paths.h"

namespace fs = std::filesystem;

namespace {

const char* kDomain = R"((define (domain line)
  (:requirements :strips :typing)
  (:types cell)
  (:predicates (at ?c - cell) (next ?a ?b - cell))
  (:action move :parameters (?from ?to - cell)
    :precondition (and (at ?from) (next ?from ?to))
    :effect (and (not (at ?from)) (at ?to))))
)";
const char* kProblem = R"((define (problem p) (:domain line)
  (:objects c0 c1 c2 c3 - cell)
  (:init (at c0) (next c0 c1) (next c1 c2) (next c2 c3))
  (:goal (at c3))))";

struct CliRun {
  int code = -1;
  std::string out, err;
};

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

CliRun run(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = octoclear::test::octoclearBinary().string() + " " + args + " 2>" + err.string();
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = read(err);
  return r;
}

class PddlCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = octoclear::test::scratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    write(dir_ / "domain.pddl", kDomain);
    write(dir_ / "problem.pddl", kProblem);
    files_ = (dir_ / "domain.pddl").string() + " " + (dir_ / "problem.pddl").string();
  }
  fs::path script(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / name;
    write(p, "#!/bin/sh\n" + body);
    fs::permissions(p, fs::perms::owner_all);
    return p;
  }
  fs::path dir_;
  std::string files_;
};

const std::string kPlan = "(move c0 c1)\n(move c1 c2)\n(move c2 c3)\n; cost = 3 (unit cost)\n";

TEST_F(PddlCli, SolvePrintsPlanAndWritesFile) {
  CliRun r = run(dir_, "pddl solve " + files_ + " --plan " + (dir_ / "plan.txt").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, kPlan);
  EXPECT_EQ(read(dir_ / "plan.txt"), kPlan);
  EXPECT_NE(r.err.find("status: solved"), std::string::npos) << r.err;
  // An existing plan file is not overwritten without --overwrite.
  r = run(dir_, "pddl solve " + files_ + " --plan " + (dir_ / "plan.txt").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  r = run(dir_, "pddl solve " + files_ + " --planner astar");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, kPlan);
}

TEST_F(PddlCli, ValidateSaysWhichStepFails) {
  write(dir_ / "good.txt", kPlan);
  write(dir_ / "bad.txt", "(move c0 c1)\n(move c2 c3)\n");
  CliRun r = run(dir_, "pddl validate " + files_ + " " + (dir_ / "good.txt").string());
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "plan valid: 3 steps, goal reached\n");
  r = run(dir_, "pddl validate " + files_ + " " + (dir_ / "bad.txt").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "plan invalid: step 2 (move c2 c3): precondition not satisfied: (at c2) is false\n");
}

TEST_F(PddlCli, BadPddlIsExitTwoWithPosition) {
  write(dir_ / "broken.pddl", "(define (problem p) (:domain line)\n  (:objects c0 - cell)\n  (:init (at c0) (nxt c0 c0))\n  (:goal (at c0)))");
  CliRun r = run(dir_, "pddl solve " + (dir_ / "domain.pddl").string() + " " + (dir_ / "broken.pddl").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir_ / "broken.pddl").string() + ":3:19: predicate 'nxt' is not declared in ':predicates'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(PddlCli, ExternalPlannerFfOutputIsReadAndValidated) {
  // A fake FF: checks it got the PDDL files, prints FF's format.
  const fs::path ff = script("fake-ff", "test -s \"$2\" && test -s \"$4\" || exit 9\n"
                                        "echo 'ff: found legal plan as follows'\necho\n"
                                        "echo 'step    0: MOVE C0 C1'\necho '        1: MOVE C1 C2'\necho '        2: MOVE C2 C3'\n");
  CliRun r = run(dir_, "pddl solve " + files_ + " --planner external --external '" + ff.string() + " -o {domain} -f {problem}'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, kPlan);
  EXPECT_NE(r.err.find("plan read from FF's output"), std::string::npos) << r.err;
}

TEST_F(PddlCli, ExternalPlannerPlanFileAndInvalidPlan) {
  const fs::path fd = script("fake-fd", "printf '(move c0 c1)\\n(move c1 c2)\\n(move c2 c3)\\n; cost = 3 (unit cost)\\n' > \"$1\"\n");
  CliRun r = run(dir_, "pddl solve " + files_ + " --planner external --external '" + fd.string() + " {plan} {domain} {problem}'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, kPlan);
  // A planner that returns a wrong plan: rejected with the validator's reason.
  const fs::path bad = script("fake-bad", "echo '(move c0 c2)'\n");
  r = run(dir_, "pddl solve " + files_ + " --planner external --external '" + bad.string() + " {domain} {problem}'");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("is invalid: step 1 (move c0 c2): precondition not satisfied: (next c0 c2) is false"), std::string::npos) << r.err;
  // A planner that hangs: timed out.
  const fs::path slow = script("fake-slow", "sleep 30\n");
  r = run(dir_, "pddl solve " + files_ + " --timeout 0.5 --planner external --external '" + slow.string() + " {domain}'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("status: timeout"), std::string::npos) << r.err;
}

TEST_F(PddlCli, MissingExternalPlannerIsAClearError) {
  CliRun r = run(dir_, "pddl solve " + files_ + " --planner external --external 'no-such-planner-xyz -o {domain} -f {problem}'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("external planner 'no-such-planner-xyz' is not installed"), std::string::npos) << r.err;
}

}  // namespace

// Regression from cloud to plan: each case of datasets/regression/cases.json runs the whole
// pipeline (`octoclear run`: perception, target choice, planning, validation) and its run.json
// is compared with the stored expectation datasets/regression/<case>.json, field by field.
// Cases whose input is absent (the recorded clouds of ../shared) are skipped, saying so.
// `scripts/update-regression.sh` rewrites the expectations (OCTOCLEAR_UPDATE_REGRESSION=1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../apps/integration/e2e_cli_support.h"

namespace octoclear::test {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct Case {
  std::string name;
  std::vector<std::string> args;   ///< after `octoclear run`, with ${datasets} and ${real}
  std::vector<std::string> needs;  ///< files that must exist, else the case is skipped
};

/// gtest prints a case by its name.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

fs::path regressionDir() { return datasetsDir() / "regression"; }

std::string expand(std::string s) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"${datasets}", datasetsDir().string()},
                                   {"${real}", realDatasetsDir().string()}}) {
    for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size()))
      s.replace(p, key.size(), value);
  }
  return s;
}

std::vector<Case> loadCases() {
  std::vector<Case> cases;
  const fs::path file = regressionDir() / "cases.json";
  if (!fs::exists(file)) return cases;
  const Json j = Json::parse(slurp(file));
  for (const auto& c : j.at("cases")) {
    Case k;
    k.name = c.at("name").get<std::string>();
    for (const auto& a : c.at("args")) k.args.push_back(a.get<std::string>());
    if (c.contains("needs"))
      for (const auto& n : c.at("needs")) k.needs.push_back(n.get<std::string>());
    cases.push_back(k);
  }
  return cases;
}

/// The compared fields of a run, from its run.json.
Json observed(const Json& run) {
  Json e;
  e["exit_code"] = run.at("exit_code");
  e["perception_status"] = run.at("perception_status");
  e["objects_found"] = run.at("objects_found");
  e["target_id"] = run.at("target_id");
  e["target_xy_m"] = run.contains("target_xy_m") ? run.at("target_xy_m") : Json(nullptr);
  e["plan_status"] = run.at("plan").at("status");
  e["plan_validated"] = run.at("plan").at("validated");
  e["plan_actions"] = run.at("plan").at("plan_actions");
  e["obstacles_moved"] = run.at("plan").at("obstacles_moved");
  e["moved_twice"] = run.at("plan").at("moved_twice");
  return e;
}

/// Positions are compared to 1 cm (perception's fits move a little with its tuning); all else
/// exactly.
bool sameValue(const std::string& key, const Json& a, const Json& b) {
  if (key == "target_xy_m" && a.is_array() && b.is_array() && a.size() == 2 && b.size() == 2)
    return std::abs(a[0].get<double>() - b[0].get<double>()) <= 0.01 &&
           std::abs(a[1].get<double>() - b[1].get<double>()) <= 0.01;
  return a == b;
}

std::string show(const Json& v) {
  if (v.is_array() && v.size() == 2 && v[0].is_number()) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(3) << "[" << v[0].get<double>() << ", " << v[1].get<double>() << "]";
    return s.str();
  }
  return v.dump();
}

class PipelineRegression : public ::testing::TestWithParam<Case> {};

TEST_P(PipelineRegression, MatchesTheStoredExpectation) {
  const Case& c = GetParam();
  for (const auto& n : c.needs)
    if (!fs::exists(expand(n))) GTEST_SKIP() << "input " << expand(n) << " is absent; case " << c.name << " skipped";
  const fs::path dir = scratchDir("regression_" + c.name);
  std::vector<std::string> args{"run"};
  for (const auto& a : c.args) args.push_back(expand(a));
  args.push_back("--out");
  args.push_back((dir / "out").string());
  const auto r = runOctoclear(args, dir);
  // 0 validated plan, 1 no plan, 3 a plan the validator rejects: all are outcomes the
  // expectation records; anything else (bad input, a crash) is a failure of the case itself.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 3)
      << "case " << c.name << ": octoclear run exited " << r.exit_code << "\n" << r.err;
  ASSERT_TRUE(fs::exists(dir / "out" / "run.json")) << "case " << c.name << ": no run.json\n" << r.err;
  const Json got = observed(Json::parse(slurp(dir / "out" / "run.json")));
  const fs::path expectation = regressionDir() / (c.name + ".json");

  const char* update = std::getenv("OCTOCLEAR_UPDATE_REGRESSION");
  if (update && std::string(update) == "1") {
    Json e;
    e["format"] = "octoclear.regression/1";
    e["case"] = c.name;
    std::string cmd = "octoclear run";
    for (const auto& a : c.args) cmd += " " + a;
    e["command"] = cmd;
    e["expected"] = got;
    std::ofstream(expectation) << e.dump(2) << "\n";
    std::cout << "updated " << expectation.string() << "\n";
    return;
  }
  ASSERT_TRUE(fs::exists(expectation))
      << "no expectation " << expectation << " for case " << c.name
      << "; create it with scripts/update-regression.sh";
  const Json want = Json::parse(slurp(expectation)).at("expected");
  std::ostringstream diff;
  int differing = 0;
  diff << std::left << std::setw(20) << "field" << std::setw(26) << "expected" << std::setw(26) << "got" << "\n";
  for (auto it = want.begin(); it != want.end(); ++it) {
    const Json g = got.contains(it.key()) ? got.at(it.key()) : Json("(absent)");
    const bool same = sameValue(it.key(), it.value(), g);
    differing += same ? 0 : 1;
    diff << std::setw(20) << it.key() << std::setw(26) << show(it.value()) << std::setw(26) << show(g)
         << (same ? "" : "<- differs") << "\n";
  }
  EXPECT_EQ(differing, 0) << "case " << c.name << " differs from " << expectation.string() << " ("
                          << differing << " field(s)):\n"
                          << diff.str() << "outputs kept in " << (dir / "out").string()
                          << "\nIf the change is intended, update the expectations with "
                             "scripts/update-regression.sh and commit them.";
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.name;
  for (auto& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Cases, PipelineRegression, ::testing::ValuesIn(loadCases()), caseName);

TEST(PipelineRegressionSetup, EveryCaseHasAnExpectationAndEveryExpectationACase) {
  const auto cases = loadCases();
  ASSERT_FALSE(cases.empty()) << "no cases in " << (regressionDir() / "cases.json");
  std::set<std::string> names;
  for (const auto& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "case " << c.name << " listed twice";
    EXPECT_TRUE(fs::exists(regressionDir() / (c.name + ".json"))) << c.name;
  }
  for (const auto& f : fs::directory_iterator(regressionDir())) {
    const std::string stem = f.path().stem().string();
    if (f.path().extension() == ".json" && stem != "cases") {
      EXPECT_TRUE(names.count(stem)) << f.path() << " belongs to no case in cases.json";
    }
  }
}

}  // namespace
}  // namespace octoclear::test

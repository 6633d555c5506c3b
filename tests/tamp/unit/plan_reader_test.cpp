// The plan.json reader against the inputs the fuzz target (tests/fuzz/fuzz_plan.cpp) found:
// every malformed field ends in octoclear::Error naming the file and the field, never a JSON
// library exception, an out-of-range conversion or a read past an array; a plan the reader
// accepts is validated without stepping along absurd trajectories. The cases are built from
// a seed plan of the fuzz corpus; the inputs the fuzzer wrote are in tests/fuzz/regressions/plan.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace octoclear::tamp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path fuzzDir() { return test::sourceDir() / "tests" / "fuzz"; }

/// The seed plan (point arm: pick an obstacle, put it down for clearance, pick the target, put
/// it into a goal region), parsed as JSON to be mutated.
json seedPlan() { return json::parse(readFile(fuzzDir() / "corpus" / "plan" / "clearance_goal_region.json")); }

/// The message of the Error planFromJson throws for `j` ("" when it reads the plan).
std::string readError(const json& j) {
  try {
    (void)planFromJson(j.dump(), "p.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

struct Case {
  const char* what;
  std::function<void(json&)> mutate;
  const char* message;  ///< a part of the expected message (after "p.json: ")
};

TEST(PlanReader, EveryMalformedFieldIsAnErrorNamingIt) {
  const std::vector<Case> cases = {
      {"status of the wrong type", [](json& j) { j["status"] = 5; }, "field 'status': expected a string"},
      {"method of the wrong type", [](json& j) { j["method"] = json::array(); }, "field 'method': expected a string"},
      {"unknown method", [](json& j) { j["method"] = "fastest"; }, "field 'method':"},
      {"target beyond int", [](json& j) { j["target"] = 1e300; }, "field 'target': expected an integer"},
      {"target integer beyond int", [](json& j) { j["target"] = 4294967296LL; }, "field 'target': expected an integer in [-2147483648, 2147483647], got 4294967296"},
      {"object as a float beyond int", [](json& j) { j["actions"][0]["object"] = 3.5e10; },
       "field 'actions[0].object': expected an integer"},
      {"negative seed", [](json& j) { j["seed"] = -1; }, "field 'seed': expected an unsigned 64-bit integer"},
      {"stats not an object", [](json& j) { j["stats"] = json::array({1, 2}); }, "field 'stats': expected a JSON object"},
      {"a counter of the wrong type", [](json& j) { j["stats"]["actions"] = "four"; },
       "field 'stats.actions': expected an integer"},
      {"a tcp point of two values", [](json& j) { j["actions"][0]["tcp_path_W"] = json::array({json::array({1, 2})}); },
       "field 'actions[0].tcp_path_W[0]': expected [x, y, z]"},
      {"a waypoint far away", [](json& j) { j["actions"][0]["arm_trajectory"][1][0] = 1e300; },
       "field 'actions[0].arm_trajectory[1][0]': the value 1e+300 is beyond +-1000"},
      {"a base far away", [](json& j) { j["initial_state"]["base"]["x"] = 1e4; },
       "field 'initial_state.base.x': the coordinate 10000 m is beyond +-50 m"},
      {"args not strings", [](json& j) { j["actions"][0]["args"] = json::array({1}); },
       "field 'actions[0].args[0]': expected a string"},
      {"arm_q not an array", [](json& j) { j["initial_state"]["arm_q"] = 3; },
       "field 'initial_state.arm_q': expected an array of joint values"},
      {"a contact index beyond int", [](json& j) { j["actions"][0]["arm_contact"] = json::array({0, 1e10}); },
       "field 'actions[0].arm_contact': expected [begin, end] waypoint indices"},
      {"time_capped not a bool", [](json& j) { j["time_capped"] = 1; }, "field 'time_capped': expected true or false"},
      {"a round of the wrong type", [](json& j) { j["rounds"][0]["learned"] = json::array({json::object()}); },
       "field 'rounds[0].learned[0]': expected a string"},
      {"an optimum counter beyond long", [](json& j) { j["optimum"] = {{"search_nodes", 1e30}}; },
       "field 'optimum.search_nodes': expected an integer"},
      {"put_down_region of the wrong type", [](json& j) { j["actions"][1]["put_down_region"] = 3; },
       "field 'actions[1].put_down_region': expected a string"},
      {"the quaternion far from unit scale", [](json& j) { j["actions"][0]["X_WG"]["quaternion_wxyz"][0] = 1e200; },
       "field 'actions[0].X_WG.quaternion_wxyz[0]': the quaternion component"},
  };
  ASSERT_EQ(readError(seedPlan()), "") << "the seed plan reads";
  for (const Case& c : cases) {
    json j = seedPlan();
    c.mutate(j);
    const std::string m = readError(j);
    EXPECT_NE(m.find(std::string("p.json: ") + c.message), std::string::npos) << c.what << ": " << m;
  }
}

/// The point arm, counting the arm paths it is asked to check.
class CountingArm : public PointArmMotion {
 public:
  using PointArmMotion::PointArmMotion;
  mutable int path_checks = 0;
  PathCheck checkArmPath(const WorldState& s, const ArmTrajectory& t) const override {
    ++path_checks;
    return PointArmMotion::checkArmPath(s, t);
  }
};

// A trajectory outside the joint limits is reported as such and not stepped along, so a value
// the reader still accepts (within +-kMaxPlanJointValue) cannot make the check long.
TEST(PlanReader, ATrajectoryOutsideTheJointLimitsIsNotSteppedAlong) {
  const world_model::Scene scene = world_model::loadScene(fuzzDir() / "plan_scene.json");
  ValidatorConfig vc;
  vc.require_goal = false;  // the seed plan puts the target into a goal region
  CountingArm whole(scene);
  EXPECT_TRUE(validatePlan(scene, planFromJson(seedPlan().dump()), whole, vc).valid);
  json j = seedPlan();
  j["actions"][0]["arm_trajectory"][1][0] = 900.0;  // the point arm's x joint, metres
  CountingArm mutated(scene);
  const ValidationReport r = validatePlan(scene, planFromJson(j.dump()), mutated, vc);
  EXPECT_TRUE(r.names(1, rule::kJointLimits)) << r.fullText();
  EXPECT_FALSE(r.names(1, rule::kCollision)) << r.fullText();
  EXPECT_GT(whole.path_checks, 0);
  EXPECT_LT(mutated.path_checks, whole.path_checks) << "step 1's arm path is not checked";
}

TEST(PlanReader, FuzzFoundInputsEndInAPlanOrAnError) {
  const world_model::Scene scene = world_model::loadScene(fuzzDir() / "plan_scene.json");
  const fs::path dir = fuzzDir() / "regressions" / "plan";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no fuzz-found plan inputs";
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    try {
      const PlanResult plan = planFromJson(readFile(e.path()), e.path().string());
      PointArmMotion geometry(scene);
      (void)validatePlan(scene, plan, geometry, ValidatorConfig{});
    } catch (const Error&) {
    }
    SUCCEED() << e.path();
  }
}

}  // namespace
}  // namespace octoclear::tamp

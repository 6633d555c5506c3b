// Problem generation with references, the compiled-in domain, PDDL export, and the exported
// problems solved by the embedded planner with validated plans.
#include <gtest/gtest.h>

#include <filesystem>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/pddl/parser.h"
#include "octoclear/pddl/planner.h"
#include "octoclear/pddl/validator.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/problem.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear_test_paths.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

TEST(ClearanceProblem, ReferencesAreNamedInThePapersStyle) {
  EXPECT_EQ(refs::graspBase(36), "ROBOT_GP_OBJECT36");
  EXPECT_EQ(refs::armMotionToGrasp(36), "LARM_MP_OBJECT36");
  EXPECT_EQ(refs::putDownLocation(36, 1), "TABLE1_LOC36");
  EXPECT_EQ(refs::putDownLocation(36, 2), "TABLE1_LOC36_2");
  EXPECT_EQ(refs::putDownBase("TABLE1_LOC36"), "ROBOT_PDP_TABLE1_LOC36");
  EXPECT_EQ(refs::putDownPose("TABLE1_LOC36"), "LARM_PDP_TABLE1_LOC36");
  EXPECT_EQ(refs::objectId("object12"), 12);
  EXPECT_FALSE(refs::objectId("OBJECTX").has_value());
  EXPECT_FALSE(refs::objectId("LGRIPPER").has_value());
}

TEST(ClearanceProblem, DomainHasThePapersActionsAndQuantifiers) {
  const std::string& d = clearanceDomainText();
  for (const char* s : {"(:action PickUp", "(:action PutDownGeneral", "(:action PutDownForClearance",
                        "(:action MoveBase", "(isClearanceLocation ?loc ?obs ?tar)",
                        "(forall (?o - movable) (not (obstructs ?o ?traj ?obj)))",
                        "(forall (?o - movable ?t - traj) (not (obstructs ?obj ?t ?o)))", "(not (obstacle ?obj))"})
    EXPECT_NE(d.find(s), std::string::npos) << s;
  const pddl::Domain dom = pddl::parseDomain(d, "clearance.pddl");
  (void)dom;
}

TEST(ClearanceProblem, TheFirstProblemKnowsNoObstacles) {
  const auto scene = test::oneBlockerScene();
  const std::string p = generateProblem(scene, SymbolicState::initial(scene), GoalSpec{1, false}, "first");
  EXPECT_EQ(p.find("(obstacle"), std::string::npos);
  EXPECT_EQ(p.find("(obstructs"), std::string::npos);
  EXPECT_EQ(p.find("(isClearanceLocation"), std::string::npos);
  EXPECT_NE(p.find("(:goal (graspedBy OBJECT1 LGRIPPER))"), std::string::npos);
  EXPECT_NE(p.find("(objectAt OBJECT36 LOC_OBJECT36)"), std::string::npos);
  EXPECT_NE(p.find("(isGrasp LARM_GP_OBJECT36 OBJECT36 LOC_OBJECT36)"), std::string::npos);
  EXPECT_NE(p.find("(isMotion LARM_MP_OBJECT36 ROBOT_GP_OBJECT36 LARM_GP_OBJECT36)"), std::string::npos);
  EXPECT_NE(p.find("(isMotion ROBOT_MP_OBJECT1 ROBOT_INIT_LOC ROBOT_GP_OBJECT1)"), std::string::npos);
  // Deterministic.
  EXPECT_EQ(p, generateProblem(scene, SymbolicState::initial(scene), GoalSpec{1, false}, "first"));
}

TEST(ClearanceProblem, LearnedFactsAppearAndTheGoalRegionIsAPutDown) {
  const auto scene = test::oneBlockerScene();
  SymbolicState st = SymbolicState::initial(scene);
  st.obstacles.insert(36);
  st.obstructs.insert({36, refs::armMotionToGrasp(1), 1});
  st.clearance.insert({st.nextPutDownLocation(36), 36, 1});
  const std::string p = generateProblem(scene, st, GoalSpec{1, true}, "learned");
  EXPECT_NE(p.find("(obstacle OBJECT36)"), std::string::npos);
  EXPECT_NE(p.find("(obstructs OBJECT36 LARM_MP_OBJECT1 OBJECT1)"), std::string::npos);
  EXPECT_NE(p.find("(isClearanceLocation TABLE1_LOC36 OBJECT36 OBJECT1)"), std::string::npos);
  EXPECT_NE(p.find("(:goal (objectAt OBJECT1 TABLE1_GOAL_OBJECT1))"), std::string::npos);
  // Solvable, with a plan the PDDL validator accepts: clear 36, pick 1, put 1 in the region.
  const pddl::Domain d = pddl::parseDomain(clearanceDomainText(), "clearance.pddl");
  const pddl::Problem pr = pddl::parseProblem(p, "learned.pddl", d);
  pddl::SearchConfig c;
  c.timeout_s = 10;
  const pddl::SolveResult r = pddl::solve(d, pr, c);
  ASSERT_EQ(r.status, pddl::SolveStatus::Solved) << r.message;
  EXPECT_TRUE(pddl::validatePlan(d, pr, r.plan).valid);
  ASSERT_FALSE(r.plan.empty());
  EXPECT_EQ(r.plan.back().action, "putdowngeneral");
}

TEST(ClearanceProblem, EveryRoundIsExportedAndSolvesWithAValidatedPlan) {
  const auto scene = test::chainScene();
  const auto dir = octoclear::test::scratchDir("tamp_export_pddl");
  PointArmMotion motion(scene);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
  cfg.export_pddl_dir = dir.string();
  const PlanResult r = planClearance(scene, cfg, motion, *tp);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  PointArmMotion geometry(scene);
  EXPECT_TRUE(validatePlan(scene, r, geometry).valid);
  ASSERT_TRUE(std::filesystem::exists(dir / "domain.pddl"));
  const pddl::Domain d = pddl::parseDomain(readFile(dir / "domain.pddl"), "domain.pddl");
  int rounds = 0;
  for (int k = 0; k < static_cast<int>(r.rounds.size()); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "problem_round%02d.pddl", k);
    ASSERT_TRUE(std::filesystem::exists(dir / name)) << name;
    const pddl::Problem p = pddl::parseProblem(readFile(dir / name), name, d);
    const pddl::SolveResult s = pddl::solve(d, p, pddl::SearchConfig{});
    ASSERT_EQ(s.status, pddl::SolveStatus::Solved) << name << ": " << s.message;
    EXPECT_TRUE(pddl::validatePlan(d, p, s.plan).valid) << name;
    ++rounds;
  }
  EXPECT_EQ(rounds, static_cast<int>(r.rounds.size()));
  EXPECT_GE(rounds, 2);
}

}  // namespace
}  // namespace octoclear::tamp

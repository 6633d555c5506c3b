// The plan validator accepts the planner's plans and rejects plans broken on purpose, each
// for its own reason.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

class PlanValidatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::oneBlockerScene();
    PointArmMotion motion(scene_);
    auto tp = makeEmbeddedTaskPlanner();
    plan_ = planFromJson(planToJson(planClearance(scene_, TampConfig{}, motion, *tp)));
    ASSERT_EQ(plan_.status, PlanStatus::Success);
    geometry_ = std::make_unique<PointArmMotion>(scene_);
  }
  ValidationReport check(const PlanResult& p) const { return validatePlan(scene_, p, *geometry_); }
  static bool mentions(const ValidationReport& r, const std::string& what) {
    for (const auto& i : r.issues)
      if (i.message.find(what) != std::string::npos) return true;
    return false;
  }
  std::size_t index(ActionKind k, int object) const {
    for (std::size_t i = 0; i < plan_.actions.size(); ++i)
      if (plan_.actions[i].kind == k && plan_.actions[i].object_id == object) return i;
    // Thrown, not returned: the tests edit the action they get, and a made-up index would
    // edit another one (or none, in an empty plan) instead of failing.
    throw std::runtime_error(std::string("the plan has no ") + toString(k) + " of object " + std::to_string(object));
  }
  // Moves a point-arm configuration (TCP in the base frame facing +y: base x = world y).
  static void shiftTcpW(std::vector<double>& q, double dx_W, double dy_W) {
    q[0] += dy_W;
    q[1] -= dx_W;
  }

  world_model::Scene scene_;
  PlanResult plan_;
  std::unique_ptr<PointArmMotion> geometry_;
};

TEST_F(PlanValidatorTest, AcceptsThePlannersPlan) {
  const auto r = check(plan_);
  EXPECT_TRUE(r.valid) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAPickPathThroughAnObject) {
  // Pick the target straight through the blocker: drop the obstacle's actions.
  PlanResult p = plan_;
  std::vector<PlanAction> kept;
  for (const auto& a : p.actions)
    if (a.object_id != 36 && a.kind != ActionKind::MoveBase) kept.push_back(a);
  p.actions = kept;
  // The pick of object 1 starts at ready: its path now runs through object 36.
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "collides with object 36")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAGraspAwayFromTheObject) {
  PlanResult p = plan_;
  auto& pick = p.actions[index(ActionKind::PickUp, 1)];
  shiftTcpW(pick.arm_trajectory.waypoints.back(), 0.05, 0.0);
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "away from the declared grasp")) << r.summary();
  EXPECT_TRUE(mentions(r, "not on the object")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAnObjectThatDoesNotMoveWithTheGripper) {
  PlanResult p = plan_;
  auto& put = p.actions[index(ActionKind::PutDownForClearance, 36)];
  put.X_WO_put.translation().x() += 0.1;  // claims it lands elsewhere than the gripper leaves it
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "would not be where the plan puts it")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAPutDownOntoAnotherObject) {
  PlanResult p = plan_;
  auto& put = p.actions[index(ActionKind::PutDownForClearance, 36)];
  // Move the put-down (pose and arm together) onto object 7 at (0.40, 0.0).
  const Vec3 t = put.X_WO_put.translation();
  const double dx = 0.40 - t.x(), dy = 0.0 - t.y();
  put.X_WO_put.translation() += Vec3(dx, dy, 0.0);
  shiftTcpW(put.arm_trajectory.waypoints.back(), dx, dy);
  shiftTcpW(put.arm_trajectory.waypoints[put.arm_trajectory.waypoints.size() - 2], dx, dy);
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "overlapping object 7")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAPutDownOffTheTable) {
  PlanResult p = plan_;
  auto& put = p.actions[index(ActionKind::PutDownForClearance, 36)];
  const Vec3 t = put.X_WO_put.translation();
  const double dx = 0.62 - t.x();
  put.X_WO_put.translation().x() += dx;
  shiftTcpW(put.arm_trajectory.waypoints.back(), dx, 0.0);
  shiftTcpW(put.arm_trajectory.waypoints[put.arm_trajectory.waypoints.size() - 2], dx, 0.0);
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "off the table")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAPutDownInTheAir) {
  PlanResult p = plan_;
  auto& put = p.actions[index(ActionKind::PutDownForClearance, 36)];
  put.X_WO_put.translation().z() += 0.05;
  put.arm_trajectory.waypoints.back()[2] += 0.05;
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "from the table top")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAPlanThatStopsShortOfTheGoal) {
  PlanResult p = plan_;
  p.actions.pop_back();
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "goal is not reached")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAWrongWorldStateAfterAStep) {
  PlanResult p = plan_;
  auto& put = p.actions[index(ActionKind::PutDownForClearance, 36)];
  put.after.X_WO[36].translation().y() += 0.2;
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "state_after: object 36")) << r.summary();
}

// The same plan at a table against a wall (+y): its paths keep clear of the wall; a pick path
// with a detour into the wall is rejected.
TEST_F(PlanValidatorTest, RejectsAnArmPathIntoAWall) {
  scene_.table.walls = {world_model::TableEdge::PlusY};
  geometry_ = std::make_unique<PointArmMotion>(scene_);
  const auto ok = check(plan_);
  EXPECT_TRUE(ok.valid) << ok.summary();
  PlanResult p = plan_;
  auto& pick = p.actions[index(ActionKind::PickUp, 36)];
  auto& wp = pick.arm_trajectory.waypoints;
  std::vector<double> into = wp.front();
  into[0] = 0.40 - scene_.robot.base.y;  // TCP at world y = 0.40: the wall runs from 0.35 to 0.45
  into[1] = 0.0;
  wp.insert(wp.begin() + 1, {into, wp.front()});
  pick.arm_trajectory.contact_begin += 2;
  pick.arm_trajectory.contact_end += 2;
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "hits the table, a wall or the static map")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsATrajectoryThatJumps) {
  PlanResult p = plan_;
  auto& pick = p.actions[index(ActionKind::PickUp, 1)];
  pick.arm_trajectory.waypoints.front()[0] += 0.1;
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "does not start where the arm is")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsContactWithTheObjectAlongTheWholePath) {
  PlanResult p = plan_;
  auto& pick = p.actions[index(ActionKind::PickUp, 36)];
  pick.arm_trajectory.contact_begin = 0;  // "may touch it from the ready pose on"
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "in contact with its object")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsPickingWithAFullGripper) {
  PlanResult p = plan_;
  // Remove the put-down of 36: the next pick happens while 36 is still held.
  p.actions.erase(p.actions.begin() + static_cast<long>(index(ActionKind::PutDownForClearance, 36)));
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "while the gripper holds object 36")) << r.summary();
}

TEST_F(PlanValidatorTest, RejectsAWaypointPastAJointLimit) {
  PlanResult p = plan_;
  const std::size_t i = index(ActionKind::PickUp, 36);
  auto& wp = p.actions[i].arm_trajectory.waypoints;
  ASSERT_GE(wp.size(), 3u);
  wp[1][4] = 1.7;  // the point arm's pitch is limited to +-pi/2
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.names(static_cast<int>(i) + 1, rule::kJointLimits)) << r.fullText();
  EXPECT_TRUE(mentions(r, "joint pitch at 1.7 is outside its limits")) << r.fullText();
}

TEST_F(PlanValidatorTest, RejectsTheGripperThroughTheRobotsBody) {
  PlanResult p = plan_;
  const std::size_t i = index(ActionKind::PickUp, 36);
  auto& wp = p.actions[i].arm_trajectory.waypoints;
  std::vector<double> body = wp.front();
  body[0] = 0.05;  // 5 cm ahead of the base centre: inside the body column
  body[1] = 0.0;
  wp.insert(wp.begin() + 1, {body, wp.front()});
  p.actions[i].arm_trajectory.contact_begin += 2;
  p.actions[i].arm_trajectory.contact_end += 2;
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.names(static_cast<int>(i) + 1, rule::kSelfCollision)) << r.fullText();
  EXPECT_FALSE(r.names(static_cast<int>(i) + 1, rule::kStaticCollision)) << r.fullText();
}

// The contact allowed is the approach the point arm plans (8 cm) plus 1 cm, not 20 cm.
TEST_F(PlanValidatorTest, ContactIsAllowedOnlyOverThePlannedApproach) {
  EXPECT_NEAR(plan_rules::contactTravelLimitM(*geometry_), 0.09, 1e-12);
  PlanResult p = plan_;
  const std::size_t i = index(ActionKind::PickUp, 36);
  ArmTrajectory& t = p.actions[i].arm_trajectory;
  ASSERT_TRUE(t.hasContact());
  const Pose2D& base = p.actions[i].base;
  const Vec3 a = geometry_->tcpPose(base, t.waypoints.back()).translation() -
                 geometry_->tcpPose(base, t.waypoints[t.contact_begin]).translation();
  // The pre-grasp 2.5 cm further back: 10.5 cm in contact.
  const Vec3 d_B = Eigen::AngleAxisd(-base.yaw, Vec3::UnitZ()) * (-0.025 * a.normalized());
  auto& q = t.waypoints[t.contact_begin];
  q[0] += d_B.x();
  q[1] += d_B.y();
  const auto r = check(p);
  EXPECT_TRUE(r.names(static_cast<int>(i) + 1, rule::kContact)) << r.fullText();
  EXPECT_TRUE(mentions(r, "at most 0.09 m")) << r.fullText();
}

TEST_F(PlanValidatorTest, RejectsAPlanThatStartsFromAnotherWorld) {
  PlanResult p = plan_;
  p.initial.base.x += 0.3;
  p.initial.X_WO.erase(p.initial.X_WO.begin());
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.names(0, rule::kInitialState)) << r.fullText();
}

TEST_F(PlanValidatorTest, RejectsConfigurationsOfTheWrongSizeWithoutThrowing) {
  PlanResult p = plan_;
  p.actions[index(ActionKind::PickUp, 36)].arm_trajectory.waypoints[1].push_back(0.0);
  const auto r = check(p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(mentions(r, "has 6 values, the arm has 5 joints")) << r.fullText();
}

TEST_F(PlanValidatorTest, EveryIssueNamesItsRule) {
  PlanResult p = plan_;
  p.actions[index(ActionKind::PickUp, 1)].arm_trajectory.waypoints.front()[0] += 0.1;
  p.actions.back().after.base.x += 1.0;
  const auto r = check(p);
  ASSERT_FALSE(r.valid);
  for (const auto& i : r.issues) EXPECT_FALSE(i.rule.empty()) << i.message;
  EXPECT_NE(r.summary().find("[continuity]"), std::string::npos) << r.summary();
}

}  // namespace
}  // namespace octoclear::tamp

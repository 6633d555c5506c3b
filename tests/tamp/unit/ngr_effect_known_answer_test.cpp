// The paper's effect in one scene, as a known answer: target-only NGR (dogar) puts an
// obstacle down on the path of another obstacle still to be moved, the full NGR (ngr) does not.
//
// With the plain point arm every path fans out straight from one ready point, so the path to a
// direct blocker of the target lies inside the target's own corridor and the two regions keep
// the same spots free. Here the scripted arm reaches object 2 only by a detour round the
// table's far left (as if a fixture stood in the way of the straight approach); object 3 stands
// on that detour. The target (1) stands behind 2. So 2 must be moved before 1, and 3 before 2.
// Where 3 goes decides the outcome: the put-down priority visits the farthest free spot in the
// workspace first, the far left, which is on 2's detour. Target-only NGR admits it, and 3 blocks
// 2 again; the full NGR holds 2's detour, so 3 goes elsewhere and nothing is moved twice.
#include <gtest/gtest.h>

#include <cmath>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

constexpr int kTarget = 1, kDetoured = 2, kOnDetour = 3;
const Vec2 kDetourPoint_W(-0.30, 0.28);  // the far-left waypoint of the path to object 2

/// The point arm, except that every reach of object `detoured_id` goes from the ready point
/// through `via_W` (at the ready height) before the pre-grasp and grasp of its side grasp from
/// the left. Its blockers are
/// what that whole path touches, as the plain point arm's checks see them, so every plan it
/// allows is valid for the plain point arm (the validator replays it with that).
class DetourArm : public PointArmMotion {
 public:
  DetourArm(const world_model::Scene& s, int detoured_id, Vec2 via_W)
      : PointArmMotion(s), detoured_id_(detoured_id), via_W_(via_W) {}

  MotionResult reach(const WorldState& st, int object_id, const std::vector<GraspCandidate>& grasps,
                     const MotionQuery& q) override {
    if (object_id != detoured_id_) return PointArmMotion::reach(st, object_id, grasps, q);
    // The detour ends with the side grasp that approaches from the left (+x), clear of the
    // object on the last leg before the pre-grasp.
    std::vector<GraspCandidate> from_left;
    const Pose& X_WO = st.X_WO.at(object_id);
    for (const auto& g : grasps)
      if (g.kind == "side" && (X_WO * g.X_OG).linear().col(0).x() > 0.99) from_left.push_back(g);
    MotionResult r = PointArmMotion::reach(st, object_id, from_left, q);
    if (r.status == MotionStatus::Unreachable) return r;
    ArmTrajectory& t = r.trajectory;
    // The detour waypoint in the base frame, at the ready point's height and heading.
    const double c = std::cos(st.base.yaw), s = std::sin(st.base.yaw);
    const Vec2 d = via_W_ - Vec2(st.base.x, st.base.y);
    std::vector<double> via = t.waypoints.front();
    via[0] = c * d.x() + s * d.y();
    via[1] = -s * d.x() + c * d.y();
    t.waypoints.insert(t.waypoints.begin() + 1, via);
    t.contact_begin = static_cast<int>(t.waypoints.size()) - 2;
    t.contact_end = static_cast<int>(t.waypoints.size()) - 1;
    WorldState empty_hand = st;
    empty_hand.held_id.reset();
    std::vector<int> blockers;
    for (int id : checkArmPath(empty_hand, t).colliding_ids)
      if (id != object_id) blockers.push_back(id);  // the object itself is touched at the grasp
    r.blockers = blockers;
    r.status = blockers.empty() ? MotionStatus::Ok : MotionStatus::Blocked;
    return r;
  }

 private:
  int detoured_id_;
  Vec2 via_W_;
};

world_model::Scene detourScene() {
  auto s = test::emptyScene();
  test::addCylinder(s, kTarget, 0.0, 0.15);
  test::addCylinder(s, kDetoured, 0.0, 0.0);      // on the target's corridor
  test::addCylinder(s, kOnDetour, -0.135, -0.15);  // on the detour to 2, off the target's corridor
  s.target_id = kTarget;
  return s;
}

/// Distance from p to the segment a-b.
double toSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + u * ab - p).norm();
}

struct DetourRun {
  PlanResult result;
  ValidationReport report;
  std::vector<Vec2> put_downs_of_3;  ///< where object 3 was put, in order
};

DetourRun planDetour(Method m) {
  const auto s = detourScene();
  DetourArm arm(s, kDetoured, kDetourPoint_W);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
  cfg.method = m;
  DetourRun r;
  r.result = planClearance(s, cfg, arm, *tp);
  PointArmMotion geometry(s);
  ValidatorConfig vc;
  vc.require_goal = r.result.success();
  r.report = validatePlan(s, planFromJson(planToJson(r.result)), geometry, vc);
  for (const auto& a : r.result.actions)
    if (a.object_id == kOnDetour && (a.kind == ActionKind::PutDownForClearance || a.kind == ActionKind::PutDownGeneral))
      r.put_downs_of_3.push_back(a.X_WO_put.translation().head<2>());
  return r;
}

/// The world-frame TCP positions of the ready point and the pre-grasp of object 2's detour.
Vec2 readyPoint_W(const world_model::Scene& s) {
  const PointArmMotion arm(s);
  return arm.tcpPose(s.robot.base, arm.readyConfiguration()).translation().head<2>();
}

TEST(NgrEffect, TargetOnlyNgrPutsAnObstacleOnTheDetourOfAnotherFullNgrDoesNot) {
  const auto s = detourScene();
  const Vec2 ready = readyPoint_W(s);
  const Vec2 grasp2 = s.findObject(kDetoured)->X_WO.translation().head<2>();
  // On the detour: within a gripper radius and an object radius of either of its two legs.
  auto onDetour = [&](const Vec2& p) {
    return std::min(toSegment(p, ready, kDetourPoint_W), toSegment(p, kDetourPoint_W, grasp2)) < 0.035 + 0.03;
  };
  ASSERT_TRUE(onDetour(s.findObject(kOnDetour)->X_WO.translation().head<2>())) << "the scene is built wrong";

  const DetourRun ngr = planDetour(Method::Ngr);
  ASSERT_EQ(ngr.result.status, PlanStatus::Success) << ngr.result.reason;
  EXPECT_TRUE(ngr.report.valid) << ngr.report.summary();
  EXPECT_EQ(ngr.result.stats.obstacles_moved, 2);
  EXPECT_EQ(ngr.result.stats.moved_twice_or_more, 0);
  ASSERT_EQ(ngr.put_downs_of_3.size(), 1u);
  EXPECT_FALSE(onDetour(ngr.put_downs_of_3[0])) << "ngr put 3 at " << ngr.put_downs_of_3[0].transpose();

  const DetourRun dogar = planDetour(Method::Dogar);
  EXPECT_TRUE(dogar.report.valid) << dogar.report.summary();
  ASSERT_FALSE(dogar.put_downs_of_3.empty()) << toString(dogar.result.status) << ": " << dogar.result.reason;
  EXPECT_TRUE(onDetour(dogar.put_downs_of_3[0])) << "dogar put 3 at " << dogar.put_downs_of_3[0].transpose();
  // 3 stands in 2's way again, is cleared for 2 onto the same spot, and so on: dogar never
  // gets to the target.
  EXPECT_FALSE(dogar.result.success());
  EXPECT_GE(dogar.put_downs_of_3.size(), 2u) << toString(dogar.result.status);
  EXPECT_EQ(dogar.result.stats.moved_twice_or_more, 1);

  // Dogar with the waiting obstacle's path (the project's variant) keeps 2's detour free too.
  const DetourRun waiting = planDetour(Method::DogarWaiting);
  ASSERT_EQ(waiting.result.status, PlanStatus::Success) << waiting.result.reason;
  EXPECT_TRUE(waiting.report.valid) << waiting.report.summary();
  EXPECT_EQ(waiting.result.stats.moved_twice_or_more, 0);
}

}  // namespace
}  // namespace octoclear::tamp

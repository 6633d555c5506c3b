// Known answers of the put-down policies and of the put-down blocker learning, with the point
// arm (deterministic, microseconds per query) and the embedded task planner; every plan goes
// through the independent validator (read back from its JSON).
#include <gtest/gtest.h>

#include "octoclear/world_model/error.h"

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

/// The point arm, except that while object `blocker_id` stands where it stood at first, every
/// put-down of object `held_id` is reported Blocked by it: the scripted stand-in for a table
/// whose free spots are all behind one object (their retreats run into it). Only answers are
/// made worse, never better, so every plan it allows is valid for the plain point arm.
class BlockedPutDownArm : public PointArmMotion {
 public:
  BlockedPutDownArm(const world_model::Scene& s, int held_id, int blocker_id)
      : PointArmMotion(s), held_id_(held_id), blocker_id_(blocker_id),
        X_WB0_(s.findObject(blocker_id)->X_WO) {}
  MotionResult place(const WorldState& st, const Pose& X_WO_goal, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(st, X_WO_goal, q);
    const auto b = st.X_WO.find(blocker_id_);
    const bool blocker_home = b != st.X_WO.end() && (b->second.translation() - X_WB0_.translation()).norm() < 1e-9;
    if (st.held_id && *st.held_id == held_id_ && blocker_home && r.status == MotionStatus::Ok) {
      r.status = MotionStatus::Blocked;
      r.blockers = {blocker_id_};
    }
    return r;
  }

 private:
  int held_id_, blocker_id_;
  Pose X_WB0_;
};

struct PlanRun {
  PlanResult result;
  ValidationReport report;
};

PlanRun planWith(const world_model::Scene& s, MotionInterface& motion, TampConfig cfg) {
  auto tp = makeEmbeddedTaskPlanner();
  PlanRun r;
  r.result = planClearance(s, cfg, motion, *tp);
  const PlanResult reread = planFromJson(planToJson(r.result));
  PointArmMotion geometry(s);
  ValidatorConfig vc;
  vc.require_goal = r.result.success();  // a failed run's verified prefix is checked too
  r.report = validatePlan(s, reread, geometry, vc);
  return r;
}

/// Fig. 13's scene (target 1 behind blocker 36) plus object 7 off the corridor, which the
/// script makes block every put-down of 36 while it stands where it was. The only way to
/// the target: move 7 first, then 36, then pick 1.
TEST(PutDownBlockers, BlockersOfEveryPutDownAreLearnedAndClearedFirst) {
  const auto s = test::oneBlockerScene();
  for (Method m : {Method::Ngr, Method::Srivastava, Method::Dogar, Method::DogarWaiting}) {
    SCOPED_TRACE(toString(m));
    TampConfig cfg;
    cfg.method = m;
    BlockedPutDownArm arm(s, 36, 7);
    const PlanRun r = planWith(s, arm, cfg);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    EXPECT_EQ(r.result.stats.put_down_blockers_learned, 1);
    std::vector<int> picked;
    for (const auto& a : r.result.actions)
      if (a.kind == ActionKind::PickUp) picked.push_back(a.object_id);
    EXPECT_EQ(picked, (std::vector<int>{7, 36, 1}));
    EXPECT_EQ(r.result.stats.moved_twice_or_more, 0);
  }
}

/// The point arm, except that every put-down of object `held_id` is reported Blocked by the
/// objects standing within `radius_m` of `spot_W` (whichever they are): a spot on the only way
/// off the table for `held_id`. Only answers are made worse, never better.
class BlockedSpotArm : public PointArmMotion {
 public:
  BlockedSpotArm(const world_model::Scene& s, int held_id, Vec2 spot_W, double radius_m)
      : PointArmMotion(s), held_id_(held_id), spot_W_(spot_W), radius_m_(radius_m) {}
  MotionResult place(const WorldState& st, const Pose& X_WO_goal, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(st, X_WO_goal, q);
    if (!st.held_id || *st.held_id != held_id_ || r.status != MotionStatus::Ok) return r;
    std::vector<int> in_spot;
    for (const auto& [id, X_WO] : st.X_WO)
      if (id != held_id_ && (X_WO.translation().head<2>() - spot_W_).norm() < radius_m_) in_spot.push_back(id);
    if (!in_spot.empty()) {
      r.status = MotionStatus::Blocked;
      r.blockers = in_spot;
    }
    return r;
  }

 private:
  int held_id_;
  Vec2 spot_W_;
  double radius_m_;
};

/// 36 (in front of the target 1) cannot be put down while anything stands at (-0.275, 0.30),
/// where 7 stands; the mirror spot is taken by 8. 7 is learned as the
/// blocker and cleared first. Its own spot, free once it is held, is the farthest free spot of
/// the workspace, the first a put-down tries: the corner must stay free while 36 waits (it is
/// no clearance location any more), or 7 goes back onto it and blocks 36 again.
TEST(PutDownBlockers, ASpotThatBlockedEveryPutDownIsNotUsedAgain) {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.0, 0.10);
  test::addCylinder(s, 36, 0.0, -0.15);
  test::addCylinder(s, 7, -0.275, 0.30);
  test::addCylinder(s, 8, 0.275, 0.30);
  s.target_id = 1;
  const Vec2 corner(-0.275, 0.30);
  for (Method m : {Method::Ngr, Method::DogarWaiting}) {
    SCOPED_TRACE(toString(m));
    TampConfig cfg;
    cfg.method = m;
    BlockedSpotArm arm(s, 36, corner, 0.06);
    const PlanRun r = planWith(s, arm, cfg);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    std::vector<int> picked;
    for (const auto& a : r.result.actions) {
      if (a.kind == ActionKind::PickUp) picked.push_back(a.object_id);
      if (a.kind == ActionKind::PutDownForClearance && a.object_id == 7) {
        EXPECT_GE((a.X_WO_put.translation().head<2>() - corner).norm(), 0.06);
      }
    }
    EXPECT_EQ(picked, (std::vector<int>{7, 36, 1}));
    EXPECT_EQ(r.result.stats.put_down_blockers_learned, 1);
    EXPECT_EQ(r.result.stats.moved_twice_or_more, 0);
  }
}

/// The same scene without the learning ends as it did before: no_clearance_location. With
/// the learning capped at zero it also ends so, but 36 is never picked: the robot is not left
/// holding an object it cannot put down.
TEST(PutDownBlockers, WithoutLearningTheRunEndsWithoutAClearanceLocation) {
  const auto s = test::oneBlockerScene();
  {
    TampConfig cfg;
    cfg.clear_put_down_blockers = false;
    BlockedPutDownArm arm(s, 36, 7);
    const PlanRun r = planWith(s, arm, cfg);
    EXPECT_EQ(r.result.status, PlanStatus::NoClearanceLocation) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
  }
  {
    TampConfig cfg;
    cfg.max_put_down_blocker_learnings = 0;
    BlockedPutDownArm arm(s, 36, 7);
    const PlanRun r = planWith(s, arm, cfg);
    EXPECT_EQ(r.result.status, PlanStatus::NoClearanceLocation) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    for (const auto& a : r.result.actions) EXPECT_NE(a.kind, ActionKind::PickUp) << "picked " << a.object_id;
  }
}

/// Every put-down records the region that admitted it, by method.
TEST(PutDownRegions, EachPutDownNamesTheRegionThatAdmittedIt) {
  const auto s = test::oneBlockerScene();
  const std::pair<Method, PutDownRegion> expect[] = {{Method::Ngr, PutDownRegion::FullNgr},
                                                     {Method::Srivastava, PutDownRegion::None},
                                                     {Method::Dogar, PutDownRegion::TargetNgr},
                                                     {Method::DogarWaiting, PutDownRegion::TargetAndWaitingNgr}};
  for (const auto& [m, region] : expect) {
    SCOPED_TRACE(toString(m));
    TampConfig cfg;
    cfg.method = m;
    PointArmMotion arm(s);
    const PlanRun r = planWith(s, arm, cfg);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    int downs = 0;
    for (const auto& a : r.result.actions)
      if (a.kind == ActionKind::PutDownGeneral || a.kind == ActionKind::PutDownForClearance) {
        ++downs;
        EXPECT_EQ(a.put_down_region, region);
      }
    EXPECT_EQ(downs, 1);
    EXPECT_EQ(r.result.stats.ngr_relaxed, 0);
    // The field survives plan.json.
    const PlanResult reread = planFromJson(planToJson(r.result));
    for (std::size_t i = 0; i < reread.actions.size(); ++i)
      EXPECT_EQ(reread.actions[i].put_down_region, r.result.actions[i].put_down_region);
  }
}

TEST(PutDownRegions, MethodNamesRoundTrip) {
  for (Method m : {Method::Ngr, Method::Srivastava, Method::Dogar, Method::DogarWaiting})
    EXPECT_EQ(methodFromString(toString(m)), m);
  EXPECT_STREQ(toString(Method::DogarWaiting), "dogar-waiting");
  EXPECT_THROW(methodFromString("dogar_waiting"), Error);
  EXPECT_THROW(putDownRegionFromString("full"), Error);
}

}  // namespace
}  // namespace octoclear::tamp

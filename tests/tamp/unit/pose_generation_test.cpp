// Put-down candidates: free grid points in the paper's region order, roomy ones (space for the
// gripper around the object) before cramped ones.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/pose_generation.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

std::vector<PutDownCandidate> candidates(const world_model::Scene& s, double roomy_gap_m) {
  PointArmMotion motion(s);
  WorldState w = initialWorldState(s, motion);
  w.held_id = 1;
  CandidateQuery q;
  q.max_refinements = 0;  // the 4 x 4 grid only: a known, small set of points
  q.max_candidates = 100;
  q.roomy_gap_m = roomy_gap_m;
  return putDownCandidates(s, w, 1, s.robot.base, motion, q);
}

TEST(PutDownCandidates, RoomyPointsComeBeforeCrampedOnes) {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.0, -0.25);  // the held object (its own footprint is ignored)
  const auto plain = candidates(s, 0.0);
  ASSERT_GE(plain.size(), 4u);
  for (const auto& c : plain) EXPECT_TRUE(c.roomy);
  // A neighbour 2 cm from the first point: still free (gap 1 cm) but not roomy (5 cm).
  const Vec3 p = plain.front().X_WO.translation();
  test::addCylinder(s, 2, p.x() + 0.03 + 0.03 + 0.02, p.y());
  const auto off = candidates(s, 0.0);
  ASSERT_FALSE(off.empty());
  EXPECT_LT((off.front().X_WO.translation() - p).norm(), 1e-9) << "without the roomy rule the order is the paper's";
  const auto on = candidates(s, 0.05);
  ASSERT_EQ(on.size(), off.size());
  EXPECT_GT((on.front().X_WO.translation() - p).norm(), 1e-9);
  // Within its region the cramped point comes after every roomy one of that region.
  bool seen_cramped = false;
  for (const auto& c : on) {
    if (c.needs_base_move != plain.front().needs_base_move) continue;
    if (!c.roomy) {
      EXPECT_LT((c.X_WO.translation() - p).norm(), 1e-9);
      seen_cramped = true;
    } else {
      EXPECT_FALSE(seen_cramped) << "a roomy point after a cramped one";
    }
  }
  EXPECT_TRUE(seen_cramped);
}

}  // namespace
}  // namespace octoclear::tamp

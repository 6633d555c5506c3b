// The stack split on constructed point sets: the visible surfaces of upright cylinders seen
// from a sensor at the -y side, with and without a second object resting on the first.
#include <gtest/gtest.h>

#include <cmath>

#include "../../../perception/src/stack_split.h"

namespace octoclear::perception::detail {
namespace {

const Vec2 kSensorXY(0.0, -0.8);

// The half of a cylinder's side that faces the sensor (axis at `c`, radius r, from z0 to z1),
// a point every 2 mm of height and every 3 degrees, and its top face when `with_top`; each
// point's pixel is its index (for the occluder callback).
void addCylinder(std::vector<StackPoint>& pts, const Vec2& c, double r, double z0, double z1, bool with_top) {
  const Vec2 to_sensor = (kSensorXY - c).normalized();
  for (double z = z0 + 0.001; z < z1; z += 0.002)
    for (int a = 0; a < 120; ++a) {
      const double t = a * M_PI / 60.0;
      const Vec2 n(std::cos(t), std::sin(t));
      if (n.dot(to_sensor) <= 0.05) continue;
      StackPoint p;
      p.p_W = Vec3(c.x() + r * n.x(), c.y() + r * n.y(), z);
      p.nz_W = 0.0;
      pts.push_back(p);
    }
  if (!with_top) return;
  for (double x = -r; x <= r; x += 0.004)
    for (double y = -r; y <= r; y += 0.004) {
      if (x * x + y * y > r * r) continue;
      StackPoint p;
      p.p_W = Vec3(c.x() + x, c.y() + y, z1);
      p.nz_W = 1.0;
      pts.push_back(p);
    }
}

void numberPixels(std::vector<StackPoint>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i].pixel = static_cast<int>(i);
}

int countUpper(const std::vector<bool>& up) {
  int n = 0;
  for (bool b : up) n += b ? 1 : 0;
  return n;
}

TEST(StackSplit, ACylinderOnANarrowerOneIsCutAtTheSupportsTop) {
  std::vector<StackPoint> pts;
  addCylinder(pts, {0.0, 0.1}, 0.030, 0.0, 0.10, false);    // the support, its top covered
  addCylinder(pts, {0.005, 0.1}, 0.040, 0.10, 0.22, true);  // wider, resting on it
  numberPixels(pts);
  const auto up = splitStackAtSupportTop(pts, kSensorXY, nullptr, StackSplitConfig{});
  ASSERT_GT(countUpper(up), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double z = pts[i].p_W.z();
    if (z > 0.115) {
      EXPECT_TRUE(up[i]) << z;
    }
    if (z < 0.095) {
      EXPECT_FALSE(up[i]) << z;
    }
  }
}

TEST(StackSplit, AnUprightCylinderOrASlowlyWideningOneStaysWhole) {
  std::vector<StackPoint> pts;
  addCylinder(pts, {0.0, 0.1}, 0.035, 0.0, 0.22, true);
  numberPixels(pts);
  EXPECT_EQ(countUpper(splitStackAtSupportTop(pts, kSensorXY, nullptr, StackSplitConfig{})), 0);
  // A flared cup: 3 cm to 4.5 cm over 12 cm, in 1 mm rings (no step, a steady widening).
  std::vector<StackPoint> cup;
  for (int k = 0; k < 120; ++k) {
    const double z = 0.001 * k;
    addCylinder(cup, {0.0, 0.1}, 0.030 + 0.015 * z / 0.12, z, z + 0.001, false);
  }
  numberPixels(cup);
  EXPECT_EQ(countUpper(splitStackAtSupportTop(cup, kSensorXY, nullptr, StackSplitConfig{})), 0);
}

TEST(StackSplit, OneEdgeSteppingAloneOrAnOccludedRetreatIsNoStack) {
  // The upper part steps out to one side only (a neighbour joined at that side).
  std::vector<StackPoint> pts;
  addCylinder(pts, {0.0, 0.1}, 0.035, 0.0, 0.22, true);
  addCylinder(pts, {0.06, 0.1}, 0.030, 0.10, 0.22, true);
  numberPixels(pts);
  EXPECT_EQ(countUpper(splitStackAtSupportTop(pts, kSensorXY, nullptr, StackSplitConfig{})), 0);
  // A stack whose support is narrower: cut without an occluder; when something in front
  // hides the support's edges (the callback says so for every point below 10 cm), it stays.
  std::vector<StackPoint> stack;
  addCylinder(stack, {0.0, 0.1}, 0.028, 0.0, 0.10, false);
  addCylinder(stack, {0.0, 0.1}, 0.040, 0.10, 0.22, true);
  numberPixels(stack);
  EXPECT_GT(countUpper(splitStackAtSupportTop(stack, kSensorXY, nullptr, StackSplitConfig{})), 0);
  const OccludedBeside hidden_below = [&](int pixel) { return stack[pixel].p_W.z() < 0.10; };
  EXPECT_EQ(countUpper(splitStackAtSupportTop(stack, kSensorXY, hidden_below, StackSplitConfig{})), 0);
  // Off.
  StackSplitConfig off;
  off.min_step_m = 0.0;
  EXPECT_EQ(countUpper(splitStackAtSupportTop(stack, kSensorXY, nullptr, off)), 0);
}

}  // namespace
}  // namespace octoclear::perception::detail

namespace octoclear::perception::detail {
namespace {

TEST(NeighbourSplit, AShorterNeighbourBesideATallerOneIsSplitOffUpToItsTop) {
  std::vector<StackPoint> pts;
  addCylinder(pts, {0.0, 0.1}, 0.035, 0.0, 0.22, true);     // the taller one
  addCylinder(pts, {0.069, 0.1}, 0.034, 0.0, 0.10, true);   // touching it at its right, 10 cm tall
  numberPixels(pts);
  const auto shorter = splitShorterNeighbour(pts, kSensorXY, NeighbourSplitConfig{});
  int right_low = 0, right_low_split = 0, wrong = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3& p = pts[i].p_W;
    if (p.x() > 0.045 && p.z() < 0.095) {
      ++right_low;
      right_low_split += shorter[i] ? 1 : 0;
    }
    if (shorter[i] && (p.x() < 0.03 || p.z() > 0.11)) ++wrong;  // the taller one's points
  }
  ASSERT_GT(right_low, 0);
  EXPECT_GT(right_low_split, 0.9 * right_low);
  EXPECT_EQ(wrong, 0);
}

TEST(NeighbourSplit, AHandleOrALoneObjectIsNoNeighbour) {
  std::vector<StackPoint> lone;
  addCylinder(lone, {0.0, 0.1}, 0.035, 0.0, 0.22, true);
  numberPixels(lone);
  EXPECT_EQ(countUpper(splitShorterNeighbour(lone, kSensorXY, NeighbourSplitConfig{})), 0);
  // A handle at the side from 3 to 9 cm: it reaches out below 9 cm, but shows no top face.
  std::vector<StackPoint> mug = lone;
  addCylinder(mug, {0.045, 0.1}, 0.012, 0.03, 0.09, false);
  numberPixels(mug);
  EXPECT_EQ(countUpper(splitShorterNeighbour(mug, kSensorXY, NeighbourSplitConfig{})), 0);
  // The neighbour's top face is what tells: with it, the same shape is split.
  std::vector<StackPoint> pair = lone;
  addCylinder(pair, {0.069, 0.1}, 0.034, 0.0, 0.10, true);
  numberPixels(pair);
  EXPECT_GT(countUpper(splitShorterNeighbour(pair, kSensorXY, NeighbourSplitConfig{})), 0);
  NeighbourSplitConfig off;
  off.min_extent_m = 0.0;
  EXPECT_EQ(countUpper(splitShorterNeighbour(pair, kSensorXY, off)), 0);
}

}  // namespace
}  // namespace octoclear::perception::detail

namespace octoclear::perception::detail {
namespace {

// A cone's side facing the sensor: radius r0 at z0 to r1 at z1 (a tapered bottle, a cup).
void addCone(std::vector<StackPoint>& pts, const Vec2& c, double r0, double r1, double z0, double z1) {
  const Vec2 to_sensor = (kSensorXY - c).normalized();
  for (double z = z0 + 0.001; z < z1; z += 0.002) {
    const double r = r0 + (r1 - r0) * (z - z0) / (z1 - z0);
    for (int a = 0; a < 120; ++a) {
      const double t = a * M_PI / 60.0;
      const Vec2 n(std::cos(t), std::sin(t));
      if (n.dot(to_sensor) <= 0.05) continue;
      StackPoint p;
      p.p_W = Vec3(c.x() + r * n.x(), c.y() + r * n.y(), z);
      pts.push_back(p);
    }
  }
}

TEST(DepthStepSplit, ACylinderOnASlightlyNarrowerOneIsCutWhereItsSidesStepInDepth) {
  std::vector<StackPoint> pts;
  addCylinder(pts, {0.0, 0.1}, 0.030, 0.0, 0.10, false);   // the support, its top covered
  addCylinder(pts, {0.0, 0.1}, 0.035, 0.10, 0.22, true);   // 5 mm wider, resting on it
  numberPixels(pts);
  // The outline steps by 5 mm at either edge and the front: too little for the outline split.
  EXPECT_EQ(countUpper(splitStackAtSupportTop(pts, kSensorXY, nullptr, StackSplitConfig{})), 0);
  const auto up = splitStackAtDepthStep(pts, kSensorXY, DepthStepConfig{});
  ASSERT_GT(countUpper(up), 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double z = pts[i].p_W.z();
    if (z > 0.11) {
      EXPECT_TRUE(up[i]) << z;
    }
    if (z < 0.09) {
      EXPECT_FALSE(up[i]) << z;
    }
  }
  DepthStepConfig off;
  off.min_step_m = 0.0;
  EXPECT_EQ(countUpper(splitStackAtDepthStep(pts, kSensorXY, off)), 0);
}

TEST(DepthStepSplit, ALoneCylinderOrATaperIsNotCut) {
  std::vector<StackPoint> lone;
  addCylinder(lone, {0.0, 0.1}, 0.035, 0.0, 0.22, true);
  EXPECT_EQ(countUpper(splitStackAtDepthStep(lone, kSensorXY, DepthStepConfig{})), 0);
  // A cup widening by 1 cm over 12 cm: its sides drift in depth, but step nowhere.
  std::vector<StackPoint> cup;
  addCone(cup, {0.0, 0.1}, 0.03, 0.04, 0.0, 0.12);
  EXPECT_EQ(countUpper(splitStackAtDepthStep(cup, kSensorXY, DepthStepConfig{})), 0);
}

// The face of a box facing the sensor, from (x0, y0) to (x1, y1), 0 to h: a point every 2 mm.
void addFace(std::vector<StackPoint>& pts, const Vec2& a, const Vec2& b, double h) {
  const double len = (b - a).norm();
  for (double z = 0.001; z < h; z += 0.002)
    for (double s = 0.0; s <= len; s += 0.002) {
      StackPoint p;
      const Vec2 q = a + (b - a) * (s / len);
      p.p_W = Vec3(q.x(), q.y(), z);
      pts.push_back(p);
    }
}

TEST(FrontNotchSplit, TwoCylindersSideBySideAreSplitBetweenThem) {
  std::vector<StackPoint> pts;
  addCylinder(pts, {-0.035, 0.1}, 0.035, 0.0, 0.15, true);
  addCylinder(pts, {0.0355, 0.1}, 0.035, 0.0, 0.15, true);  // touching, the same height
  const auto piece = splitAtFrontNotch(pts, kSensorXY, FrontNotchConfig{});
  ASSERT_GT(countUpper(piece), 0);
  // Every point of one cylinder (away from the junction) on one side, the other's on the other.
  int left_in = 0, left_out = 0, right_in = 0, right_out = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double x = pts[i].p_W.x();
    if (x < -0.005) (piece[i] ? left_in : left_out)++;
    if (x > 0.005) (piece[i] ? right_in : right_out)++;
  }
  EXPECT_TRUE((left_in == 0 && right_out == 0) || (left_out == 0 && right_in == 0))
      << left_in << " " << left_out << " " << right_in << " " << right_out;
  FrontNotchConfig off;
  off.min_depth_m = 0.0;
  EXPECT_EQ(countUpper(splitAtFrontNotch(pts, kSensorXY, off)), 0);
}

TEST(FrontNotchSplit, TwoFacesMeetingConcavelyAreSplitAConvexCornerIsNot) {
  // Two boxes' faces meeting at 150 degrees, opening towards the sensor (a valley).
  std::vector<StackPoint> valley;
  addFace(valley, {-0.08, 0.08}, {0.0, 0.1}, 0.12);
  addFace(valley, {0.0, 0.1}, {0.08, 0.08}, 0.12);
  EXPECT_GT(countUpper(splitAtFrontNotch(valley, kSensorXY, FrontNotchConfig{})), 0);
  // One box's corner pointing at the sensor.
  std::vector<StackPoint> corner;
  addFace(corner, {-0.08, 0.12}, {0.0, 0.1}, 0.12);
  addFace(corner, {0.0, 0.1}, {0.08, 0.12}, 0.12);
  EXPECT_EQ(countUpper(splitAtFrontNotch(corner, kSensorXY, FrontNotchConfig{})), 0);
  std::vector<StackPoint> lone;
  addCylinder(lone, {0.0, 0.1}, 0.04, 0.0, 0.15, true);
  EXPECT_EQ(countUpper(splitAtFrontNotch(lone, kSensorXY, FrontNotchConfig{})), 0);
}

TEST(FrontNotchSplit, TheInsideOfAContainerIsNotSplit) {
  // The far half of a cup's inner wall, seen over its rim: it recedes towards its middle, but
  // is concave throughout, not two convex fronts.
  std::vector<StackPoint> inside;
  const Vec2 c(0.0, 0.1);
  for (double z = 0.061; z < 0.10; z += 0.002)
    for (int a = 0; a < 120; ++a) {
      const double t = a * M_PI / 60.0;
      const Vec2 n(std::cos(t), std::sin(t));
      if (n.y() <= 0.05) continue;  // the far half
      StackPoint p;
      p.p_W = Vec3(c.x() + 0.045 * n.x(), c.y() + 0.045 * n.y(), z);
      inside.push_back(p);
    }
  EXPECT_EQ(countUpper(splitAtFrontNotch(inside, kSensorXY, FrontNotchConfig{})), 0);
  // Its front does recede towards the middle: the test of each half's convexity keeps it.
  FrontNotchConfig any_half;
  any_half.max_piece_concavity_m = 1.0;
  EXPECT_GT(countUpper(splitAtFrontNotch(inside, kSensorXY, any_half)), 0);
}

}  // namespace
}  // namespace octoclear::perception::detail

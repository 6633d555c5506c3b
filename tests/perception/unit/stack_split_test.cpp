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

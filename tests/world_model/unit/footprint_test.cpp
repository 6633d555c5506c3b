#include "octoclear/world_model/footprint.h"

#include <gtest/gtest.h>

#include <cmath>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/robot_conventions.h"

namespace wm = octoclear::world_model;

namespace {
wm::MovableObject at(const wm::Shape& shape, double x, double y, double yaw = 0.0) {
  wm::MovableObject o;
  o.shape = shape;
  o.X_WO = octoclear::poseFromXYZYaw(x, y, 0.5 * shape.height_m, yaw);
  return o;
}
}  // namespace

TEST(Footprint, CircleCircle) {
  const auto a = at(wm::Shape::cylinder(0.1, 0.2), 0.0, 0.0);
  EXPECT_NEAR(wm::footprintClearance(a, at(wm::Shape::cylinder(0.2, 0.1), 0.5, 0.0)), 0.2, 1e-15);
  EXPECT_NEAR(wm::footprintClearance(a, at(wm::Shape::cylinder(0.2, 0.1), 0.0, 0.25)), -0.05, 1e-15);
}

TEST(Footprint, BoxBoxAlignedAndRotated) {
  const auto a = at(wm::Shape::box(0.2, 0.1, 0.1), 0.0, 0.0);
  // Side by side along x: faces at 0.1 and 0.3.
  EXPECT_NEAR(wm::footprintClearance(a, at(wm::Shape::box(0.2, 0.1, 0.1), 0.4, 0.0)), 0.2, 1e-12);
  // A unit-diagonal square turned 45 degrees: its corner points at a's face.
  const double h = 0.05 * std::sqrt(2.0);  // half diagonal of a 0.1 square
  EXPECT_NEAR(wm::footprintClearance(a, at(wm::Shape::box(0.1, 0.1, 0.1), 0.1 + h + 0.03, 0.0, M_PI / 4)), 0.03, 1e-12);
  // Overlapping by 0.05 along x.
  EXPECT_NEAR(wm::footprintClearance(a, at(wm::Shape::box(0.2, 0.1, 0.1), 0.15, 0.0)), -0.05, 1e-12);
  // Diagonal gap between corners: (0.1, 0.05) to (0.4, 0.45).
  EXPECT_NEAR(wm::footprintClearance(a, at(wm::Shape::box(0.2, 0.1, 0.1), 0.5, 0.5)), 0.5, 1e-12);
}

TEST(Footprint, CircleBox) {
  const auto box = at(wm::Shape::box(0.2, 0.1, 0.1), 0.0, 0.0, M_PI / 2);  // now 0.1 along x, 0.2 along y
  EXPECT_NEAR(wm::footprintClearance(box, at(wm::Shape::cylinder(0.05, 0.1), 0.2, 0.0)), 0.1, 1e-12);
  EXPECT_NEAR(wm::footprintClearance(at(wm::Shape::cylinder(0.05, 0.1), 0.0, 0.2), box), 0.05, 1e-12);
  // Near a corner: corner (0.05, 0.1), circle centre 0.3 / 0.4 away -> distance 0.5.
  EXPECT_NEAR(wm::footprintClearance(box, at(wm::Shape::cylinder(0.05, 0.1), 0.35, 0.5)), 0.45, 1e-12);
  EXPECT_LT(wm::footprintClearance(box, at(wm::Shape::cylinder(0.05, 0.1), 0.0, 0.0)), -0.05);
}

TEST(Footprint, SupportMargin) {
  wm::Table t;
  t.length_m = 1.0;
  t.width_m = 0.6;
  EXPECT_NEAR(wm::supportMargin(t, at(wm::Shape::cylinder(0.05, 0.1), 0.0, 0.0)), 0.25, 1e-12);
  EXPECT_NEAR(wm::supportMargin(t, at(wm::Shape::cylinder(0.05, 0.1), 0.42, 0.0)), 0.03, 1e-12);
  EXPECT_NEAR(wm::supportMargin(t, at(wm::Shape::cylinder(0.05, 0.1), 0.0, -0.27)), -0.02, 1e-12);
  // A 0.2 x 0.1 box turned 90 degrees at y = 0.15: its corner reaches y = 0.25.
  EXPECT_NEAR(wm::supportMargin(t, at(wm::Shape::box(0.2, 0.1, 0.1), 0.0, 0.15, M_PI / 2)), 0.05, 1e-12);
  t.support_polygon_W = {{-0.5, -0.3}, {0.5, -0.3}, {-0.5, 0.3}};  // the lower-left half
  EXPECT_LT(wm::supportMargin(t, at(wm::Shape::cylinder(0.05, 0.1), 0.3, 0.2)), 0.0);
  EXPECT_GT(wm::supportMargin(t, at(wm::Shape::cylinder(0.05, 0.1), -0.3, -0.2)), 0.0);
}

TEST(Footprint, Upright) {
  auto o = at(wm::Shape::cylinder(0.05, 0.1), 0.0, 0.0, 1.0);
  EXPECT_TRUE(wm::isUpright(o));
  o.X_WO.linear() = Eigen::AngleAxisd(0.01, octoclear::Vec3::UnitY()).toRotationMatrix();
  EXPECT_FALSE(wm::isUpright(o));
  EXPECT_TRUE(wm::isUpright(o, 0.02));
}

TEST(RobotConventions, LookAtRejectsDegenerateViews) {
  EXPECT_THROW(wm::lookAtOpticalPose(octoclear::Vec3(0, 0, 1), octoclear::Vec3(0, 0, 0)), octoclear::Error);
  EXPECT_THROW(wm::lookAtOpticalPose(octoclear::Vec3(1, 2, 3), octoclear::Vec3(1, 2, 3)), octoclear::Error);
  const octoclear::Pose X = wm::lookAtOpticalPose(octoclear::Vec3(0, -1, 1), octoclear::Vec3(0, 0, 0));
  EXPECT_NEAR((X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-15);
}

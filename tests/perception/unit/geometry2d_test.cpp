#include <gtest/gtest.h>

#include "../../../perception/src/geometry2d.h"

namespace octoclear::perception::detail {
namespace {

TEST(ConvexHull, SquareWithInteriorPointsIsItsFourCornersCounterClockwise) {
  std::vector<Vec2> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.7}, {0.5, 0}};
  const auto h = convexHull(pts);
  ASSERT_EQ(h.size(), 4u);
  double area = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Vec2& a = h[i];
    const Vec2& b = h[(i + 1) % h.size()];
    area += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(area / 2, 1.0, 1e-12);  // positive: counter-clockwise
}

TEST(MinAreaRect, RecoversARotatedRectangle) {
  const double yaw = 0.3, L = 1.4, W = 0.6;
  const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw)), c(0.2, -0.1);
  std::vector<Vec2> pts;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) pts.push_back(c + (i / 10.0 - 0.5) * L * ex + (j / 10.0 - 0.5) * W * ey);
  const auto r = minAreaRect(convexHull(pts));
  EXPECT_NEAR(r.length, L, 1e-9);
  EXPECT_NEAR(r.width, W, 1e-9);
  EXPECT_NEAR((r.center - c).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(r.axis_long.dot(ex)), 1.0, 1e-9);
}

TEST(PolygonSignedDistance, NegativeInsidePositiveOutside) {
  const std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_NEAR(polygonSignedDistance(sq, Vec2(0.5, 0.4)), -0.4, 1e-12);
  EXPECT_NEAR(polygonSignedDistance(sq, Vec2(1.5, 0.5)), 0.5, 1e-12);
}

}  // namespace
}  // namespace octoclear::perception::detail

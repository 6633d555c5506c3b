#include <gtest/gtest.h>

#include "../../../perception/src/geometry2d.h"
#include "../../../perception/src/pipeline.h"

namespace octoclear::perception::detail {
namespace {

// Each cell of the raster holds the polygon's signed distance at the cell's centre, however
// the cells are asked for (first or again, inside or outside the polygon).
TEST(PolygonRaster, EveryCellIsTheSignedDistanceAtItsCentre) {
  const std::vector<Vec2> hull = convexHull({{0, 0}, {0.8, 0.1}, {0.9, 0.6}, {0.2, 0.7}, {-0.1, 0.3}});
  const PolygonRaster raster(hull, 0.05, 0.02);
  ASSERT_GT(raster.nx, 0);
  for (int pass = 0; pass < 2; ++pass)
    for (int j = 0; j < raster.ny; ++j)
      for (int i = 0; i < raster.nx; ++i) {
        const Vec2 centre = raster.lo + Vec2((i + 0.5) * raster.cell, (j + 0.5) * raster.cell);
        EXPECT_EQ(raster.at(centre), static_cast<float>(polygonSignedDistance(hull, centre)));
      }
  EXPECT_EQ(raster.at(raster.lo - Vec2(0.01, 0.0)), 1e9);
  EXPECT_EQ(raster.at(Vec2(5.0, 5.0)), 1e9);
}

// Voxels touch through faces, edges and corners: a chain of voxels along any of the 26
// directions is one piece, and the larger than a compact piece apart from it.
TEST(LargestCluster, VoxelsTouchAlongEveryOneOfTheTwentySixDirections) {
  const double cell = 0.01;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        std::vector<Vec3> pts;
        std::vector<int> idx;
        // A compact piece of 8 voxels (2 x 2 x 2), far away, first in order.
        for (int k = 0; k < 8; ++k)
          pts.emplace_back(1.0 + cell * (0.5 + (k & 1)), 1.0 + cell * (0.5 + ((k >> 1) & 1)),
                           1.0 + cell * (0.5 + ((k >> 2) & 1)));
        // A chain of 12 voxels, each touching the next only along (dx, dy, dz).
        for (int k = 0; k < 12; ++k) pts.emplace_back(cell * (0.5 + k * dx), cell * (0.5 + k * dy), cell * (0.5 + k * dz));
        for (int k = 0; k < static_cast<int>(pts.size()); ++k) idx.push_back(k);
        const std::vector<int> piece = largestCluster(pts, idx, cell);
        ASSERT_EQ(piece.size(), 12u) << "direction " << dx << " " << dy << " " << dz;
        EXPECT_EQ(piece.front(), 8);
      }
}

}  // namespace
}  // namespace octoclear::perception::detail

// SweptRegion stores only the rectangle of cells something was added to: the same answers as
// a dense grid over the whole table (checked cell by cell against a brute-force reference),
// with memory that follows what is added, not the table's size.
#include <gtest/gtest.h>

#include <random>

#include "octoclear/tamp/swept_region.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {
namespace {

/// The dense reference: every cell of the grid, as the region's documentation defines it.
struct DenseRegion {
  Vec2 min_W;
  double res;
  int nx, ny;
  std::vector<double> z;
  explicit DenseRegion(const SweptRegion& r)
      : min_W(r.minW()), res(r.resolutionM()), nx(r.cols()), ny(r.rows()),
        z(static_cast<std::size_t>(nx) * ny, std::numeric_limits<double>::infinity()) {}
  Vec2 centre(int ix, int iy) const { return min_W + Vec2((ix + 0.5) * res, (iy + 0.5) * res); }
  void add(const Footprint& f, double z_low, double inflate) {
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        if (footprintContains(f, centre(ix, iy), inflate + 0.5 * res)) {
          double& c = z[static_cast<std::size_t>(iy) * nx + ix];
          c = std::min(c, z_low);
        }
  }
  void unite(const DenseRegion& o) {
    for (std::size_t i = 0; i < z.size(); ++i) z[i] = std::min(z[i], o.z[i]);
  }
};

world_model::Table table(double length_m, double width_m) {
  world_model::Table t;
  t.length_m = length_m;
  t.width_m = width_m;
  return t;
}

void expectSame(const SweptRegion& r, const DenseRegion& d, const std::string& what) {
  std::size_t occupied = 0, differ = 0;
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) {
      const double want = d.z[static_cast<std::size_t>(iy) * d.nx + ix];
      occupied += std::isfinite(want) ? 1 : 0;
      differ += r.lowestZ(ix, iy) == want ? 0 : 1;
    }
  EXPECT_EQ(differ, 0u) << what;
  EXPECT_EQ(r.occupiedCells(), occupied) << what;
}

TEST(SweptRegion, AnswersAsADenseGridDoes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.8, 0.8), uy(-0.5, 0.5), ur(0.005, 0.08), uz(-0.1, 0.4), uyaw(-3, 3);
  for (int trial = 0; trial < 4; ++trial) {
    SweptRegion a = SweptRegion::overTable(table(1.2, 0.7), 0.01), b = a;
    DenseRegion da(a), db(b);
    for (int k = 0; k < 30; ++k) {
      Footprint f;
      f.centre_W = Vec2(ux(rng), uy(rng));
      if (k % 3 == 0) {
        f.type = world_model::ShapeType::Box;
        f.half_x_m = ur(rng);
        f.half_y_m = ur(rng);
        f.yaw_rad = uyaw(rng);
      } else {
        f.radius_m = ur(rng);
      }
      const double z = uz(rng), inflate = k % 2 ? 0.005 : 0.0;
      (k < 15 ? a : b).addFootprint(f, z, inflate);
      (k < 15 ? da : db).add(f, z, inflate);
    }
    expectSame(a, da, "a, trial " + std::to_string(trial));
    expectSame(b, db, "b, trial " + std::to_string(trial));
    a.unite(b);
    da.unite(db);
    expectSame(a, da, "a united with b, trial " + std::to_string(trial));
    // Object queries agree with the reference's cells under the footprint.
    for (int q = 0; q < 200; ++q) {
      const world_model::Shape s = world_model::Shape::cylinder(ur(rng), 0.1 + 0.2 * (q % 3));
      const Pose X = poseFromXYZYaw(ux(rng), uy(rng), 0.5 * s.height_m, 0.0);
      bool want = false;
      const Footprint f = footprintOf(s, X);
      for (int iy = 0; iy < da.ny && !want; ++iy)
        for (int ix = 0; ix < da.nx && !want; ++ix)
          want = da.z[static_cast<std::size_t>(iy) * da.nx + ix] < s.height_m &&
                 footprintContains(f, da.centre(ix, iy), 0.005 + 0.5 * da.res);
      EXPECT_EQ(a.intersects(s, X, 0.005), want) << "query " << q;
    }
  }
}

TEST(SweptRegion, StoresOnlyWhatWasAddedOnALargeTable) {
  SweptRegion r = SweptRegion::overTable(table(40.0, 40.0), 0.01);
  EXPECT_EQ(r.cols(), 4020);
  int x0, y0, x1, y1;
  r.storedCells(x0, y0, x1, y1);
  EXPECT_EQ(x1 - x0, 0);  // nothing yet
  r.addDisc(Vec2(-19.5, -19.5), 0.05, 0.0);
  r.addDisc(Vec2(-19.3, -19.6), 0.05, 0.0);
  r.storedCells(x0, y0, x1, y1);
  EXPECT_GT(x1 - x0, 0);
  EXPECT_LE(static_cast<long>(x1 - x0) * (y1 - y0), 100L * 100L) << "not the table's 4020 x 4020 cells";
  EXPECT_TRUE(std::isfinite(r.lowestZ(static_cast<int>((-19.5 + 20.1) / 0.01), static_cast<int>((-19.5 + 20.1) / 0.01))));
  EXPECT_FALSE(std::isfinite(r.lowestZ(2000, 2000)));
  // A union with a far region grows to hold both.
  SweptRegion far = SweptRegion::overTable(table(40.0, 40.0), 0.01);
  far.addDisc(Vec2(-17.5, -18.0), 0.05, 0.1);
  r.unite(far);
  EXPECT_TRUE(std::isfinite(r.lowestZ(static_cast<int>((-17.5 + 20.1) / 0.01), static_cast<int>((-18.0 + 20.1) / 0.01))));
  EXPECT_GT(r.occupiedCells(), far.occupiedCells());
}

}  // namespace
}  // namespace octoclear::tamp

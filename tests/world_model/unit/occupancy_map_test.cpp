#include <gtest/gtest.h>

#include <fstream>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/occupancy_map.h"
#include "octoclear_test_paths.h"

namespace octoclear::world_model {
namespace {

// Tree lookups through float coordinates, as the map stores them (a double exactly on a voxel
// border can round to the neighbouring voxel).
const octomap::OcTreeNode* node(const octomap::OcTree& t, double x, double y, double z) {
  return t.search(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)));
}

// A wall of points at x = 1 m (y, z in [-0.1, 0.1]) seen from the origin, owned by object 3,
// and one table point.
OccupancyMap wallMap() {
  OccupancyMap map(0.01);
  std::vector<Vec3> pts;
  std::vector<int> labels;
  for (double y = -0.1; y <= 0.1001; y += 0.005)
    for (double z = -0.1; z <= 0.1001; z += 0.005) {
      pts.emplace_back(1.005, y, z);
      labels.push_back(ownerOfObject(3));
    }
  pts.emplace_back(0.505, 0.305, -0.195);
  labels.push_back(kOwnerTable);
  OccupancyMapConfig c;
  map.insertCloud(pts, labels, Vec3::Zero(), c);
  return map;
}

TEST(OccupancyMap, RaysMarkFreeSpaceEndPointsOccupiedTheRestUnknown) {
  const OccupancyMap map = wallMap();
  EXPECT_EQ(map.state(Vec3(0.5, 0.0, 0.0)), Occupancy::Free);
  EXPECT_EQ(map.state(Vec3(1.005, 0.0, 0.0)), Occupancy::Occupied);
  EXPECT_EQ(map.state(Vec3(1.5, 0.0, 0.0)), Occupancy::Unknown);  // behind the wall
  EXPECT_EQ(map.state(Vec3(0.5, 0.5, 0.5)), Occupancy::Unknown);  // no ray went there
  EXPECT_EQ(map.owner(Vec3(1.005, 0.05, 0.05)), ownerOfObject(3));
  EXPECT_EQ(map.owner(Vec3(0.505, 0.305, -0.195)), kOwnerTable);
  EXPECT_EQ(map.owner(Vec3(0.5, 0.0, 0.0)), -1);  // free voxels have no owner
}

TEST(OccupancyMap, UnknownFractionOfABox) {
  const OccupancyMap map = wallMap();
  AlignedBox3 behind{Vec3(1.2, -0.05, -0.05), Vec3(1.3, 0.05, 0.05)};
  EXPECT_DOUBLE_EQ(map.unknownFraction(behind), 1.0);
  AlignedBox3 before{Vec3(0.3, -0.03, -0.03), Vec3(0.6, 0.03, 0.03)};
  EXPECT_LT(map.unknownFraction(before), 0.05);
}

TEST(OccupancyMap, StaticTreeFreesRemovedObjectsAndCanTreatUnknownAsOccupied) {
  const OccupancyMap map = wallMap();
  const AlignedBox3 bbox{Vec3(1.1, -0.02, -0.02), Vec3(1.15, 0.02, 0.02)};
  auto kept = map.staticTree({}, false, bbox);
  const octomap::OcTreeNode* n = node(*kept, 1.005, 0.0, 0.0);
  ASSERT_NE(n, nullptr);
  EXPECT_TRUE(kept->isNodeOccupied(n));
  auto removed = map.staticTree({3}, false, bbox);
  n = node(*removed, 1.005, 0.0, 0.0);
  ASSERT_NE(n, nullptr);
  EXPECT_FALSE(removed->isNodeOccupied(n));
  EXPECT_EQ(node(*removed, 1.125, 0.005, 0.005), nullptr);  // the shadow stays unknown
  n = node(*removed, 0.505, 0.305, -0.195);
  ASSERT_NE(n, nullptr);
  EXPECT_TRUE(removed->isNodeOccupied(n));  // the table stays
  auto conservative = map.staticTree({3}, true, bbox);
  n = node(*conservative, 1.125, 0.005, 0.005);
  ASSERT_NE(n, nullptr);
  EXPECT_TRUE(conservative->isNodeOccupied(n));
  EXPECT_EQ(node(*conservative, 1.505, 0.005, 0.005), nullptr);  // outside the bbox: still unknown
}

TEST(OccupancyMap, FillObjectVolumeMarksOnlyUnknownVoxels) {
  OccupancyMap map = wallMap();
  UprightVolume v;
  v.cylinder = true;
  v.X_WO.translation() = Vec3(1.05, 0.0, 0.0);
  v.radius_m = 0.04;
  v.height_m = 0.1;
  const std::size_t n = map.fillObjectVolume(v, ownerOfObject(3));
  EXPECT_GT(n, 100u);
  EXPECT_EQ(map.owner(Vec3(1.05, 0.0, 0.0)), ownerOfObject(3));
  EXPECT_EQ(map.state(Vec3(0.5, 0.0, 0.0)), Occupancy::Free);
}

TEST(OccupancyMap, SaveAndLoadKeepTreeAndOwners) {
  const auto dir = test::scratchDir("occupancy_map_io");
  const OccupancyMap map = wallMap();
  map.save(dir / "map.bt");
  ASSERT_TRUE(std::filesystem::exists(dir / "map.bt.owners"));
  const OccupancyMap back = OccupancyMap::load(dir / "map.bt");
  EXPECT_DOUBLE_EQ(back.resolution(), 0.01);
  EXPECT_EQ(back.state(Vec3(0.5, 0.0, 0.0)), Occupancy::Free);
  EXPECT_EQ(back.owner(Vec3(1.005, 0.0, 0.0)), ownerOfObject(3));
  EXPECT_EQ(back.countOwned(ownerOfObject(3)), map.countOwned(ownerOfObject(3)));
  EXPECT_EQ(back.countOwned(kOwnerTable), 1u);
}

TEST(OccupancyMap, BadInputsAreErrors) {
  EXPECT_THROW(OccupancyMap(0.0), Error);
  OccupancyMap map(0.01);
  EXPECT_THROW(map.insertCloud({Vec3(1, 0, 0)}, {1, 2}, Vec3::Zero(), OccupancyMapConfig{}), Error);
  const auto dir = test::scratchDir("occupancy_map_bad");
  EXPECT_THROW(OccupancyMap::load(dir / "missing.bt"), Error);
  std::ofstream(dir / "junk.bt") << "not an octree";
  EXPECT_THROW(OccupancyMap::load(dir / "junk.bt"), Error);
}

}  // namespace
// The one-pass build of an empty map (tree written at once, free space pruned) and the
// voxel-by-voxel updates of a map that already holds something give the same free / occupied /
// unknown voxels and owners.
TEST(OccupancyMap, DirectBuildMatchesIncrementalUpdates) {
  std::vector<Vec3> pts;
  std::vector<int> labels;
  for (double x = -0.2; x <= 0.2001; x += 0.004)
    for (double y = -0.15; y <= 0.15001; y += 0.004) {
      // A table at z = 0 with a 6 cm high block on it.
      const bool block = std::abs(x) < 0.05 && std::abs(y) < 0.04;
      pts.emplace_back(x, y, block ? 0.0645 : 0.0045);
      labels.push_back(block ? ownerOfObject(0) : kOwnerTable);
    }
  OccupancyMapConfig c;
  c.ray_box_W.min = Vec3(-0.25, -0.2, -0.03);
  c.ray_box_W.max = Vec3(0.25, 0.2, 0.2);
  const Vec3 sensor(0.0, -0.8, 0.7);
  OccupancyMap direct(0.01);
  direct.insertCloud(pts, labels, sensor, c);
  OccupancyMap incremental(0.01);
  // One far point first, so the second insertion updates a non-empty tree voxel by voxel.
  incremental.insertCloud({Vec3(2.0, 2.0, 2.0)}, {kOwnerUnassigned}, Vec3(2.0, 2.0, 1.9), OccupancyMapConfig{});
  incremental.insertCloud(pts, labels, sensor, c);
  int free = 0, occupied = 0, unknown = 0;
  for (double z = -0.045; z <= 0.25; z += 0.01)
    for (double y = -0.245; y <= 0.25; y += 0.01)
      for (double x = -0.295; x <= 0.3; x += 0.01) {
        const Vec3 p(x, y, z);
        const Occupancy s = direct.state(p);
        ASSERT_EQ(s, incremental.state(p)) << x << " " << y << " " << z;
        ASSERT_EQ(direct.owner(p), incremental.owner(p)) << x << " " << y << " " << z;
        free += s == Occupancy::Free;
        occupied += s == Occupancy::Occupied;
        unknown += s == Occupancy::Unknown;
      }
  EXPECT_GT(free, 1000);
  EXPECT_GT(occupied, 1000);
  EXPECT_GT(unknown, 1000);  // under the table, behind the block
  EXPECT_EQ(direct.state(Vec3(0.0, 0.0, 0.03)), Occupancy::Unknown);  // inside the block
  EXPECT_EQ(direct.owner(Vec3(0.005, 0.005, 0.065)), ownerOfObject(0));
  EXPECT_EQ(direct.countOwned(ownerOfObject(0)), incremental.countOwned(ownerOfObject(0)));
  // Saved and loaded, the pruned tree reads back the same.
  const auto dir = test::scratchDir("occupancy_direct");
  direct.save(dir / "map.bt");
  const OccupancyMap back = OccupancyMap::load(dir / "map.bt");
  EXPECT_EQ(back.state(Vec3(0.0, -0.1, 0.1)), direct.state(Vec3(0.0, -0.1, 0.1)));
  EXPECT_EQ(back.owner(Vec3(0.005, 0.005, 0.065)), ownerOfObject(0));
}

TEST(OccupancyMap, FillObjectVolumesEqualsOneCallPerVolume) {
  UprightVolume a;
  a.cylinder = true;
  a.X_WO = poseFromXYZYaw(1.2, 0.0, 0.0, 0.0);
  a.radius_m = 0.05;
  a.height_m = 0.1;
  UprightVolume b;
  b.cylinder = false;
  b.X_WO = poseFromXYZYaw(1.2, 0.3, 0.0, 0.3);
  b.size_x_m = 0.08;
  b.size_y_m = 0.04;
  b.height_m = 0.1;
  OccupancyMap one = wallMap(), batch = wallMap();
  const std::size_t n1 = one.fillObjectVolume(a, ownerOfObject(5)) + one.fillObjectVolume(b, ownerOfObject(6));
  const std::size_t n2 = batch.fillObjectVolumes({{a, ownerOfObject(5)}, {b, ownerOfObject(6)}});
  EXPECT_EQ(n1, n2);
  EXPECT_GT(n2, 0u);
  EXPECT_EQ(one.countOwned(ownerOfObject(6)), batch.countOwned(ownerOfObject(6)));
  EXPECT_EQ(batch.owner(Vec3(1.205, 0.305, 0.005)), ownerOfObject(6));
  EXPECT_TRUE(batch.tree().isNodeOccupied(batch.tree().getRoot()));  // inner nodes updated
}

}  // namespace octoclear::world_model

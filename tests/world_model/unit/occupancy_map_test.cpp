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
}  // namespace octoclear::world_model

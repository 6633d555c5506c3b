#include "octoclear/tamp/static_map.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <octomap/OcTree.h>

#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

const char* toString(UnknownSpacePolicy p) {
  return p == UnknownSpacePolicy::Obstacle ? "obstacle" : "free";
}

UnknownSpacePolicy parseUnknownSpacePolicy(const std::string& text) {
  if (text == "obstacle") return UnknownSpacePolicy::Obstacle;
  if (text == "free") return UnknownSpacePolicy::Free;
  throw Error("unknown_space: got \"" + text + "\", expected \"obstacle\" or \"free\"");
}

namespace {

// Calls fn with the centre of every voxel (edge `res`) inside an OctoMap leaf of edge `size`
// centred at c (a pruned leaf covers several voxels).
template <typename Fn>
void forEachVoxelOfLeaf(const octomap::point3d& c, double size, double res, Fn&& fn) {
  const int n = std::max(1, static_cast<int>(std::lround(size / res)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        fn(Vec3(c.x() - size / 2 + (i + 0.5) * res, c.y() - size / 2 + (j + 0.5) * res, c.z() - size / 2 + (k + 0.5) * res));
}

world_model::AlignedBox3 defaultBox(const world_model::Scene& scene) {
  world_model::AlignedBox3 b;
  const auto& t = scene.table;
  if (t.support_polygon_W.size() >= 3) {
    b.min = Vec3(1e9, 1e9, 0.0105);
    b.max = Vec3(-1e9, -1e9, 0.8);
    for (const Vec2& p : t.support_polygon_W) {
      b.min.x() = std::min(b.min.x(), p.x());
      b.min.y() = std::min(b.min.y(), p.y());
      b.max.x() = std::max(b.max.x(), p.x());
      b.max.y() = std::max(b.max.y(), p.y());
    }
  } else {
    b.min = Vec3(-t.length_m / 2, -t.width_m / 2, 0.0105);
    b.max = Vec3(t.length_m / 2, t.width_m / 2, 0.8);
  }
  // Up to the tallest object + 10 cm: the region perception traces free space in
  // (docs/perception.md); above it the sensor's rays cross but are not traced.
  double top = 0.0;
  for (const auto& o : scene.objects)
    top = std::max(top, o.X_WO.translation().z() + 0.5 * o.shape.height_m);
  b.max.z() = (scene.objects.empty() ? 0.3 : top) + 0.10;
  return b;
}

/// Distance (metres) from p_W to the outside of an object's upright shape; 0 inside.
double distanceToShape(const world_model::MovableObject& o, const Vec3& p_W) {
  const Vec3 p = o.X_WO.inverse() * p_W;
  const double dz = std::max(0.0, std::abs(p.z()) - 0.5 * o.shape.height_m);
  double dxy = 0.0;
  if (o.shape.type == world_model::ShapeType::Cylinder) {
    dxy = std::max(0.0, std::hypot(p.x(), p.y()) - o.shape.radius_m);
  } else {
    dxy = std::hypot(std::max(0.0, std::abs(p.x()) - 0.5 * o.shape.size_x_m),
                     std::max(0.0, std::abs(p.y()) - 0.5 * o.shape.size_y_m));
  }
  return std::hypot(dxy, dz);
}

}  // namespace

namespace {

/// Whether p_W lies inside the camera's image and range.
bool inCameraView(const world_model::Camera& cam, const Pose& X_CW, const Vec3& p_W) {
  const Vec3 p_C = X_CW * p_W;
  const double range = p_C.norm();
  if (p_C.z() <= 1e-6 || range < cam.min_range_m || range > cam.max_range_m) return false;
  const double u = cam.fx * p_C.x() / p_C.z() + cam.cx;
  const double v = cam.fy * p_C.y() / p_C.z() + cam.cy;
  return u >= -0.5 && v >= -0.5 && u <= cam.width_px - 0.5 && v <= cam.height_px - 0.5;
}

}  // namespace

StaticMap::StaticMap(std::shared_ptr<const world_model::OccupancyMap> map,
                     const world_model::Scene& scene, const Vec3& sensor_origin_W,
                     const StaticMapConfig& config)
    : map_(std::move(map)), config_(config) {
  if (!map_) throw Error("StaticMap: no occupancy map given");
  box_W_ = config.unknown_box_W.empty() ? defaultBox(scene) : config.unknown_box_W;
  for (const auto& o : scene.objects) object_ids_.insert(o.id);
  const octomap::OcTree& t = map_->tree();
  const double res = t.getResolution();
  octomap::OcTreeKey kmin, kmax;
  const bool box_ok =
      t.coordToKeyChecked(octomap::point3d(box_W_.min.x(), box_W_.min.y(), box_W_.min.z()), kmin) &&
      t.coordToKeyChecked(octomap::point3d(box_W_.max.x(), box_W_.max.y(), box_W_.max.z()), kmax);
  std::optional<Pose> X_CW;
  if (scene.camera) X_CW = scene.camera->X_WC.inverse();
  const octomap::point3d origin(sensor_origin_W.x(), sensor_origin_W.y(), sensor_origin_W.z());
  octomap::KeyRay ray;
  if (box_ok) {
    octomap::OcTreeKey k;
    for (k[0] = kmin[0]; k[0] <= kmax[0]; ++k[0])
      for (k[1] = kmin[1]; k[1] <= kmax[1]; ++k[1])
        for (k[2] = kmin[2]; k[2] <= kmax[2]; ++k[2]) {
          // Every voxel whose key lies between the corners' keys, as OccupancyMap::staticTree.
          ++counts_.box_voxels;
          if (t.search(k) != nullptr) continue;  // observed (free or occupied)
          ++counts_.unknown;
          if (config_.unknown_space != UnknownSpacePolicy::Obstacle) continue;
          const octomap::point3d c = t.keyToCoord(k);
          const Vec3 c_W(c.x(), c.y(), c.z());
          // Walk the line of sight towards the sensor: the first occupied voxel decides whose
          // shadow this is; the first observed one, when free and near, makes it seen free.
          int owner = -2;  // -2: nothing occupied on the way
          double first_free_m = -1.0;
          if (t.computeRayKeys(c, origin, ray)) {
            for (const auto& rk : ray) {
              if (rk == k) continue;
              const octomap::OcTreeNode* n = t.search(rk);
              if (!n) continue;
              const octomap::point3d q = t.keyToCoord(rk);
              if (t.isNodeOccupied(n)) {
                owner = map_->owner(Vec3(q.x(), q.y(), q.z()));
                break;
              }
              if (first_free_m < 0.0) first_free_m = (q - c).norm();
            }
          }
          const int id = owner - world_model::ownerOfObject(0);
          if (owner >= world_model::ownerOfObject(0) && object_ids_.count(id)) {
            shadows_[id].push_back(c_W);
            shadow_owner_[{k[0], k[1], k[2]}] = id;
            ++counts_.shadow;
          } else if (owner != -2) {
            occluded_static_.push_back(c_W);  // the table, unassigned voxels, unknown owners
            ++counts_.occluded_static;
          } else if (first_free_m >= 0.0 && first_free_m <= config_.seen_free_max_gap_m + 0.5 * res) {
            seen_free_.push_back(c_W);
            ++counts_.seen_free;
          } else {
            unobstructed_.push_back(c_W);
            if (X_CW && !inCameraView(*scene.camera, *X_CW, c_W)) ++counts_.out_of_view;
            else ++counts_.unobstructed;
          }
        }
  }
  if (config_.own_shadow_margin_m > 0.0)
    for (const auto& o : scene.objects) {
      auto it = shadows_.find(o.id);
      if (it == shadows_.end()) continue;
      for (const Vec3& c : it->second)
        if (distanceToShape(o, c) < config_.own_shadow_margin_m) near_shadows_[o.id].push_back(c);
        else far_shadows_[o.id].push_back(c);
    }
  else
    far_shadows_ = shadows_;
  // Objects whose whole shadow is assumed free (the target: it stays until it is grasped, so
  // what it hides could never be revealed by moving it first).
  std::size_t freed = 0;
  for (int id : config_.shadow_free_ids) {
    auto it = far_shadows_.find(id);
    if (it == far_shadows_.end()) continue;
    freed_shadows_[id] = it->second.size();
    freed += it->second.size();
    far_shadows_.erase(it);
  }
  for (const auto& [id, cs] : near_shadows_) counts_.near_shadow += cs.size();
  if (config_.unknown_space == UnknownSpacePolicy::Obstacle) {
    counts_.assumed_free = counts_.near_shadow + freed + (config_.unobstructed_free ? unobstructed_.size() : 0);
    counts_.obstacles = counts_.shadow - counts_.near_shadow - freed + counts_.occluded_static +
                        (config_.unobstructed_free ? 0 : unobstructed_.size());
  } else {
    counts_.assumed_free = counts_.unknown;
  }
  if (!config_.keep_table_voxels) {
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
      if (!t.isNodeOccupied(*it)) continue;
      forEachVoxelOfLeaf(it.getCoordinate(), it.getSize(), res, [&](const Vec3& p) {
        if (map_->owner(p) == world_model::kOwnerTable) table_voxels_.push_back(p);
      });
    }
  }
  std::set<int> with_shadows;
  for (const auto& [id, cs] : far_shadows_) with_shadows.insert(id);
  no_shadows_tree_ = tree(with_shadows);
}

std::vector<Vec3> StaticMap::unknownObstacleVoxels(const std::set<int>& moved_ids) const {
  std::vector<Vec3> out;
  if (config_.unknown_space != UnknownSpacePolicy::Obstacle) return out;
  const octomap::OcTree& t = map_->tree();
  for (const auto& [id, cs] : far_shadows_)
    if (!moved_ids.count(id)) out.insert(out.end(), cs.begin(), cs.end());
  out.insert(out.end(), occluded_static_.begin(), occluded_static_.end());
  if (!config_.unobstructed_free) out.insert(out.end(), unobstructed_.begin(), unobstructed_.end());
  std::sort(out.begin(), out.end(), [&](const Vec3& a, const Vec3& b) {
    const auto ka = t.coordToKey(a.x(), a.y(), a.z()), kb = t.coordToKey(b.x(), b.y(), b.z());
    return ka[0] != kb[0] ? ka[0] < kb[0] : ka[1] != kb[1] ? ka[1] < kb[1] : ka[2] < kb[2];
  });
  return out;
}

std::vector<Vec3> StaticMap::staticOccupiedVoxels(double margin_m) const {
  std::vector<Vec3> out;
  const octomap::OcTree& t = map_->tree();
  const double res = t.getResolution();
  const Vec3 lo(box_W_.min.x() - margin_m, box_W_.min.y() - margin_m, -0.5 * res);
  const Vec3 hi(box_W_.max.x() + margin_m, box_W_.max.y() + margin_m, box_W_.max.z());
  for (auto it = t.begin_leafs_bbx(octomap::point3d(lo.x(), lo.y(), lo.z()), octomap::point3d(hi.x(), hi.y(), hi.z())),
            end = t.end_leafs_bbx();
       it != end; ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    forEachVoxelOfLeaf(it.getCoordinate(), it.getSize(), res, [&](const Vec3& p) {
      const int owner = map_->owner(p);
      if (owner >= world_model::ownerOfObject(0) && object_ids_.count(owner - world_model::ownerOfObject(0))) return;
      if (owner == world_model::kOwnerTable && !config_.keep_table_voxels) return;
      out.push_back(p);
    });
  }
  return out;
}

std::shared_ptr<const octomap::OcTree> StaticMap::tree(const std::set<int>& moved_ids) const {
  // Observed space as seen (the objects' voxels freed), then the unknown obstacles set occupied;
  // every other unknown voxel stays unknown, which the collision checker treats as free.
  std::shared_ptr<octomap::OcTree> t = map_->staticTree(object_ids_, /*unknown_as_occupied=*/false, box_W_);
  const float free_log = t->getClampingThresMinLog();
  const float occ_log = t->getClampingThresMaxLog();
  for (const Vec3& c : table_voxels_)
    t->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), free_log, /*lazy_eval=*/true);
  for (const Vec3& c : unknownObstacleVoxels(moved_ids))
    t->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), occ_log, /*lazy_eval=*/true);
  t->updateInnerOccupancy();
  t->prune();
  return t;
}

std::shared_ptr<const octomap::OcTree> StaticMap::shadowTree(int id) const {
  if (config_.unknown_space != UnknownSpacePolicy::Obstacle) return nullptr;
  auto it = far_shadows_.find(id);
  if (it == far_shadows_.end() || it->second.empty()) return nullptr;
  auto t = std::make_shared<octomap::OcTree>(map_->tree().getResolution());
  const float occ_log = t->getClampingThresMaxLog();
  for (const Vec3& c : it->second) t->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), occ_log, /*lazy_eval=*/true);
  t->updateInnerOccupancy();
  t->prune();
  return t;
}

std::shared_ptr<const octomap::OcTree> StaticMap::treeWithoutShadows() const { return no_shadows_tree_; }

int StaticMap::shadowOwnerAt(const Vec3& p_W) const {
  octomap::OcTreeKey k;
  if (!map_->tree().coordToKeyChecked(octomap::point3d(p_W.x(), p_W.y(), p_W.z()), k)) return -1;
  const auto it = shadow_owner_.find({k[0], k[1], k[2]});
  return it == shadow_owner_.end() ? -1 : it->second;
}

std::size_t StaticMap::shadowSize(int id) const {
  auto it = shadows_.find(id);
  return it == shadows_.end() ? 0 : it->second.size();
}

std::vector<std::string> StaticMap::assumptions(const std::set<int>& moved_ids) const {
  std::vector<std::string> out;
  if (config_.unknown_space == UnknownSpacePolicy::Free)
    out.push_back("unknown space assumed free (unknown_space: free): " + std::to_string(counts_.unknown) +
                  " voxels");
  if (config_.unknown_space == UnknownSpacePolicy::Obstacle && config_.unobstructed_free) {
    if (counts_.unobstructed > 0)
      out.push_back("unknown space with nothing in front of it in the camera's view (no return) assumed free: " +
                    std::to_string(counts_.unobstructed) + " voxels");
    if (counts_.out_of_view > 0)
      out.push_back("unknown space outside the camera's view assumed free: " +
                    std::to_string(counts_.out_of_view) + " voxels");
  }
  if (counts_.seen_free > 0)
    out.push_back("unknown space between observed rays taken as seen free: " +
                  std::to_string(counts_.seen_free) + " voxels");
  for (const auto& [id, cs] : near_shadows_) {
    std::ostringstream m;
    m << "space hidden by OBJECT" << id << " within " << config_.own_shadow_margin_m
      << " m of it assumed free: " << cs.size() << " voxels";
    out.push_back(m.str());
  }
  for (const auto& [id, n] : freed_shadows_)
    if (n > 0)
      out.push_back("space hidden by OBJECT" + std::to_string(id) + " beyond " +
                    std::to_string(config_.own_shadow_margin_m).substr(0, 4) +
                    " m assumed free (it stays until it is grasped, so nothing could reveal it first): " +
                    std::to_string(n) + " voxels");
  for (int id : moved_ids) {
    if (freed_shadows_.count(id)) continue;
    const std::size_t n = shadowSize(id);
    if (n > 0)
      out.push_back("space hidden by OBJECT" + std::to_string(id) +
                    " assumed free after it was moved: " + std::to_string(n) + " voxels");
  }
  return out;
}

}  // namespace octoclear::tamp

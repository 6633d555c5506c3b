#include "octoclear/tamp/static_map.h"

#include <algorithm>
#include <cmath>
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

world_model::AlignedBox3 defaultBox(const world_model::Scene& scene) {
  world_model::AlignedBox3 b;
  const auto& t = scene.table;
  if (t.support_polygon_W.size() >= 3) {
    b.min = Vec3(1e9, 1e9, 0.01);
    b.max = Vec3(-1e9, -1e9, 0.8);
    for (const Vec2& p : t.support_polygon_W) {
      b.min.x() = std::min(b.min.x(), p.x());
      b.min.y() = std::min(b.min.y(), p.y());
      b.max.x() = std::max(b.max.x(), p.x());
      b.max.y() = std::max(b.max.y(), p.y());
    }
  } else {
    b.min = Vec3(-t.length_m / 2, -t.width_m / 2, 0.01);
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

StaticMap::StaticMap(std::shared_ptr<const world_model::OccupancyMap> map,
                     const world_model::Scene& scene, const Vec3& sensor_origin_W,
                     const StaticMapConfig& config)
    : map_(std::move(map)), config_(config) {
  if (!map_) throw Error("StaticMap: no occupancy map given");
  box_W_ = config.unknown_box_W.empty() ? defaultBox(scene) : config.unknown_box_W;
  for (const auto& o : scene.objects) object_ids_.insert(o.id);
  if (config_.unknown_space == UnknownSpacePolicy::Obstacle) {
    const octomap::OcTree& t = map_->tree();
    octomap::OcTreeKey kmin, kmax;
    if (t.coordToKeyChecked(octomap::point3d(box_W_.min.x(), box_W_.min.y(), box_W_.min.z()), kmin) &&
        t.coordToKeyChecked(octomap::point3d(box_W_.max.x(), box_W_.max.y(), box_W_.max.z()), kmax)) {
      const octomap::point3d origin(sensor_origin_W.x(), sensor_origin_W.y(), sensor_origin_W.z());
      octomap::OcTreeKey k;
      for (k[0] = kmin[0]; k[0] <= kmax[0]; ++k[0])
        for (k[1] = kmin[1]; k[1] <= kmax[1]; ++k[1])
          for (k[2] = kmin[2]; k[2] <= kmax[2]; ++k[2]) {
            // Every voxel whose key lies between the corners' keys, as OccupancyMap::staticTree.
            const octomap::point3d c = t.keyToCoord(k);
            if (t.search(k) != nullptr) continue;  // observed (free or occupied)
            ++unknown_voxels_;
            const octomap::point3d dir = origin - c;
            const double range = dir.norm();
            if (range <= 0.0) continue;
            octomap::point3d hit;
            if (!t.castRay(c, dir, hit, /*ignoreUnknownCells=*/true, range)) continue;
            const int owner = map_->owner(Vec3(hit.x(), hit.y(), hit.z()));
            const int id = owner - world_model::ownerOfObject(0);
            if (owner >= world_model::ownerOfObject(0) && object_ids_.count(id))
              shadows_[id].push_back(Vec3(c.x(), c.y(), c.z()));
          }
    }
  }
  if (config_.own_shadow_margin_m > 0.0)
    for (const auto& o : scene.objects) {
      auto it = shadows_.find(o.id);
      if (it == shadows_.end()) continue;
      for (const Vec3& c : it->second)
        if (distanceToShape(o, c) < config_.own_shadow_margin_m) near_shadows_[o.id].push_back(c);
    }
  if (!config_.keep_table_voxels) {
    const octomap::OcTree& t = map_->tree();
    const double res = t.getResolution();
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
      if (!t.isNodeOccupied(*it)) continue;
      const double size = it.getSize();
      const octomap::point3d c0 = it.getCoordinate();
      const int n = std::max(1, static_cast<int>(std::lround(size / res)));
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            const Vec3 p(c0.x() - size / 2 + (i + 0.5) * res, c0.y() - size / 2 + (j + 0.5) * res,
                         c0.z() - size / 2 + (k + 0.5) * res);
            if (map_->owner(p) == world_model::kOwnerTable) table_voxels_.push_back(p);
          }
    }
  }
  base_tree_ = tree({});
}

std::shared_ptr<const octomap::OcTree> StaticMap::tree(const std::set<int>& moved_ids) const {
  if (moved_ids.empty() && base_tree_) return base_tree_;
  std::shared_ptr<octomap::OcTree> t = map_->staticTree(
      object_ids_, config_.unknown_space == UnknownSpacePolicy::Obstacle, box_W_);
  const float free_log = t->getClampingThresMinLog();
  for (const Vec3& c : table_voxels_) t->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), free_log);
  for (const auto& [id, cs] : near_shadows_)
    for (const Vec3& c : cs) t->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), free_log);
  for (int id : moved_ids) {
    auto it = shadows_.find(id);
    if (it == shadows_.end()) continue;
    for (const Vec3& c : it->second)
      t->setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), free_log);
  }
  return t;
}

std::size_t StaticMap::shadowSize(int id) const {
  auto it = shadows_.find(id);
  return it == shadows_.end() ? 0 : it->second.size();
}

std::vector<std::string> StaticMap::assumptions(const std::set<int>& moved_ids) const {
  std::vector<std::string> out;
  if (config_.unknown_space == UnknownSpacePolicy::Free)
    out.push_back("unknown space assumed free (unknown_space: free)");
  for (const auto& [id, cs] : near_shadows_) {
    std::ostringstream m;
    m << "space hidden by OBJECT" << id << " within " << config_.own_shadow_margin_m
      << " m of it assumed free: " << cs.size() << " voxels";
    out.push_back(m.str());
  }
  for (int id : moved_ids) {
    const std::size_t n = shadowSize(id);
    if (n > 0)
      out.push_back("space hidden by OBJECT" + std::to_string(id) +
                    " assumed free after it was moved: " + std::to_string(n) + " voxels");
  }
  return out;
}

}  // namespace octoclear::tamp

// Map building stage: the valid points, labelled, into an OccupancyMap in W (free space traced
// over the table region), the unknown fraction over the table, and each object's unseen inside
// marked as its own.
#include <algorithm>

#include "pipeline.h"

namespace octoclear::perception::detail {

double buildMap(const MapInput& in, world_model::OccupancyMap& map) {
  const auto& cfg = in.cfg;
  const auto& tbl = in.scene.table;
  std::vector<Vec3> mp;
  std::vector<int> ml;
  mp.reserve(in.pre.valid.size());
  ml.reserve(in.pre.valid.size());
  for (int i : in.pre.valid) {
    mp.push_back(in.sp.PW[i]);
    ml.push_back(in.labels[i]);
  }
  world_model::OccupancyMapConfig mc;
  mc.resolution_m = cfg.map_resolution_m;
  mc.max_range_m = cfg.max_range_m;
  const double Lh = tbl.length_m / 2 + cfg.map_margin_m, Wh = tbl.width_m / 2 + cfg.map_margin_m;
  mc.ray_box_W.min = Vec3(-Lh, -Wh, -0.03);
  mc.ray_box_W.max = Vec3(Lh, Wh, std::max(in.tallest_m, 0.1) + cfg.map_margin_m);
  map.insertCloud(mp, ml, in.sensor_W, mc);
  world_model::AlignedBox3 nb;
  nb.min = Vec3(-tbl.length_m / 2, -tbl.width_m / 2, 0.5 * cfg.map_resolution_m);
  nb.max = Vec3(tbl.length_m / 2, tbl.width_m / 2, std::max(in.tallest_m, 0.1));
  const double unknown_fraction = map.unknownFraction(nb);
  if (cfg.fill_object_volumes) {
    std::vector<std::pair<world_model::UprightVolume, int>> volumes;
    for (const auto& o : in.scene.objects) {
      world_model::UprightVolume v;
      v.cylinder = o.shape.type == world_model::ShapeType::Cylinder;
      v.X_WO = o.X_WO;
      v.radius_m = o.shape.radius_m;
      v.size_x_m = o.shape.size_x_m;
      v.size_y_m = o.shape.size_y_m;
      v.height_m = o.shape.height_m;
      volumes.emplace_back(v, world_model::ownerOfObject(o.id));
    }
    map.fillObjectVolumes(volumes);
  }
  return unknown_fraction;
}

}  // namespace octoclear::perception::detail

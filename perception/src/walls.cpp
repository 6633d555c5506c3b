// Walls stage: the other candidate planes that stand upright beside an edge of the table and
// face it (PerceptionConfig::wall_*).
#include <algorithm>
#include <cmath>

#include "pipeline.h"
#include "octoclear/world_model/footprint.h"

namespace octoclear::perception::detail {
namespace {

// The wall candidate plane `c` makes along `edge`, if it qualifies.
std::optional<WallReport> wallAt(const Preprocessed& pre, const TablePlane& tp, const PlaneCandidate& c,
                                 world_model::TableEdge edge, const Vec2& n2, const PerceptionConfig& cfg) {
  const double cos_tilt = std::cos(cfg.wall_max_tilt_deg * M_PI / 180.0);
  const auto& tbl = tp.model;
  const Vec2 out = world_model::tableEdgeOutward(edge), along_dir(-out.y(), out.x());
  const double half = 0.5 * (out.x() != 0.0 ? tbl.length_m : tbl.width_m);
  const double half_along = 0.5 * (out.x() != 0.0 ? tbl.width_m : tbl.length_m);
  if (-n2.dot(out) < cos_tilt) return std::nullopt;  // it must face the table across this edge
  std::vector<double> off, along, up;
  for (int i : c.inliers) {
    const Vec3 p = tp.X_WS * pre.P[i];
    off.push_back(Vec2(p.x(), p.y()).dot(out) - half);
    along.push_back(Vec2(p.x(), p.y()).dot(along_dir));
    up.push_back(p.z());
  }
  WallReport w;
  w.edge = edge;
  w.offset_m = percentile(off, 0.5);
  w.width_m = percentile(along, 0.95) - percentile(along, 0.05);
  w.height_m = percentile(up, 0.95);
  w.points = static_cast<int>(c.inliers.size());
  if (w.offset_m < -0.05 || w.offset_m > cfg.wall_max_offset_m) return std::nullopt;
  if (w.width_m < cfg.wall_min_coverage * 2.0 * half_along || w.height_m < cfg.wall_min_height_m) return std::nullopt;
  return w;
}

}  // namespace

std::vector<WallReport> findWalls(const Preprocessed& pre, const TablePlane& tp, const PerceptionConfig& cfg) {
  std::vector<WallReport> walls;
  if (!(cfg.wall_min_coverage > 0)) return walls;
  for (std::size_t k = 0; k < tp.cands.size(); ++k) {
    if (static_cast<int>(k) == tp.best) continue;
    const Vec3 n_W = tp.X_WS.linear() * tp.cands[k].plane.n;  // towards the sensor
    if (std::abs(n_W.z()) > std::sin(cfg.wall_max_tilt_deg * M_PI / 180.0)) continue;
    const Vec2 n2 = Vec2(n_W.x(), n_W.y()).normalized();
    // Not the sensor's side (-y).
    for (const auto edge : {world_model::TableEdge::MinusX, world_model::TableEdge::PlusX, world_model::TableEdge::PlusY}) {
      const auto w = wallAt(pre, tp, tp.cands[k], edge, n2, cfg);
      if (!w) continue;
      bool known = false;
      for (const auto& o : walls) known |= o.edge == w->edge;
      if (!known) walls.push_back(*w);
    }
  }
  std::sort(walls.begin(), walls.end(), [](const WallReport& a, const WallReport& b) { return a.edge < b.edge; });
  return walls;
}

}  // namespace octoclear::perception::detail

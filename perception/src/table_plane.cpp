// Table plane stage: candidate planes (RANSAC on a subsample), the supporting one (the plane
// with objects standing on it, not the largest), W from its support region's minimum-area
// rectangle, and the table's height from a floor below.
#include <algorithm>
#include <cmath>

#include "geometry2d.h"
#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

// Planes extracted one after another from the subsample `sub`, each kept as its largest
// connected piece with its hull.
std::vector<PlaneCandidate> extractPlanes(const Preprocessed& pre, const std::vector<int>& sub,
                                          const PerceptionConfig& cfg) {
  const auto& P = pre.P;
  std::mt19937 rng(cfg.ransac_seed);
  std::vector<PlaneCandidate> cands;
  std::vector<int> rest = sub;
  const std::size_t min_in = std::max<std::size_t>(30, static_cast<std::size_t>(cfg.plane_min_fraction * sub.size()));
  for (int k = 0; k < cfg.plane_max_candidates && rest.size() >= min_in; ++k) {
    Plane pl;
    std::vector<int> in_pos;
    if (!ransacPlane(P, rest, cfg.plane_distance_m, cfg.ransac_iterations, rng, pl, in_pos)) break;
    if (in_pos.size() < min_in) break;
    if (pl.dist(pre.origin_S) < 0) {
      pl.n = -pl.n;
      pl.d = -pl.d;
    }
    std::vector<int> in_idx;
    std::vector<char> is_in(rest.size(), 0);
    for (int q : in_pos) {
      in_idx.push_back(rest[q]);
      is_in[q] = 1;
    }
    std::vector<int> next;
    for (std::size_t q = 0; q < rest.size(); ++q)
      if (!is_in[q]) next.push_back(rest[q]);
    rest.swap(next);
    PlaneCandidate c;
    c.plane = pl;
    c.inliers = largestCluster(P, in_idx, 1.5 * cfg.plane_sample_leaf_m);
    if (c.inliers.size() < min_in) continue;
    planeBasis(pl.n, c.e1, c.e2);
    c.origin = -pl.d * pl.n;
    std::vector<Vec2> q;
    for (int i : c.inliers) q.push_back(toPlane2D(c, P[i]));
    c.hull = detail::convexHull(q);
    if (c.hull.size() < 3) continue;
    cands.push_back(std::move(c));
  }
  return cands;
}

// Score: subsample points standing on the plane inside its hull, not on another plane. A plane
// with a large parallel plane 0.3 to 1.3 m above it (a table over a floor) is a floor: it loses
// unless it has far more standing on it.
void scorePlanes(const Preprocessed& pre, const Intrinsics& intr, const std::vector<int>& sub,
                 std::vector<PlaneCandidate>& cands, const PerceptionConfig& cfg) {
  const auto& P = pre.P;
  std::vector<char> on_some_plane(P.size(), 0);
  for (const auto& c : cands)
    for (int i : c.inliers) on_some_plane[i] = 1;
  for (auto& c : cands) {
    const PolygonRaster raster(c.hull, 0.05, 0.02);
    if (cfg.up_hint_S) {
      const double ang = std::acos(std::clamp(c.plane.n.dot(cfg.up_hint_S->normalized()), -1.0, 1.0));
      if (ang > cfg.up_hint_max_angle_deg * M_PI / 180.0) {
        c.score = -1;
        continue;
      }
    }
    std::size_t count = 0;
    for (int i : sub) {
      if (on_some_plane[i]) continue;
      const double h = c.plane.dist(P[i]);
      const double noise_h = 3.0 * kinectSigma((P[i] - pre.origin_S).norm());
      if (h < std::max(cfg.object_min_height_m + 0.005, noise_h) || h > cfg.object_max_height_m) continue;
      if (raster.at(toPlane2D(c, P[i])) > cfg.hull_margin_m) continue;
      ++count;
    }
    c.objects = count;
    // Objects standing on it count most; a plane facing image-up (a camera looks down on its
    // table) is preferred over a wall; its size breaks ties.
    double facing = 1.0;
    if (intr.camera_frame) facing = 0.5 + std::max(0.0, c.plane.n.dot(intr.image_up_S));
    c.score = (static_cast<double>(count) + 0.02 * static_cast<double>(c.inliers.size())) * facing;
  }
  for (auto& f : cands) {
    if (f.score <= 0) continue;
    for (const auto& t : cands) {
      if (&t == &f || t.inliers.size() < f.inliers.size() / 20) continue;
      if (std::abs(t.plane.n.dot(f.plane.n)) < std::cos(10.0 * M_PI / 180.0)) continue;
      double h = 0;
      for (int i : t.inliers) h += f.plane.dist(P[i]);
      h /= static_cast<double>(t.inliers.size());
      if (h >= cfg.floor_min_drop_m && h <= cfg.floor_max_drop_m) {
        f.score *= 0.05;
        break;
      }
    }
  }
}

// The plane refitted on the full-resolution inliers inside the hull of candidate T.
Plane refitTable(const Preprocessed& pre, const PlaneCandidate& T, const PerceptionConfig& cfg) {
  Plane table = T.plane;
  const PolygonRaster T_raster(T.hull, 0.02, 0.01);
  std::vector<Vec3> in;
  const std::size_t step = std::max<std::size_t>(1, pre.valid.size() / 60000);
  for (std::size_t k = 0; k < pre.valid.size(); k += step) {
    const Vec3& p = pre.P[pre.valid[k]];
    if (std::abs(table.dist(p)) < cfg.table_inlier_m && T_raster.at(toPlane2D(T, p)) < 0.01) {
      in.push_back(p);
    }
  }
  Plane refit;
  if (fitPlane(in, refit)) {
    if (refit.n.dot(table.n) < 0) {
      refit.n = -refit.n;
      refit.d = -refit.d;
    }
    if (refit.n.dot(table.n) > std::cos(5.0 * M_PI / 180.0)) table = refit;
  }
  return table;
}

// W from the support region's minimum-area rectangle (the sensor on W's -y side), and the
// table's length, width and support polygon.
void tableFrame(const Preprocessed& pre, TablePlane& tp) {
  const PlaneCandidate& T = tp.cands[static_cast<std::size_t>(tp.best)];
  const Plane& table = tp.table;
  std::vector<Vec2> hull2;  // in T's basis, projected onto the refined plane
  for (const auto& h : T.hull) hull2.push_back(h);
  const detail::OrientedRect rect = detail::minAreaRect(hull2);
  Vec3 z_S = table.n;
  Vec3 x_S = (rect.axis_long.x() * T.e1 + rect.axis_long.y() * T.e2);
  x_S = (x_S - x_S.dot(z_S) * z_S).normalized();
  Vec3 y_S = z_S.cross(x_S);
  Vec3 c_S = T.origin + rect.center.x() * T.e1 + rect.center.y() * T.e2;
  c_S -= table.dist(c_S) * z_S;
  if ((pre.origin_S - c_S).dot(y_S) > 0) {  // the sensor on W's -y side
    x_S = -x_S;
    y_S = -y_S;
  }
  tp.X_SW = Pose::Identity();
  tp.X_SW.linear().col(0) = x_S;
  tp.X_SW.linear().col(1) = y_S;
  tp.X_SW.linear().col(2) = z_S;
  tp.X_SW.translation() = c_S;
  tp.X_WS = tp.X_SW.inverse();
  tp.model.length_m = rect.length;
  tp.model.width_m = rect.width;
  std::vector<Vec2> hull_W;
  for (const auto& h : hull2) {
    const Vec3 p_S = T.origin + h.x() * T.e1 + h.y() * T.e2;
    const Vec3 p_W = tp.X_WS * p_S;
    hull_W.emplace_back(p_W.x(), p_W.y());
  }
  tp.model.support_polygon_W = detail::convexHull(hull_W);
}

// Table height from a parallel plane below (the floor); the default when none is seen.
void tableHeight(const Preprocessed& pre, TablePlane& tp, const PerceptionConfig& cfg) {
  tp.model.height_m = cfg.table_default_height_m;
  for (std::size_t k = 0; k < tp.cands.size(); ++k) {
    if (static_cast<int>(k) == tp.best) continue;
    const Plane& f = tp.cands[k].plane;
    if (std::abs(f.n.dot(tp.table.n)) < std::cos(10.0 * M_PI / 180.0)) continue;
    double drop = 0;
    for (int i : tp.cands[k].inliers) drop += tp.table.dist(pre.P[i]);
    drop = -drop / static_cast<double>(tp.cands[k].inliers.size());
    if (drop >= cfg.floor_min_drop_m && drop <= cfg.floor_max_drop_m) {
      tp.model.height_m = drop;
      tp.floor_seen = true;
      break;
    }
  }
}

}  // namespace

Vec2 toPlane2D(const PlaneCandidate& c, const Vec3& p) {
  const Vec3 q = p - c.origin;
  return Vec2(q.dot(c.e1), q.dot(c.e2));
}

TablePlane findTablePlane(const Preprocessed& pre, const Intrinsics& intr, const PerceptionConfig& cfg) {
  TablePlane tp;
  const std::vector<int> sub = voxelSubsample(pre.P, pre.valid, cfg.plane_sample_leaf_m);
  tp.cands = extractPlanes(pre, sub, cfg);
  scorePlanes(pre, intr, sub, tp.cands, cfg);
  for (std::size_t k = 0; k < tp.cands.size(); ++k)
    if (tp.cands[k].score > 0 && (tp.best < 0 || tp.cands[k].score > tp.cands[tp.best].score))
      tp.best = static_cast<int>(k);
  if (tp.best < 0) return tp;
  tp.table = refitTable(pre, tp.cands[static_cast<std::size_t>(tp.best)], cfg);
  tableFrame(pre, tp);
  tableHeight(pre, tp, cfg);
  return tp;
}

}  // namespace octoclear::perception::detail

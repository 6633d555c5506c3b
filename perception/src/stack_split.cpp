#include "stack_split.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace octoclear::perception::detail {
namespace {

double quantile(std::vector<double>& v, double q) {
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Side {
  double u = 0.0;  // across the viewing direction (m)
  double d = 0.0;  // along it, away from the sensor (m)
  double z = 0.0;
  int pixel = -1;
  int bin = 0;     // floor(z / kBin), clamped
};

// Cuts and bands lie on a 5 mm grid of heights: the side points are ordered by their bin
// (a counting sort, linear), which is all the bands need.
constexpr double kBin = 0.005;
constexpr int kBins = 200;  // 0 to 1 m
int binOf(double z) { return std::clamp(static_cast<int>(std::floor(z / kBin)), 0, kBins - 1); }
void sortByBin(std::vector<Side>& sides) {
  std::array<int, kBins + 1> start{};
  for (Side& s : sides) {
    s.bin = binOf(s.z);
    ++start[s.bin + 1];
  }
  for (int b = 0; b < kBins; ++b) start[b + 1] += start[b];
  std::vector<Side> out(sides.size());
  for (const Side& s : sides) out[start[s.bin]++] = s;
  sides.swap(out);
}

// The outline of the side points with z in [z0, z1): left edge, right edge, front; nullopt-like
// (ok = false) with fewer than n_min points.
struct Outline {
  bool ok = false;
  std::array<double, 3> e{};  // left, right, front
};

Outline outline(const std::vector<Side>& sides, double z0, double z1, int n_min) {
  // sides are in bin order; band limits lie on bin boundaries
  const int b0 = binOf(z0 + 0.5 * kBin), b1 = binOf(z1 + 0.5 * kBin);
  auto lo = std::lower_bound(sides.begin(), sides.end(), b0, [](const Side& s, int b) { return s.bin < b; });
  auto hi = std::lower_bound(lo, sides.end(), b1, [](const Side& s, int b) { return s.bin < b; });
  Outline o;
  if (hi - lo < n_min) return o;
  std::vector<double> u, d;
  for (auto it = lo; it != hi; ++it) {
    u.push_back(it->u);
    d.push_back(it->d);
  }
  o.e[0] = quantile(u, 0.03);
  o.e[1] = quantile(u, 0.97);
  o.e[2] = quantile(d, 0.05);
  o.ok = true;
  return o;
}

// Every k-th of the (bin-ordered) side points, at most kPreviewSides: a cheap preview of the
// outlines that only decides which cuts are worth the exact outlines; `n_min` scaled with k.
constexpr std::size_t kPreviewSides = 500;
std::vector<Side> preview(const std::vector<Side>& sides, int n_min, int& preview_min) {
  const std::size_t k = std::max<std::size_t>(1, (sides.size() + kPreviewSides - 1) / kPreviewSides);
  std::vector<Side> out;
  out.reserve(sides.size() / k + 1);
  for (std::size_t i = 0; i < sides.size(); i += k) out.push_back(sides[i]);
  preview_min = std::max(5, static_cast<int>(n_min / k));
  return out;
}

double maxDiff(const Outline& a, const Outline& b) {
  double m = 0.0;
  for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(a.e[k] - b.e[k]));
  return m;
}

/// A segment as the sensor sees it: its points' heights, its centroid (top view), its top (the
/// heights' 98th percentile) and the view frame there (v from the sensor through the centroid,
/// l to v's left), each point's position across the view (u, from the centroid) and its side
/// points (normal within 60 degrees of horizontal: not a top) in bin order; nullopt when the
/// sensor stands above the centroid.
struct SegmentView {
  std::vector<double> z;
  Vec2 c;
  double top;
  Vec2 v, l;
  std::vector<double> u;
  std::vector<Side> sides;
};

// `mask` when both of its pieces (the points it marks and the others) have at least
// `min_piece` points, else no split (all false).
std::vector<bool> keptIfBothPiecesLarge(std::vector<bool> mask, int min_piece) {
  const int n = static_cast<int>(std::count(mask.begin(), mask.end(), true));
  if (n < min_piece || static_cast<int>(mask.size()) - n < min_piece) mask.assign(mask.size(), false);
  return mask;
}

std::optional<SegmentView> segmentView(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W) {
  SegmentView out;
  out.z.reserve(pts.size());
  out.c = Vec2::Zero();
  for (const auto& s : pts) {
    out.z.push_back(s.p_W.z());
    out.c += s.p_W.head<2>();
  }
  out.c /= static_cast<double>(pts.size());
  std::vector<double> zs = out.z;
  out.top = quantile(zs, 0.98);
  out.v = out.c - sensor_xy_W;
  if (out.v.norm() < 1e-6) return std::nullopt;
  out.v.normalize();
  out.l = Vec2(-out.v.y(), out.v.x());
  out.u.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 q = pts[i].p_W.head<2>() - out.c;
    out.u[i] = q.dot(out.l);
    if (std::abs(pts[i].nz_W) > 0.5) continue;  // tops and other faces seen from above
    out.sides.push_back({out.u[i], q.dot(out.v), out.z[i], pts[i].pixel});
  }
  sortByBin(out.sides);
  return out;
}

std::vector<bool> stackAtSupportTop(const std::vector<StackPoint>& pts, const SegmentView& view_in,
                                    const OccludedBeside& occluded_beside, const StackSplitConfig& cfg) {
  std::vector<bool> upper(pts.size(), false);
  if (cfg.min_step_m <= 0 || static_cast<int>(pts.size()) < 2 * cfg.min_piece_points) return upper;
  const std::vector<double>& z = view_in.z;
  const double top = view_in.top;
  const std::vector<Side>& sides = view_in.sides;
  const double W = cfg.window_m, g = cfg.gap_m;
  // Whether the lower band's points at edge k (0 left, 1 right, 2 front) within 3 mm of its
  // outline `e` mostly have an occluder beside them.
  auto occluded = [&](double z0, double z1, int k, double e) {
    if (!occluded_beside) return false;
    int n = 0, hidden = 0;
    const int b0 = binOf(z0 + 0.5 * kBin), b1 = binOf(z1 + 0.5 * kBin);
    auto lo = std::lower_bound(sides.begin(), sides.end(), b0, [](const Side& s, int b) { return s.bin < b; });
    for (auto it = lo; it != sides.end() && it->bin < b1; ++it) {
      const Side& s = *it;
      if (s.pixel < 0) continue;
      const double x = k == 0 ? s.u - e : (k == 1 ? e - s.u : s.d - e);
      if (x > 0.003) continue;
      ++n;
      hidden += occluded_beside(s.pixel) ? 1 : 0;
    }
    return n > 0 && hidden > cfg.max_occluded_fraction * n;
  };
  double best_cut = 0.0, best_step = 0.0;
  int preview_min = 0;
  const std::vector<Side> few = preview(sides, cfg.min_band_points, preview_min);
  for (double cut = cfg.min_support_height_m; cut <= top - cfg.min_upper_height_m + 1e-9; cut += 0.005) {
    if (few.size() < sides.size()) {  // a preview far from a step skips the exact outlines
      const Outline b = outline(few, cut - W, cut - g, preview_min), a = outline(few, cut + g, cut + W, preview_min);
      if (!b.ok || !a.ok) continue;
      std::array<double, 3> m{std::abs(a.e[0] - b.e[0]), std::abs(a.e[1] - b.e[1]), std::abs(a.e[2] - b.e[2])};
      const double front = m[2];
      std::sort(m.begin(), m.end());
      if (std::max(m[1] * cfg.min_step_m / cfg.min_edge_step_m, front) < 0.5 * cfg.min_step_m) continue;
    }
    const Outline below = outline(sides, cut - W, cut - g, cfg.min_band_points);
    const Outline above = outline(sides, cut + g, cut + W, cfg.min_band_points);
    if (!below.ok || !above.ok) continue;
    // Steps of the left edge, the right edge and the front, positive where the lower band is
    // the smaller one (its edge or front retreats).
    std::array<double, 3> st{below.e[0] - above.e[0], above.e[1] - below.e[1], below.e[2] - above.e[2]};
    auto score = [&](const std::array<double, 3>& x) {
      // Two of the three step (the upper one narrower, wider or shifted), or the front does
      // by itself: where one edge alone steps, a neighbour joins at that side.
      std::array<double, 3> a{std::abs(x[0]), std::abs(x[1]), std::abs(x[2])};
      std::sort(a.begin(), a.end());
      return std::max(a[1] * cfg.min_step_m / cfg.min_edge_step_m, std::abs(x[2]));
    };
    if (score(st) <= std::max(best_step, cfg.min_step_m - 1e-12)) continue;
    // Each piece a prism: the band beyond each band has the same outline.
    const Outline below2 = outline(sides, cut - 2 * W, cut - W, cfg.min_band_points);
    const Outline above2 = outline(sides, cut + W, cut + 2 * W, cfg.min_band_points);
    const double drift = std::max(cfg.max_drift_m, cfg.max_drift_fraction * score(st));
    if (!below2.ok || maxDiff(below, below2) > drift) continue;
    if (!above2.ok || maxDiff(above, above2) > drift) continue;
    // A retreat below the cut that something in front explains is no step.
    for (int k = 0; k < 3; ++k)
      if (st[k] > 0 && occluded(cut - W, cut - g, k, below.e[k])) st[k] = 0.0;
    const double step = score(st);
    if (step <= best_step || step < cfg.min_step_m) continue;
    best_step = step;
    best_cut = cut;
  }
  if (best_step < cfg.min_step_m) return upper;
  for (std::size_t i = 0; i < pts.size(); ++i) upper[i] = z[i] > best_cut;
  return keptIfBothPiecesLarge(std::move(upper), cfg.min_piece_points);
}

std::vector<bool> shorterNeighbour(const std::vector<StackPoint>& pts, const SegmentView& view_in,
                                   const NeighbourSplitConfig& cfg) {
  std::vector<bool> shorter(pts.size(), false);
  if (cfg.min_extent_m <= 0 || static_cast<int>(pts.size()) < 2 * cfg.min_piece_points) return shorter;
  const std::vector<double>& z = view_in.z;
  const double top = view_in.top;
  const std::vector<double>& u_all = view_in.u;
  const std::vector<Side>& sides = view_in.sides;
  const double W = cfg.window_m, g = cfg.gap_m;
  const double cos_face = std::cos(cfg.face_max_tilt_deg * M_PI / 180.0);
  double best_extent = 0.0, best_cut = 0.0, best_edge_u = 0.0;
  int best_k = -1;
  int preview_min = 0;
  const std::vector<Side> few = preview(sides, cfg.min_band_points, preview_min);
  for (double cut = cfg.min_height_m; cut <= top - cfg.min_height_m + 1e-9; cut += 0.005) {
    if (few.size() < sides.size()) {  // a preview far from a reach skips the exact outlines
      const Outline b = outline(few, cut - W, cut - g, preview_min), a = outline(few, cut + g, cut + W, preview_min);
      if (!b.ok || !a.ok || std::max(a.e[0] - b.e[0], b.e[1] - a.e[1]) < 0.5 * cfg.min_extent_m) continue;
    }
    const Outline below = outline(sides, cut - W, cut - g, cfg.min_band_points);
    const Outline above = outline(sides, cut + g, cut + W, cfg.min_band_points);
    const Outline above2 = outline(sides, cut + W, cut + 2 * W, cfg.min_band_points);
    if (!below.ok || !above.ok || !above2.ok || maxDiff(above, above2) > cfg.max_drift_m) continue;
    for (int k = 0; k < 2; ++k) {
      const double extent = k == 0 ? above.e[0] - below.e[0] : below.e[1] - above.e[1];
      const double other = std::abs(k == 0 ? below.e[1] - above.e[1] : below.e[0] - above.e[0]);
      if (extent < cfg.min_extent_m || other > cfg.max_other_edge_m || extent <= best_extent) continue;
      // The shorter one's top face beyond that edge, just below the cut.
      const double edge_u = above.e[k];
      int face = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (pts[i].nz_W < cos_face || z[i] < cut - 0.015 || z[i] > cut + 0.01) continue;
        const double beyond = k == 0 ? edge_u - u_all[i] : u_all[i] - edge_u;
        face += beyond > cfg.edge_margin_m ? 1 : 0;
      }
      if (face < cfg.min_face_points) continue;
      best_extent = extent;
      best_cut = cut;
      best_edge_u = edge_u;
      best_k = k;
    }
  }
  if (best_k < 0) return shorter;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double beyond = best_k == 0 ? best_edge_u - u_all[i] : u_all[i] - best_edge_u;
    shorter[i] = beyond > cfg.edge_margin_m && z[i] <= best_cut + cfg.gap_m;
  }
  return keptIfBothPiecesLarge(std::move(shorter), cfg.min_piece_points);
}


// The values grouped by their key in [0, n) (a counting sort): `start` (n + 1 offsets) and the
// values in key order.
void groupByKey(const std::vector<int>& key, const std::vector<double>& value, int n, std::vector<int>& start,
                std::vector<double>& grouped) {
  start.assign(n + 1, 0);
  for (int k : key) ++start[k + 1];
  for (int k = 0; k < n; ++k) start[k + 1] += start[k];
  grouped.resize(value.size());
  std::vector<int> pos(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < key.size(); ++i) grouped[pos[key[i]]++] = value[i];
}

// The q-quantile of v[b, e) (reordered in place).
double rangeQuantile(std::vector<double>& v, int b, int e, double q) {
  const auto first = v.begin() + b;
  const auto k = first + static_cast<std::ptrdiff_t>(q * static_cast<double>(e - b - 1));
  std::nth_element(first, k, v.begin() + e);
  return *k;
}

// The lower convex hull (least d) of front[i0, i1), sorted by u: indices, monotone chain.
std::vector<int> lowerHull(const std::vector<Vec2>& front, int i0, int i1) {
  std::vector<int> hull;
  for (int i = i0; i < i1; ++i) {
    while (hull.size() >= 2) {
      const Vec2 a = front[hull[hull.size() - 2]], b = front[hull.back()];
      const double cross = (b - a).x() * (front[i] - a).y() - (b - a).y() * (front[i] - a).x();
      if (cross > 0) break;  // a left turn in (u, d): b stays on the lower hull
      hull.pop_back();
    }
    hull.push_back(i);
  }
  return hull;
}

// How far front[i0, i1) lies at most behind its own lower hull (0 with fewer than 3 bins).
double hullDeviation(const std::vector<Vec2>& front, int i0, int i1) {
  if (i1 - i0 < 3) return 0.0;
  const std::vector<int> hull = lowerHull(front, i0, i1);
  double dev = 0.0;
  for (std::size_t h = 0; h + 1 < hull.size(); ++h) {
    const Vec2 a = front[hull[h]], b = front[hull[h + 1]];
    for (int i = hull[h] + 1; i < hull[h + 1]; ++i) {
      const double t = (front[i].x() - a.x()) / (b.x() - a.x());
      dev = std::max(dev, front[i].y() - (a.y() + t * (b.y() - a.y())));
    }
  }
  return dev;
}


std::vector<bool> frontNotch(const std::vector<StackPoint>& pts, const SegmentView& view,
                             const FrontNotchConfig& cfg) {
  std::vector<bool> beyond(pts.size(), false);
  if (cfg.min_depth_m <= 0 || static_cast<int>(pts.size()) < 2 * cfg.min_piece_points) return beyond;
  const std::vector<double>& u_all = view.u;
  const std::vector<Side>& sides = view.sides;
  if (static_cast<int>(sides.size()) < 2 * cfg.min_piece_points) return beyond;
  std::vector<double> us;
  us.reserve(sides.size());
  for (const Side& s : sides) us.push_back(s.u);
  const double u0 = quantile(us, 0.01), u1 = quantile(us, 0.99);
  const int nb = static_cast<int>(std::floor((u1 - u0) / cfg.bin_m)) + 1;
  if (nb < 3 || nb > 400) return beyond;
  std::vector<int> key;
  std::vector<double> dv;
  key.reserve(sides.size());
  dv.reserve(sides.size());
  for (const Side& s : sides) {
    const int b = static_cast<int>(std::floor((s.u - u0) / cfg.bin_m));
    if (b < 0 || b >= nb) continue;
    key.push_back(b);
    dv.push_back(s.d);
  }
  std::vector<int> start;
  std::vector<double> bins;
  groupByKey(key, dv, nb, start, bins);
  // The front per bin, then its lower convex hull (monotone chain).
  std::vector<Vec2> front;  // (bin centre u, front d)
  for (int b = 0; b < nb; ++b)
    if (start[b + 1] - start[b] >= cfg.min_bin_points)
      front.emplace_back(u0 + (b + 0.5) * cfg.bin_m, rangeQuantile(bins, start[b], start[b + 1], cfg.front_quantile));
  if (front.size() < 3) return beyond;
  const std::vector<int> hull = lowerHull(front, 0, static_cast<int>(front.size()));
  double best = 0.0, cut_u = 0.0;
  for (std::size_t h = 0; h + 1 < hull.size(); ++h) {
    const Vec2 a = front[hull[h]], b = front[hull[h + 1]];
    for (int i = hull[h] + 1; i < hull[h + 1]; ++i) {
      const double t = (front[i].x() - a.x()) / (b.x() - a.x());
      const double depth = front[i].y() - (a.y() + t * (b.y() - a.y()));
      // Both sides of the junction must be wide enough to be an object.
      if (front[i].x() - u0 < cfg.min_piece_width_m || u1 - front[i].x() < cfg.min_piece_width_m) continue;
      if (depth > best) {
        best = depth;
        cut_u = front[i].x();
      }
    }
  }
  if (best < cfg.min_depth_m) return beyond;
  // Each piece the front of one convex object: its own front (without the bin next to the
  // junction) keeps to its own hull. The inside of a container seen over its rim recedes
  // towards its middle too, but each half of it is concave.
  int cut_i = 0;
  while (front[cut_i].x() < cut_u) ++cut_i;
  const double dev_left = hullDeviation(front, 0, cut_i - 1), dev_right = hullDeviation(front, cut_i + 2, static_cast<int>(front.size()));
  if (std::max(dev_left, dev_right) > std::max(cfg.max_piece_concavity_m, cfg.max_piece_concavity_fraction * best)) return beyond;
  for (std::size_t i = 0; i < pts.size(); ++i) beyond[i] = u_all[i] > cut_u;
  return keptIfBothPiecesLarge(std::move(beyond), cfg.min_piece_points);
}

std::vector<bool> stackAtDepthStep(const std::vector<StackPoint>& pts, const SegmentView& view_in,
                                   const DepthStepConfig& cfg) {
  std::vector<bool> upper(pts.size(), false);
  if (cfg.min_step_m <= 0 || static_cast<int>(pts.size()) < 2 * cfg.min_piece_points) return upper;
  const std::vector<double>& z = view_in.z;
  const double top = view_in.top;
  const std::vector<Side>& sides = view_in.sides;
  if (static_cast<int>(sides.size()) < 2 * cfg.min_piece_points) return upper;
  double umin = sides.front().u, umax = umin;
  for (const Side& s : sides) {
    umin = std::min(umin, s.u);
    umax = std::max(umax, s.u);
  }
  const int nc = static_cast<int>(std::floor((umax - umin) / cfg.column_m)) + 1;
  if (nc > 200) return upper;
  // Per column and 5 mm height bin: the count and the summed depth of the side points, the
  // points farther than 4 cm from their column's median depth (a mixed pixel at a silhouette)
  // left out.
  std::vector<int> key(sides.size());
  std::vector<double> dv(sides.size());
  for (std::size_t i = 0; i < sides.size(); ++i) {
    key[i] = static_cast<int>((sides[i].u - umin) / cfg.column_m);
    dv[i] = sides[i].d;
  }
  std::vector<int> start;
  std::vector<double> col_d;
  groupByKey(key, dv, nc, start, col_d);
  std::vector<double> col_med(nc, 0.0);
  for (int k = 0; k < nc; ++k)
    if (start[k + 1] > start[k]) col_med[k] = rangeQuantile(col_d, start[k], start[k + 1], 0.5);
  std::vector<int> cnt(static_cast<std::size_t>(nc) * kBins, 0);
  std::vector<double> sum(cnt.size(), 0.0);
  for (const Side& s : sides) {
    const int k = static_cast<int>((s.u - umin) / cfg.column_m);
    if (std::abs(s.d - col_med[k]) > 0.04) continue;
    const std::size_t cell = static_cast<std::size_t>(k) * kBins + binOf(s.z);
    ++cnt[cell];
    sum[cell] += s.d;
  }
  // A band [z0, z1) of column k: count and summed depth.
  auto band = [&](int k, double z0, double z1, int& n, double& sd) {
    n = 0;
    sd = 0.0;
    const int b0 = binOf(z0 + 0.5 * kBin), b1 = binOf(z1 + 0.5 * kBin);
    for (int b = std::max(0, b0); b < b1; ++b) {
      n += cnt[static_cast<std::size_t>(k) * kBins + b];
      sd += sum[static_cast<std::size_t>(k) * kBins + b];
    }
  };
  // The step from band [a0, a1) to band [b0, b1): the weighted mean over the columns seen in
  // both of (depth in a - depth in b), and the share of those columns whose own step is at
  // least `half` in magnitude; columns = 0 when too few are seen.
  struct Step {
    double mean = 0.0, share = 0.0;
    int columns = 0;
  };
  auto step = [&](double a0, double a1, double b0, double b1, double half) {
    Step st;
    double w = 0.0, acc = 0.0;
    int n_cols = 0, stepping = 0;
    for (int k = 0; k < nc; ++k) {
      int na, nb;
      double sa, sb;
      band(k, a0, a1, na, sa);
      if (na < cfg.min_cell_points) continue;
      band(k, b0, b1, nb, sb);
      if (nb < cfg.min_cell_points) continue;
      const double dk = sa / na - sb / nb, wk = std::min(na, nb);
      acc += wk * dk;
      w += wk;
      ++n_cols;
      stepping += std::abs(dk) >= half ? 1 : 0;
    }
    if (n_cols < cfg.min_columns) return st;
    st.mean = acc / w;
    st.columns = n_cols;
    st.share = static_cast<double>(stepping) / n_cols;
    return st;
  };
  const double W = cfg.window_m, g = cfg.gap_m;
  double best_cut = 0.0, best_step = 0.0;
  for (double cut = cfg.min_support_height_m; cut <= top - cfg.min_upper_height_m + 1e-9; cut += 0.005) {
    const Step s = step(cut + g, cut + W, cut - W, cut - g, 0.5 * cfg.min_step_m);
    if (s.columns == 0 || std::abs(s.mean) < cfg.min_step_m || std::abs(s.mean) <= best_step) continue;
    if (s.share < cfg.min_stepping_share) continue;
    const double drift = std::max(cfg.max_drift_m, cfg.max_drift_fraction * std::abs(s.mean));
    const Step below = step(cut - W, cut - g, cut - 2 * W, cut - W, 1.0);
    const Step above = step(cut + W, cut + 2 * W, cut + g, cut + W, 1.0);
    if (below.columns == 0 || std::abs(below.mean) > drift) continue;
    if (above.columns == 0 || std::abs(above.mean) > drift) continue;
    best_step = std::abs(s.mean);
    best_cut = cut;
  }
  if (best_step < cfg.min_step_m) return upper;
  for (std::size_t i = 0; i < pts.size(); ++i) upper[i] = z[i] > best_cut;
  return keptIfBothPiecesLarge(std::move(upper), cfg.min_piece_points);
}

}  // namespace
}  // namespace octoclear::perception::detail

namespace octoclear::perception::detail {

std::vector<bool> splitStackAtSupportTop(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                         const OccludedBeside& occluded_beside, const StackSplitConfig& cfg) {
  const std::optional<SegmentView> view = pts.empty() ? std::nullopt : segmentView(pts, sensor_xy_W);
  return view ? stackAtSupportTop(pts, *view, occluded_beside, cfg) : std::vector<bool>(pts.size(), false);
}

std::vector<bool> splitShorterNeighbour(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                        const NeighbourSplitConfig& cfg) {
  const std::optional<SegmentView> view = pts.empty() ? std::nullopt : segmentView(pts, sensor_xy_W);
  return view ? shorterNeighbour(pts, *view, cfg) : std::vector<bool>(pts.size(), false);
}

std::vector<bool> splitStackAtDepthStep(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                        const DepthStepConfig& cfg) {
  const std::optional<SegmentView> view = pts.empty() ? std::nullopt : segmentView(pts, sensor_xy_W);
  return view ? stackAtDepthStep(pts, *view, cfg) : std::vector<bool>(pts.size(), false);
}

std::vector<bool> splitAtFrontNotch(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                    const FrontNotchConfig& cfg) {
  const std::optional<SegmentView> view = pts.empty() ? std::nullopt : segmentView(pts, sensor_xy_W);
  return view ? frontNotch(pts, *view, cfg) : std::vector<bool>(pts.size(), false);
}

std::vector<bool> splitSegment(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                               const OccludedBeside& occluded_beside, const SegmentSplitConfig& cfg) {
  std::vector<bool> off(pts.size(), false);
  const std::optional<SegmentView> view = pts.empty() ? std::nullopt : segmentView(pts, sensor_xy_W);
  if (!view) return off;
  auto none = [](const std::vector<bool>& v) { return std::find(v.begin(), v.end(), true) == v.end(); };
  off = stackAtSupportTop(pts, *view, occluded_beside, cfg.stack);
  if (none(off)) off = shorterNeighbour(pts, *view, cfg.neighbour);
  if (none(off)) off = stackAtDepthStep(pts, *view, cfg.depth_step);
  if (none(off)) off = frontNotch(pts, *view, cfg.front_notch);
  return off;
}

}  // namespace octoclear::perception::detail

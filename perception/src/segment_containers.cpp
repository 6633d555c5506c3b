// Segmentation, containers: a cup seen from above and in front shows its outer wall and, over
// the rim, the far half of its inner wall, two segments (a depth jump at the rim) that overlap
// in the footprint. As two objects they would interpenetrate. A segment joins a segment it
// touches when the points of both lie on one vertical cylinder wall, it ends no higher than
// that one's rim, and it is that wall's inside: its normals (towards the sensor) point to the
// wall's axis, the other's away from it. The segments before this are kept as the parts
// (PerceptionResult::part_labels).
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

struct Wall {
  Vec2 centre;
  double radius, rms;
};

class ContainerJoin {
 public:
  explicit ContainerJoin(const SegmentationInput& in) : in_(in), cfg_(in.cfg) {}

  Vec2 xy(int k) const { return Vec2(in_.sp.PW[in_.sp.cand[k]].x(), in_.sp.PW[in_.sp.cand[k]].y()); }

  Vec2 centroid(const std::vector<int>& mem) const {
    Vec2 c = Vec2::Zero();
    for (int k : mem) c += xy(k);
    return Vec2(c / static_cast<double>(std::max<std::size_t>(1, mem.size())));
  }

  // A cheap test first: an inside seen over the rim lies behind the outer wall, as seen
  // from the sensor, and not off to its side (side-by-side neighbours do).
  bool behind(const Vec2& ca, const Vec2& co, const Eigen::AlignedBox2d& o_box) const {
    const Vec3 eye_W = in_.tp.X_WS * in_.pre.origin_S;
    Vec2 d = co - eye_W.head<2>();
    if (d.norm() < 1e-6) return false;
    d.normalize();
    const Vec2 e(-d.y(), d.x());
    const double half = 0.5 * (o_box.sizes().maxCoeff() - 2.0 * cfg_.part_touch_distance_m);
    return (ca - co).dot(d) > 0.0 && std::abs((ca - co).dot(e)) <= std::max(0.01, half);
  }

  // Fraction of a subsample of `mem` whose horizontal normal points towards `c`.
  double inwardFraction(const std::vector<int>& mem, const Vec2& c) const {
    const Eigen::Matrix3d R_WS = in_.tp.X_WS.linear();
    const std::size_t st = std::max<std::size_t>(1, mem.size() / 400);
    int in = 0, total = 0;
    for (std::size_t m = 0; m < mem.size(); m += st) {
      const Vec3 n = R_WS * in_.normals.n[mem[m]];
      const Vec2 nh(n.x(), n.y());
      const Vec2 to_c = c - xy(mem[m]);
      if (nh.norm() < 0.3 || to_c.norm() < 1e-6) continue;  // a rim or floor point
      ++total;
      in += nh.dot(to_c) > 0.0 ? 1 : 0;
    }
    return total == 0 ? 0.5 : static_cast<double>(in) / total;
  }

  std::optional<Wall> circleOf(const std::vector<Vec2>& q) const {
    Vec2 wc;
    double wr = 0;
    if (!fitCircle(q, wc, wr) || wr > cfg_.max_cylinder_radius_m) return std::nullopt;
    double sum = 0;
    for (const auto& p : q) sum += ((p - wc).norm() - wr) * ((p - wc).norm() - wr);
    return Wall{wc, wr, std::sqrt(sum / static_cast<double>(q.size()))};
  }

  // A bowl: the inside spans the footprint and slopes, so no one wall fits both; but the
  // front rim (the outer segment's top) and the far rim (the inside's top) lie on one
  // circle at the same height, and the whole inside lies within it.
  std::optional<Wall> rimOf(const std::vector<int>& am, const std::vector<int>& om, double top_a,
                            double top_o) const {
    if (cfg_.rim_max_residual_m <= 0 || std::abs(top_a - top_o) > cfg_.inside_wall_top_tolerance_m)
      return std::nullopt;
    // The rim: the points within rim_band_m of each segment's top (a thin band: up to
    // 4000 points of each looked at).
    std::vector<Vec2> rim;
    for (const auto* mem : {&am, &om}) {
      const double t = mem == &am ? top_a : top_o;
      const std::size_t rs = std::max<std::size_t>(1, mem->size() / 4000);
      for (std::size_t m = 0; m < mem->size(); m += rs) {
        const Vec3& p = in_.sp.PW[in_.sp.cand[(*mem)[m]]];
        if (p.z() >= t - cfg_.rim_band_m) rim.emplace_back(p.x(), p.y());
      }
    }
    if (rim.size() < 20) return std::nullopt;
    const auto r = circleOf(rim);
    if (!r || r->rms > cfg_.rim_max_residual_m) return std::nullopt;
    const std::size_t st = std::max<std::size_t>(1, am.size() / 400);
    int in = 0, total = 0;
    for (std::size_t m = 0; m < am.size(); m += st, ++total) in += (xy(am[m]) - r->centre).norm() <= r->radius + 0.01 ? 1 : 0;
    if (in < 0.9 * total) return std::nullopt;
    return r;
  }

  // `am` is the inside of the wall `om`: one circle fits both footprints (about 400
  // points each), `am` faces its axis and `om` faces away. The circle (centre, radius,
  // RMS distance), or nullopt.
  std::optional<Wall> insideOf(const std::vector<int>& am, const std::vector<int>& om, double top_a,
                               double top_o) const {
    std::vector<Vec2> wall;
    for (const auto* mem : {&am, &om}) {
      const std::size_t st = std::max<std::size_t>(1, mem->size() / 400);
      for (std::size_t m = 0; m < mem->size(); m += st) wall.push_back(xy((*mem)[m]));
    }
    std::optional<Wall> w = circleOf(wall);
    if (!w || w->rms > cfg_.inside_wall_max_residual_m) {
      w = rimOf(am, om, top_a, top_o);
      if (!w) return std::nullopt;
    }
    if (inwardFraction(am, w->centre) < 0.8 || inwardFraction(om, w->centre) > 0.2) return std::nullopt;
    return w;
  }

  // Footprint bounding boxes (W, xy), grown by part_touch_distance_m: only segments whose
  // boxes overlap can be one wall (a wide one touches the other only at its two ends).
  Eigen::AlignedBox2d box(const std::vector<int>& mem) const {
    Eigen::AlignedBox2d b;
    for (int k : mem) b.extend(xy(k));
    b.min() -= Vec2::Constant(cfg_.part_touch_distance_m);
    b.max() += Vec2::Constant(cfg_.part_touch_distance_m);
    return b;
  }

  void run(Segments& s);

 private:
  void joinInsides(const Segments& s, const std::vector<std::pair<int, int>>& order);
  void joinContents(const Segments& s);

  const SegmentationInput& in_;
  const PerceptionConfig& cfg_;
  std::map<int, double> top_;  // 98th percentile height above the table
  std::unique_ptr<UnionFind> wuf_;
  std::map<int, std::vector<int>> wmembers_;  // members per current root, of the sizeable ones
  std::map<int, Eigen::AlignedBox2d> wbox_;
  std::map<int, Vec2> wcentre_;
  std::map<int, Wall> containers_;  // root -> its wall, for the segments that joined one
  bool joined_any_ = false;
};

void ContainerJoin::joinInsides(const Segments& s, const std::vector<std::pair<int, int>>& order) {
  for (const auto& [n, root] : order) {
    const int self = wuf_->find(root);
    const auto& members = s.segs.at(root);
    const Eigen::AlignedBox2d self_box = box(members);
    int best_seg = -1;
    Wall best{Vec2::Zero(), 0.0, 0.0};
    for (const auto& [other, om] : wmembers_) {
      if (other == self || !wbox_[other].intersects(self_box)) continue;
      if (top_[root] > top_[other] + cfg_.inside_wall_top_tolerance_m) continue;
      if (!behind(wcentre_[root], wcentre_[other], wbox_[other])) continue;
      const auto wall = insideOf(members, om, top_[root], top_[other]);
      if (!wall || (best_seg >= 0 && wall->rms >= best.rms)) continue;
      best = *wall;
      best_seg = other;
    }
    if (best_seg < 0) continue;
    joined_any_ = true;
    wuf_->unite(self, best_seg);
    const int r = wuf_->find(self);
    std::vector<int> merged = wmembers_[self];
    merged.insert(merged.end(), wmembers_[best_seg].begin(), wmembers_[best_seg].end());
    const double rim = top_[best_seg];  // the outer wall's
    for (int gone : {self, best_seg}) {
      wmembers_.erase(gone);
      wbox_.erase(gone);
    }
    wbox_[r] = box(merged);
    wcentre_[r] = wcentre_[best_seg];  // the outer wall's: what lies behind it is judged from it
    wmembers_[r] = std::move(merged);
    top_[r] = rim;
    containers_.erase(self);
    containers_.erase(best_seg);
    containers_[r] = best;
  }
}

// What lies within a container's wall and below its rim (a sliver of the rim, the
// contents) belongs to it: points at most 1 cm outside the wall's circle, the top at
// most inside_wall_top_tolerance_m above the rim.
void ContainerJoin::joinContents(const Segments& s) {
  for (const auto& [root, members] : s.segs) {
    const int self = wuf_->find(root);
    if (containers_.count(self)) continue;
    for (const auto& [c, wall_ref] : containers_) {
      const Wall wall = wall_ref;
      if (!wbox_[c].intersects(box(members)) || top_[root] > top_[c] + cfg_.inside_wall_top_tolerance_m) continue;
      int inside = 0;
      for (int k : members) inside += (xy(k) - wall.centre).norm() <= wall.radius + 0.01 ? 1 : 0;
      if (inside < 0.9 * static_cast<double>(members.size())) continue;
      wuf_->unite(self, c);
      const int r = wuf_->find(self);
      if (r != c) {
        const Eigen::AlignedBox2d b = wbox_[c];
        const double rim = top_[c];
        containers_.erase(c);
        containers_[r] = wall;
        wbox_[r] = b;
        top_[r] = rim;
      }
      joined_any_ = true;
      break;
    }
  }
}

void ContainerJoin::run(Segments& s) {
  for (const auto& [root, members] : s.segs) {
    std::vector<double> z;
    z.reserve(members.size());
    for (int k : members) z.push_back(in_.sp.PW[in_.sp.cand[k]].z());
    top_[root] = percentile(z, 0.98);
  }
  std::vector<std::pair<int, int>> order;  // (size, root), smallest first
  for (const auto& [root, members] : s.segs)
    if (static_cast<int>(members.size()) >= cfg_.min_object_points) order.emplace_back(static_cast<int>(members.size()), root);
  std::sort(order.begin(), order.end());
  const std::size_t nc = in_.sp.cand.size();
  wuf_ = std::make_unique<UnionFind>(nc);
  for (const auto& [n, root] : order) {
    wmembers_[root] = s.segs[root];
    wbox_[root] = box(s.segs[root]);
    wcentre_[root] = centroid(s.segs[root]);
  }
  joinInsides(s, order);
  joinContents(s);
  if (!joined_any_) return;
  s.part_segs = s.segs;
  std::map<int, std::vector<int>> joined;
  for (std::size_t k = 0; k < nc; ++k) {
    s.seg_of[k] = wuf_->find(s.seg_of[k]);
    joined[s.seg_of[k]].push_back(static_cast<int>(k));
  }
  s.segs.swap(joined);
}

}  // namespace

void joinContainerInsides(const SegmentationInput& in, Segments& s) { ContainerJoin(in).run(s); }

}  // namespace octoclear::perception::detail

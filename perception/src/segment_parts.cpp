// Segmentation, parts: a segment too small (largest extent) or too thin (second extent) to be
// a graspable object by itself, touching a segment at least twice its size, inside or just
// beside that segment's footprint (a cap on a bottle, a handle, a sliver at a body's
// silhouette) joins it. Smallest first; each judged against the segments as they are.
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

struct SegStats {
  int n = 0;
  double extent1 = 0, extent2 = 0;  // largest, second-largest extent (3D), m
  Vec2 centre = Vec2::Zero();       // footprint (W, xy): centre and radius
  double radius = 0;
  double z_low = 0, z_high = 0;     // 5th and 98th percentile height above the table
  bool part_like = false;
};

SegStats statsOf(const SegmentationInput& in, const std::vector<int>& members) {
  const auto& PW = in.sp.PW;
  const auto& cand = in.sp.cand;
  const auto& cfg = in.cfg;
  SegStats st;
  st.n = static_cast<int>(members.size());
  Vec3 c = Vec3::Zero();
  for (int k : members) c += PW[cand[k]];
  c /= std::max(1, st.n);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int k : members) C += (PW[cand[k]] - c) * (PW[cand[k]] - c).transpose();
  C /= std::max(1, st.n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  // 4 sigma: the full width of a uniform spread (2 sqrt(3) sigma) plus noise.
  st.extent1 = 4.0 * std::sqrt(std::max(0.0, es.eigenvalues()(2)));
  st.extent2 = 4.0 * std::sqrt(std::max(0.0, es.eigenvalues()(1)));
  st.centre = Vec2(c.x(), c.y());
  std::vector<double> d;
  d.reserve(members.size());
  for (int k : members) d.push_back((Vec2(PW[cand[k]].x(), PW[cand[k]].y()) - st.centre).norm());
  const std::size_t q = std::min(d.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(d.size())));
  std::nth_element(d.begin(), d.begin() + static_cast<long>(q), d.end());
  st.radius = d.empty() ? 0.0 : d[q];
  std::vector<double> z;
  z.reserve(members.size());
  for (int k : members) z.push_back(PW[cand[k]].z());
  st.z_low = percentile(z, 0.05);
  st.z_high = percentile(z, 0.98);
  // Too thin to grasp (a sliver, a thin handle), or small and off the table (a cap); a
  // small thing standing on the table is an object.
  st.part_like = st.extent2 < cfg.part_max_width_m ||
                 (st.extent1 < cfg.part_max_extent_m && st.z_low >= cfg.attach_min_lift_m);
  return st;
}

// The state of the part joins: the union of segments, their sizes, stats and members.
struct PartJoins {
  UnionFind puf;
  std::map<int, SegStats> stats;
  std::map<int, int> psize;
  std::map<int, std::vector<int>> pmembers;  // members per current root
  explicit PartJoins(std::size_t nc) : puf(nc) {}
};

// Whether segment `self` is lifted because something hides or carries its bottom rather
// than hanging from `by` (roots): for at least half of its points within 1 cm of its
// 5th-percentile height, the pixel where the point 3 cm lower (never below
// object_min_height_m) would be seen shows another segment: `by` at least 2 cm nearer
// the sensor (`self` stands behind `by`, which hides its lower part), or a third one
// (`self` rests on it or stands behind it). Below a handle the sensor sees the table or
// its body. Needs the camera's pixels (an organized cloud in an optical frame); false
// otherwise.
bool hiddenBelowBy(const SegmentationInput& in, const Segments& s, PartJoins& pj, const std::vector<int>& members,
                   int self, int by) {
  const auto& PW = in.sp.PW;
  const auto& cand = in.sp.cand;
  const auto& cam = in.intr;
  if (!cam.camera_frame || members.empty()) return false;
  std::vector<double> z;
  z.reserve(members.size());
  for (int k : members) z.push_back(PW[cand[k]].z());
  const double z_low = percentile(z, 0.05);
  const int w = in.pre.width, h = in.pre.height;
  int low = 0, hidden = 0;
  const std::size_t stride = std::max<std::size_t>(1, members.size() / 400);
  for (std::size_t m = 0; m < members.size(); m += stride) {
    const Vec3& p_W = PW[cand[members[m]]];
    if (p_W.z() > z_low + 0.01) continue;
    ++low;
    const Vec3 q_S = in.tp.X_SW * Vec3(p_W.x(), p_W.y(), std::max(in.cfg.object_min_height_m, p_W.z() - 0.03));
    if (!(q_S.z() > 1e-3)) continue;
    const int u = static_cast<int>(std::lround(cam.fx_signed * q_S.x() / q_S.z() + cam.camera.cx));
    const int v = static_cast<int>(std::lround(cam.fy_signed * q_S.y() / q_S.z() + cam.camera.cy));
    if (u < 0 || v < 0 || u >= w || v >= h) continue;
    const int j = in.sp.cand_of[v * w + u];
    if (j < 0) continue;
    const int seen = pj.puf.find(s.seg_of[j]);
    if (seen == self) continue;
    if (seen != by || (in.pre.P[cand[j]] - in.pre.origin_S).norm() < (q_S - in.pre.origin_S).norm() - 0.02) ++hidden;
  }
  return low > 0 && 2 * hidden >= low;
}

// A lifted segment that is neither small nor thin is a part of `other` only when it hangs at
// the other's side (its bottom well below the other's top: a box stacked on another rests on
// its top and stays apart), lifted beyond the noise, not because hidden, and mostly outside
// the circle fitted to the other's footprint.
bool hangsBeside(const SegmentationInput& in, const Segments& s, PartJoins& pj, const std::vector<int>& members,
                 std::size_t stride, int self, int other) {
  const auto& PW = in.sp.PW;
  const auto& cand = in.sp.cand;
  const auto& cfg = in.cfg;
  const SegStats& o = pj.stats[other];
  const SegStats& a = pj.stats[self];
  if (a.z_low > o.z_high - 0.03) return false;
  // Lifted beyond the noise: the lowest points of an object standing on the table
  // come out up to about 2 sigma higher than attach_min_lift_m at long range.
  if (cfg.handle_lift_evidence) {
    std::vector<double> range;
    for (std::size_t m = 0; m < members.size(); m += stride) range.push_back((in.pre.P[cand[members[m]]] - in.pre.origin_S).norm());
    if (a.z_low < cfg.attach_min_lift_m + 2.0 * kinectSigma(percentile(range, 0.5))) return false;
  }
  // Lifted because hidden: an object standing behind the other, whose lower part the
  // other hides, is no handle of it.
  if (cfg.handle_lift_evidence && hiddenBelowBy(in, s, pj, members, self, other)) return false;
  // Beside, not inside: most of its points outside the circle fitted to the other's
  // footprint (a handle sticks out of the body; a cup's inside lies within its wall).
  std::vector<Vec2> body;
  const auto& om = pj.pmembers[other];
  const std::size_t ostride = std::max<std::size_t>(1, om.size() / 2000);
  for (std::size_t m = 0; m < om.size(); m += ostride) body.emplace_back(PW[cand[om[m]]].x(), PW[cand[om[m]]].y());
  Vec2 bc;
  double br = 0;
  if (!fitCircle(body, bc, br)) return false;
  std::vector<double> dist;
  for (std::size_t m = 0; m < members.size(); m += stride)
    dist.push_back((Vec2(PW[cand[members[m]]].x(), PW[cand[members[m]]].y()) - bc).norm());
  return percentile(dist, 0.5) > br + 0.005;
}

// The segment part `root` (size n) joins, -1 when none.
int partHost(const SegmentationInput& in, const CandidateNeighbours& nb, const Segments& s, PartJoins& pj, int n,
             int root) {
  const auto& cfg = in.cfg;
  const auto& members = s.segs.at(root);
  const int self = pj.puf.find(root);
  std::map<int, int> votes;
  std::vector<int> nn, seen;
  const std::size_t stride = std::max<std::size_t>(1, members.size() / 150);
  for (std::size_t m = 0; m < members.size(); m += stride) {
    nb.find(members[m], nn, cfg.part_touch_distance_m);
    // Each other segment within reach votes once per point.
    seen.clear();
    int last_seg = -1, other = -1;
    for (int j : nn) {
      if (s.seg_of[j] != last_seg) {
        last_seg = s.seg_of[j];
        other = pj.puf.find(last_seg);
      }
      if (other == self || std::find(seen.begin(), seen.end(), other) != seen.end()) continue;
      seen.push_back(other);
      ++votes[other];
    }
  }
  int best_seg = -1, best_votes = 0;
  for (const auto& [other, v] : votes) {
    if (pj.psize[other] < std::max(2 * n, cfg.min_object_points) || v <= best_votes) continue;
    const SegStats& o = pj.stats[other];
    if (o.part_like) continue;  // a part joins an object, not another part
    if (!pj.stats[self].part_like && !hangsBeside(in, s, pj, members, stride, self, other)) continue;
    // Inside or beside the other's footprint: most of its points within the other's
    // footprint radius plus the margin.
    int inside = 0, total = 0;
    for (std::size_t m = 0; m < members.size(); m += stride) {
      const Vec3& p = in.sp.PW[in.sp.cand[members[m]]];
      inside += (Vec2(p.x(), p.y()) - o.centre).norm() <= o.radius + cfg.part_footprint_margin_m ? 1 : 0;
      ++total;
    }
    if (inside < 0.8 * total) continue;
    best_votes = v;
    best_seg = other;
  }
  return best_seg;
}

}  // namespace

void joinParts(const SegmentationInput& in, const CandidateNeighbours& nb, Segments& s) {
  const auto& cfg = in.cfg;
  const std::size_t nc = in.sp.cand.size();
  PartJoins pj(nc);
  for (const auto& [root, members] : s.segs) pj.stats[root] = statsOf(in, members);
  std::vector<std::pair<int, int>> parts;  // (size, root), smallest first
  for (const auto& [root, st] : pj.stats) {
    if (st.n > cfg.part_max_points) continue;
    // Parts: too small or too thin to grasp, or hanging off the ground (a handle; judged
    // against the neighbour below).
    if (st.part_like || st.z_low >= cfg.attach_min_lift_m) parts.emplace_back(st.n, root);
  }
  std::sort(parts.begin(), parts.end());
  for (const auto& [root, st] : pj.stats) pj.psize[root] = st.n;
  pj.pmembers = s.segs;
  for (const auto& [n, root] : parts) {
    const int self = pj.puf.find(root);
    const int best_seg = partHost(in, nb, s, pj, n, root);
    if (best_seg < 0) continue;
    const int total = pj.psize[self] + pj.psize[best_seg];
    pj.puf.unite(self, best_seg);
    // Keep the larger segment's root (its stats describe the merged footprint well enough).
    const int r = pj.puf.find(self);
    pj.psize[r] = total;
    if (r != best_seg) pj.stats[r] = pj.stats[best_seg];
    const int gone = r == self ? best_seg : self;
    auto& keep = pj.pmembers[r];
    keep.insert(keep.end(), pj.pmembers[gone].begin(), pj.pmembers[gone].end());
    pj.pmembers.erase(gone);
  }
  std::map<int, std::vector<int>> joined;
  for (std::size_t k = 0; k < nc; ++k) {
    s.seg_of[k] = pj.puf.find(s.seg_of[k]);
    joined[s.seg_of[k]].push_back(static_cast<int>(k));
  }
  s.segs.swap(joined);
}

}  // namespace octoclear::perception::detail

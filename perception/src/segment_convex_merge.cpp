// Segmentation, convex merge: patches join across convex junctions. Convexity is judged
// locally, from the points of each side within a few graph steps of the junction (as LCCP
// judges neighbouring supervoxels).
#include <algorithm>
#include <cmath>
#include <map>

#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

// Centroid and mean normal of the points of `patch` within junction_depth graph steps of
// `seed`; returns their count.
class LocalStats {
 public:
  LocalStats(const SegmentationInput& in, const PointGraph& g, const std::vector<int>& patch_of)
      : in_(in), g_(g), patch_of_(patch_of), visit_mark_(in.sp.cand.size(), -1) {}
  int operator()(int seed, int patch, Vec3& c, Vec3& n) {
    ++visit_id_;
    std::vector<int>& cur = cur_;
    std::vector<int>& next = next_;
    cur.assign(1, seed);
    visit_mark_[seed] = visit_id_;
    c = Vec3::Zero();
    n = Vec3::Zero();
    int count = 0;
    for (int depth = 0; depth <= in_.cfg.junction_depth && !cur.empty(); ++depth) {
      next.clear();
      for (int k : cur) {
        c += in_.pre.P[in_.sp.cand[k]];
        n += in_.normals.n[k];
        ++count;
        for (int e = g_.adj_start[k]; e < g_.adj_start[k + 1]; ++e) {
          const int j = g_.adj[e];
          if (visit_mark_[j] == visit_id_ || patch_of_[j] != patch) continue;
          visit_mark_[j] = visit_id_;
          next.push_back(j);
        }
      }
      cur.swap(next);
    }
    c /= std::max(1, count);
    n.normalize();
    return count;
  }

 private:
  const SegmentationInput& in_;
  const PointGraph& g_;
  const std::vector<int>& patch_of_;
  std::vector<int> visit_mark_;
  std::vector<int> cur_, next_;  // the breadth-first fronts, kept to reuse their memory
  int visit_id_ = 0;
};

// Whether the junction between patches pa and pb (its graph edges `list`) is convex.
bool convexJunction(const SegmentationInput& in, const PointGraph& g, const std::vector<int>& patch_of,
                    LocalStats& local, int pa, int pb, const std::vector<int>& list) {
  const auto& cfg = in.cfg;
  const double cos_tol = std::cos(cfg.convex_tolerance_deg * M_PI / 180.0);
  int convex = 0, concave = 0;
  const std::size_t stride = std::max<std::size_t>(1, list.size() / 24);
  for (std::size_t s2 = 0; s2 < list.size(); s2 += stride) {
    int a = g.edges[list[s2]].first, b = g.edges[list[s2]].second;
    if (patch_of[a] != pa) std::swap(a, b);
    Vec3 ca, na, cb, nb;
    if (local(a, pa, ca, na) < 4 || local(b, pb, cb, nb) < 4) continue;
    const Vec3 d = (ca - cb).normalized();
    const double bend = (na - nb).dot(d);  // > 0 convex, < 0 concave
    if (na.dot(nb) > cos_tol) {
      // Nearly parallel: a smooth continuation, unless it bends the concave way (a can
      // touching a box's face meets it at a shallow valley).
      if (cfg.strict_convexity && bend < 0.0) ++concave; else ++convex;
      continue;
    }
    // Convex: each side's centre lies behind the other side's tangent plane, to within the
    // sensor's noise at that range. An occluding edge in front of the surface behind it, or
    // a face stepping out over another, passes the summed test with one side in front.
    const double in_front_m = std::max((ca - cb).dot(nb), (cb - ca).dot(na));
    const bool behind = !cfg.strict_convexity || in_front_m <= kinectSigma((ca - in.pre.origin_S).norm());
    if (bend > 0.0 && behind) ++convex; else ++concave;
  }
  return convex > 0 && convex >= 2 * concave;
}

}  // namespace

Segments mergeConvexPatches(const SegmentationInput& in, const PointGraph& g, const std::vector<int>& patch_of,
                            int patch_count) {
  const std::size_t nc = in.sp.cand.size();
  std::map<std::pair<int, int>, std::vector<int>> junction_edges;  // -> edge indices
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    int pa = patch_of[g.edges[e].first], pb = patch_of[g.edges[e].second];
    if (pa == pb) continue;
    if (pa > pb) std::swap(pa, pb);
    junction_edges[{pa, pb}].push_back(static_cast<int>(e));
  }
  LocalStats local(in, g, patch_of);
  UnionFind suf(patch_count);
  for (const auto& [key, list] : junction_edges) {
    if (static_cast<int>(list.size()) < in.cfg.min_junction_edges) continue;
    if (convexJunction(in, g, patch_of, local, key.first, key.second, list)) suf.unite(key.first, key.second);
  }
  Segments s;
  s.seg_of.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    s.seg_of[k] = suf.find(patch_of[k]);
    s.segs[s.seg_of[k]].push_back(static_cast<int>(k));
  }
  return s;
}

}  // namespace octoclear::perception::detail

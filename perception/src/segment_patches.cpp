// Segmentation, patches: neighbours with similar normals, both away from creases (low
// curvature), form smooth patches; the large patches then grow into the small ones and the
// crease points.
#include <cmath>

#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

// Small patches and crease points: grow the large patches into them (breadth first, so each
// joins the nearest large patch through the graph).
void growLargePatches(const PointGraph& g, int patch_count, int min_patch_points, std::vector<int>& patch_of) {
  const std::size_t nc = patch_of.size();
  std::vector<int> psize(patch_count, 0);
  for (std::size_t k = 0; k < nc; ++k) ++psize[patch_of[k]];
  std::vector<int> owner(nc, -1);
  std::vector<int> frontier;
  for (std::size_t k = 0; k < nc; ++k) {
    if (psize[patch_of[k]] >= min_patch_points) {
      owner[k] = patch_of[k];
      frontier.push_back(static_cast<int>(k));
    }
  }
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int k : frontier) {
      for (int e = g.adj_start[k]; e < g.adj_start[k + 1]; ++e) {
        const int j = g.adj[e];
        if (owner[j] >= 0) continue;
        owner[j] = owner[k];
        next.push_back(j);
      }
    }
    frontier.swap(next);
  }
  for (std::size_t k = 0; k < nc; ++k)
    if (owner[k] >= 0) patch_of[k] = owner[k];
}

}  // namespace

std::vector<int> smoothPatches(const SegmentationInput& in, const PointGraph& g, int& patch_count) {
  const auto& cfg = in.cfg;
  const auto& cloud = in.cloud;
  const auto& cand = in.sp.cand;
  const auto& normals = in.normals.n;
  const auto& curvature = in.normals.curvature;
  const std::size_t nc = cand.size();
  const double cos_smooth = std::cos(cfg.smooth_angle_deg * M_PI / 180.0);
  auto colorDist = [&](int a, int b) {
    const world_model::CloudPoint& p = cloud.points[cand[a]];
    const world_model::CloudPoint& q = cloud.points[cand[b]];
    const double dr = p.r - q.r, dg = p.g - q.g, db = p.b - q.b;
    return std::sqrt(dr * dr + dg * dg + db * db);
  };
  const float max_curv = static_cast<float>(cfg.max_curvature);
  UnionFind uf(nc);
  for (const auto& [a, b] : g.edges) {
    if (curvature[a] > max_curv || curvature[b] > max_curv) continue;
    if (normals[a].dot(normals[b]) < cos_smooth) continue;
    if (cfg.color_max_distance > 0 && cloud.has_color && colorDist(a, b) > cfg.color_max_distance) continue;
    uf.unite(a, b);
  }
  // Patch ids in the order of their first point.
  std::vector<int> patch_of(nc);
  std::vector<int> root_to_patch(nc, -1);
  patch_count = 0;
  for (std::size_t k = 0; k < nc; ++k) {
    const int r = uf.find(static_cast<int>(k));
    if (root_to_patch[r] < 0) root_to_patch[r] = patch_count++;
    patch_of[k] = root_to_patch[r];
  }
  growLargePatches(g, patch_count, cfg.min_patch_points, patch_of);
  return patch_of;
}

}  // namespace octoclear::perception::detail

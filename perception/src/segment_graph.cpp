// Segmentation, graph: candidates connect to their distance neighbours (4-neighbour pixel grid
// when organized, k nearest neighbours otherwise); the adjacency as CSR.
#include "pipeline.h"

namespace octoclear::perception::detail {

PointGraph buildGraph(const SegmentationInput& in) {
  const auto& P = in.pre.P;
  const auto& cand = in.sp.cand;
  const auto& cand_of = in.sp.cand_of;
  const auto& cfg = in.cfg;
  const std::size_t nc = cand.size();
  auto connected = [&](int a, int b) {  // candidate positions
    const Vec3& p = P[cand[a]];
    const Vec3& q = P[cand[b]];
    const double thr = cfg.neighbour_distance_m + cfg.neighbour_distance_per_m2 * p.squaredNorm();
    return (p - q).squaredNorm() < thr * thr;
  };
  PointGraph g;
  auto& edges = g.edges;
  if (in.pre.organized) {
    const int w = in.pre.width;
    const int npts = static_cast<int>(P.size());
    for (std::size_t k = 0; k < nc; ++k) {
      const int i = cand[k];
      const int u = i % w;
      const int right = (u + 1 < w) ? cand_of[i + 1] : -1;
      const int down = (i + w < npts) ? cand_of[i + w] : -1;
      if (right >= 0 && connected(static_cast<int>(k), right)) edges.emplace_back(static_cast<int>(k), right);
      if (down >= 0 && connected(static_cast<int>(k), down)) edges.emplace_back(static_cast<int>(k), down);
    }
  } else {
    for (std::size_t k = 0; k < nc; ++k)
      for (int j : in.normals.knn[k])
        if (j > static_cast<int>(k) && connected(static_cast<int>(k), j)) edges.emplace_back(static_cast<int>(k), j);
  }
  g.adj_start.assign(nc + 1, 0);
  for (const auto& [a, b] : edges) {
    ++g.adj_start[a + 1];
    ++g.adj_start[b + 1];
  }
  for (std::size_t k = 0; k < nc; ++k) g.adj_start[k + 1] += g.adj_start[k];
  g.adj.resize(g.adj_start[nc]);
  std::vector<int> fill(g.adj_start.begin(), g.adj_start.end() - 1);
  for (const auto& [a, b] : edges) {
    g.adj[fill[a]++] = b;
    g.adj[fill[b]++] = a;
  }
  return g;
}

}  // namespace octoclear::perception::detail

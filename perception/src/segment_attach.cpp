// Segmentation, attach: small segments (a cap, a handle, a fragment of a noisy surface) join
// the larger segment they touch (points within attach_distance_m) most: caps sit concavely on
// bottles, so the convexity merge alone keeps them apart.
#include <algorithm>
#include <cmath>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pipeline.h"

namespace octoclear::perception::detail {

struct CandidateNeighbours::Tree {
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

CandidateNeighbours::CandidateNeighbours(const SegmentationInput& in) : in_(in) {
  if (in.pre.organized) return;
  tree_ = new Tree;
  const std::size_t nc = in.sp.cand.size();
  tree_->pc->resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const Vec3& p = in.pre.P[in.sp.cand[k]];
    (*tree_->pc)[k] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  tree_->tree.setInputCloud(tree_->pc);
}

CandidateNeighbours::~CandidateNeighbours() { delete tree_; }

void CandidateNeighbours::find(int k, std::vector<int>& out, double dist_m) const {
  out.clear();
  if (tree_) {
    std::vector<float> d2;
    tree_->tree.radiusSearch((*tree_->pc)[k], static_cast<float>(dist_m), out, d2);
    return;
  }
  const auto& P = in_.pre.P;
  const auto& cand = in_.sp.cand;
  const double fx_guess = in_.intr.camera_frame ? in_.intr.camera.fx : 525.0;
  const int w = in_.pre.width, h = in_.pre.height;
  const int i = cand[k];
  const Vec3& p = P[i];
  const double depth = std::max(0.3, (p - in_.pre.origin_S).norm());
  const int r = std::clamp(static_cast<int>(std::ceil(dist_m * fx_guess / depth)), 1, 30);
  const int u = i % w, v = i / w;
  const double d2max = dist_m * dist_m;
  for (int vv = std::max(0, v - r); vv <= std::min(h - 1, v + r); ++vv)
    for (int uu = std::max(0, u - r); uu <= std::min(w - 1, u + r); ++uu) {
      const int pixel = vv * w + uu;  // cand[cand_of[pixel]] == pixel
      const int j = in_.sp.cand_of[pixel];
      if (j >= 0 && (P[pixel] - p).squaredNorm() <= d2max) out.push_back(j);
    }
}

namespace {

// The small segments, and the larger ones that float above the table (a handle, a cap: they
// cannot stand by themselves), as (size, root), smallest first.
std::vector<std::pair<int, int>> attachOrder(const SegmentationInput& in, const Segments& s,
                                             const std::map<int, int>& size_of) {
  const auto& cfg = in.cfg;
  std::vector<std::pair<int, int>> order;
  for (const auto& [root, n] : size_of) {
    double low = 1e9;
    for (int k : s.segs.at(root)) low = std::min(low, in.sp.PW[in.sp.cand[k]].z());
    const bool floating = low >= cfg.attach_min_lift_m && n <= cfg.attach_lifted_max_points;
    if (n > cfg.attach_max_points && !floating) continue;
    order.emplace_back(n, root);
  }
  std::sort(order.begin(), order.end());
  return order;
}

}  // namespace

void attachSmallSegments(const SegmentationInput& in, const CandidateNeighbours& nb, Segments& s) {
  const auto& cfg = in.cfg;
  const std::size_t nc = in.sp.cand.size();
  std::map<int, int> size_of;
  for (const auto& [root, members] : s.segs) size_of[root] = static_cast<int>(members.size());
  const std::vector<std::pair<int, int>> order = attachOrder(in, s, size_of);
  std::vector<int> nn, seen;
  UnionFind att(nc);
  std::map<int, int> merged_size = size_of;
  for (const auto& [n, root] : order) {
    std::map<int, int> votes;
    const auto& members = s.segs[root];
    const int self = att.find(root);
    const std::size_t stride = std::max<std::size_t>(1, members.size() / 200);
    for (std::size_t m = 0; m < members.size(); m += stride) {
      nb.find(members[m], nn, cfg.attach_distance_m);
      // Each other segment within reach votes once per point; neighbours come in runs of one
      // segment, so the last one's root is kept.
      seen.clear();
      int last_seg = -1, other = -1;
      for (int j : nn) {
        if (s.seg_of[j] != last_seg) {
          last_seg = s.seg_of[j];
          other = att.find(last_seg);
        }
        if (other == self || std::find(seen.begin(), seen.end(), other) != seen.end()) continue;
        seen.push_back(other);
        ++votes[other];
      }
    }
    int best_seg = -1, best_votes = 0;
    for (const auto& [other, v] : votes) {
      if (merged_size[other] > n && v > best_votes) {
        best_votes = v;
        best_seg = other;
      }
    }
    if (best_seg >= 0) {
      const int r1 = att.find(root), r2 = att.find(best_seg);
      const int total = merged_size[r1] + merged_size[r2];
      att.unite(r1, r2);
      merged_size[att.find(r1)] = total;
    }
  }
  std::map<int, std::vector<int>> joined;
  for (std::size_t k = 0; k < nc; ++k) {
    s.seg_of[k] = att.find(s.seg_of[k]);
    joined[s.seg_of[k]].push_back(static_cast<int>(k));
  }
  s.segs.swap(joined);
}

}  // namespace octoclear::perception::detail

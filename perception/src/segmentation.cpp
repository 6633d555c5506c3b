// Segmentation: the graph, smooth patches, convex merges, stack and neighbour splits, then the
// joins of small segments, parts and container insides; the objects ordered by their first
// point.
#include <algorithm>

#include "pipeline.h"
#include "stack_split.h"

namespace octoclear::perception::detail {
namespace {

// A nearer surface (by 2 cm) of another segment than `split_root` within 4 pixels to either
// side or below `pixel`: an occluder. Organized clouds only.
bool occludedBeside(const SegmentationInput& in, const Segments& s, int split_root, int pixel) {
  const auto& P = in.pre.P;
  const int w = in.pre.width, h = in.pre.height;
  const int u = pixel % w, v = pixel / w;
  const double range = (P[pixel] - in.pre.origin_S).norm();
  for (int vv = v; vv <= std::min(h - 1, v + 4); ++vv)
    for (int uu = std::max(0, u - 4); uu <= std::min(w - 1, u + 4); ++uu) {
      const int j = vv * w + uu;
      if (in.sp.cand_of[j] < 0 || s.seg_of[in.sp.cand_of[j]] == split_root) continue;
      if ((P[j] - in.pre.origin_S).norm() < range - 0.02) return true;
    }
  return false;
}

// The positions of `members` split off by the stack split, else by the neighbour split, else
// at a step in depth of the sides, else at a notch of the front.
std::vector<bool> splitOff(const SegmentationInput& in, const Segments& s, int root, const std::vector<int>& members,
                           const detail::SegmentSplitConfig& cfg) {
  const Eigen::Matrix3d R_WS = in.tp.X_WS.linear();
  const Vec2 sensor_xy_W = (in.tp.X_WS * in.pre.origin_S).head<2>();
  std::vector<detail::StackPoint> sp(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const int k = members[m];
    sp[m].p_W = in.sp.PW[in.sp.cand[k]];
    sp[m].nz_W = R_WS.row(2).dot(in.normals.n[k]);
    sp[m].pixel = in.pre.organized ? in.sp.cand[k] : -1;
  }
  detail::OccludedBeside occluded;
  if (in.pre.organized) occluded = [&](int pixel) { return occludedBeside(in, s, root, pixel); };
  return detail::splitSegment(sp, sensor_xy_W, occluded, cfg);
}

// Keeps the segments of at least min_object_points, ordered by their first point index.
std::vector<std::vector<int>> sizeable(const SegmentationInput& in, std::map<int, std::vector<int>>& segs) {
  std::vector<std::vector<int>> out;
  for (auto& [root, members] : segs)
    if (static_cast<int>(members.size()) >= in.cfg.min_object_points) out.push_back(std::move(members));
  const auto& cand = in.sp.cand;
  std::sort(out.begin(), out.end(), [&](const auto& a, const auto& b) { return cand[a.front()] < cand[b.front()]; });
  return out;
}

}  // namespace

// Stacks seen as one segment: the sides of an object resting on another continue the
// support's sides, so no junction parts them; the outline of the sides, which an upright
// object keeps along its height, steps at the support's top (detail::splitStackAtSupportTop).
// Touching neighbours of different heights: below the shorter one's top the outline reaches
// out at one side (detail::splitShorterNeighbour). The piece split off becomes its own
// segment, rooted at an id no segment has.
void splitStacksAndNeighbours(const SegmentationInput& in, Segments& s) {
  const auto& cfg = in.cfg;
  if (!(cfg.stack_split_min_step_m > 0 || cfg.neighbour_split_min_extent_m > 0 || cfg.stack_depth_step_m > 0 ||
        cfg.front_notch_min_depth_m > 0))
    return;
  const int nc = static_cast<int>(in.sp.cand.size());
  detail::StackSplitConfig sc;
  sc.min_step_m = cfg.stack_split_min_step_m;
  sc.min_support_height_m = cfg.stack_min_lift_m > 0 ? cfg.stack_min_lift_m : sc.min_support_height_m;
  detail::NeighbourSplitConfig nc_cfg;
  nc_cfg.min_extent_m = cfg.neighbour_split_min_extent_m;
  detail::DepthStepConfig dc;
  dc.min_step_m = cfg.stack_depth_step_m;
  dc.min_support_height_m = sc.min_support_height_m;
  detail::FrontNotchConfig fc;
  fc.min_depth_m = cfg.front_notch_min_depth_m;
  const detail::SegmentSplitConfig split_cfg{sc, nc_cfg, dc, fc};
  int next_root = 0;  // the next id below nc that roots no segment
  auto freeRoot = [&]() {
    while (next_root < nc && s.segs.count(next_root)) ++next_root;
    return next_root < nc ? next_root++ : -1;
  };
  // Two passes: the pieces of a split may hold another stack or neighbour.
  std::vector<int> work;
  for (const auto& [root, members] : s.segs) work.push_back(root);
  for (int pass = 0; pass < 2 && !work.empty(); ++pass) {
    std::vector<int> next_work;
    for (int root : work) {
      std::vector<int>& members = s.segs[root];
      if (static_cast<int>(members.size()) < 2 * sc.min_piece_points) continue;
      const std::vector<bool> off = splitOff(in, s, root, members, split_cfg);
      std::vector<int> kept, piece;
      for (std::size_t m = 0; m < members.size(); ++m) (off[m] ? piece : kept).push_back(members[m]);
      if (piece.empty()) continue;
      const int r = freeRoot();
      if (r < 0) break;
      members.swap(kept);
      for (int k : piece) s.seg_of[k] = r;
      s.segs.emplace(r, std::move(piece));
      next_work.push_back(root);
      next_work.push_back(r);
    }
    work.swap(next_work);
  }
}

Segmentation segment(const SegmentationInput& in) {
  const PointGraph g = buildGraph(in);
  int patch_count = 0;
  const std::vector<int> patch_of = smoothPatches(in, g, patch_count);
  Segments s = mergeConvexPatches(in, g, patch_of, patch_count);
  splitStacksAndNeighbours(in, s);
  // Small segments (a cap, a handle, a fragment of a noisy surface) join the larger segment
  // they touch; then parts and the insides of containers.
  if (in.cfg.attach_max_points > 0 && !s.segs.empty()) {
    const CandidateNeighbours nb(in);
    attachSmallSegments(in, nb, s);
    if (in.cfg.part_max_points > 0) joinParts(in, nb, s);
    if (in.cfg.inside_wall_max_residual_m > 0 && s.segs.size() > 1) joinContainerInsides(in, s);
  }
  Segmentation out;
  out.objects = sizeable(in, s.segs);
  out.part_labels = in.sp.labels;  // the table so far
  const std::vector<std::vector<int>> parts = s.part_segs.empty() ? out.objects : sizeable(in, s.part_segs);
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (int m : parts[k]) out.part_labels[in.sp.cand[m]] = 2 + static_cast<int>(k);
  return out;
}

}  // namespace octoclear::perception::detail

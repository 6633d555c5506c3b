#include "octoclear/perception/evaluation.h"

#include <algorithm>
#include <limits>
#include <map>

#include "octoclear/world_model/error.h"

namespace octoclear::perception {

int gtObjectKey(std::int32_t label, GtScheme scheme) {
  switch (scheme) {
    case GtScheme::Objects: return label >= 2 ? label : -1;
    case GtScheme::MosdParts: return label >= 20 ? label : -1;
    case GtScheme::MosdObjects: return label >= 20 ? label / 10 : -1;
  }
  return -1;
}

std::vector<int> minCostAssignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size();
  const std::size_t cols = rows ? cost[0].size() : 0;
  for (const auto& r : cost)
    if (r.size() != cols) throw Error("minCostAssignment: rows of different lengths");
  std::vector<int> out(rows, -1);
  if (rows == 0 || cols == 0) return out;
  // Square n x n (padding costs 0), rows and columns 1-based with a virtual column 0; the
  // shortest augmenting path with dual potentials u (rows) and v (columns).
  const std::size_t n = std::max(rows, cols);
  auto c = [&](std::size_t i, std::size_t j) { return (i <= rows && j <= cols) ? cost[i - 1][j - 1] : 0.0; };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<std::size_t> row_of(n + 1, 0), prev(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    row_of[0] = i;
    std::size_t col = 0;
    std::vector<double> slack(n + 1, inf);
    std::vector<char> done(n + 1, 0);
    while (row_of[col] != 0) {
      done[col] = 1;
      const std::size_t r = row_of[col];
      double delta = inf;
      std::size_t next = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (done[j]) continue;
        const double reduced = c(r, j) - u[r] - v[j];
        if (reduced < slack[j]) {
          slack[j] = reduced;
          prev[j] = col;
        }
        if (slack[j] < delta) {
          delta = slack[j];
          next = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (done[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          slack[j] -= delta;
        }
      }
      col = next;
    }
    while (col != 0) {  // flip the augmenting path
      const std::size_t p = prev[col];
      row_of[col] = row_of[p];
      col = p;
    }
  }
  for (std::size_t j = 1; j <= cols; ++j)
    if (row_of[j] >= 1 && row_of[j] <= rows) out[row_of[j] - 1] = static_cast<int>(j - 1);
  return out;
}

SegmentationScore scoreSegmentation(const std::vector<std::int32_t>& gt,
                                    const std::vector<std::int32_t>& pred, GtScheme scheme,
                                    int min_gt_points) {
  if (gt.size() != pred.size()) {
    throw Error("evaluation: " + std::to_string(gt.size()) + " ground-truth labels but " +
                std::to_string(pred.size()) + " predicted labels (expected one each per point)");
  }
  std::map<int, int> gt_size, seg_size;
  std::map<std::pair<int, int>, int> inter;  // (gt, seg)
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const int g = gtObjectKey(gt[i], scheme);
    const int s = pred[i] >= 2 ? pred[i] : -1;
    if (g >= 0) ++gt_size[g];
    if (s >= 0) ++seg_size[s];
    if (g >= 0 && s >= 0) ++inter[{g, s}];
  }
  SegmentationScore out;
  out.predicted_segments = static_cast<int>(seg_size.size());
  std::map<int, std::vector<std::pair<int, int>>> by_gt, by_seg;
  for (const auto& [k, n] : inter) {
    by_gt[k.first].emplace_back(k.second, n);
    by_seg[k.second].emplace_back(k.first, n);
  }
  double sum = 0;
  int found = 0;
  for (const auto& [g, n] : gt_size) {
    if (n < min_gt_points) continue;
    ObjectMatch m;
    m.gt_label = g;
    m.gt_points = n;
    for (const auto& [s, in] : by_gt[g]) {
      const double iou = static_cast<double>(in) / (n + seg_size[s] - in);
      if (iou > m.iou) {
        m.iou = iou;
        m.best_segment = s;
      }
      if (in >= 20 && 2 * in >= seg_size[s]) ++m.segments_overlapping;
    }
    m.found = m.iou >= 0.5;
    if (m.segments_overlapping >= 2) ++out.over_segmented;
    sum += m.iou;
    found += m.found ? 1 : 0;
    out.objects.push_back(m);
  }
  for (const auto& [s, list] : by_seg) {
    int big = 0;
    for (const auto& [g, in] : list)
      if (gt_size[g] >= min_gt_points && 5 * in >= gt_size[g]) ++big;
    if (big >= 2) ++out.under_segmented;
  }
  // OSD overlap figures over every ground-truth object: one-to-one matching maximising F.
  std::vector<int> gts, segs;
  for (const auto& [g, n] : gt_size) gts.push_back(g);
  for (const auto& [sg, n] : seg_size) segs.push_back(sg);
  std::map<int, std::size_t> seg_index;
  for (std::size_t j = 0; j < segs.size(); ++j) seg_index[segs[j]] = j;
  std::vector<std::vector<double>> f(gts.size(), std::vector<double>(segs.size(), 0.0));
  std::vector<std::vector<int>> shared(gts.size(), std::vector<int>(segs.size(), 0));
  for (std::size_t i = 0; i < gts.size(); ++i) {
    for (const auto& [sg, in] : by_gt[gts[i]]) {
      const std::size_t j = seg_index[sg];
      const double p = static_cast<double>(in) / seg_size[sg], r = static_cast<double>(in) / gt_size[gts[i]];
      f[i][j] = 2 * p * r / (p + r);
      shared[i][j] = in;
    }
  }
  std::vector<std::vector<double>> cost = f;
  for (auto& row : cost)
    for (double& x : row) x = 1.0 - x;
  const std::vector<int> match = minCostAssignment(cost);
  double tp = 0, all_gt = 0, all_seg = 0;
  for (const auto& [g, n] : gt_size) all_gt += n;
  for (const auto& [sg, n] : seg_size) all_seg += n;
  out.osd_objects = static_cast<int>(gts.size());
  for (std::size_t i = 0; i < gts.size(); ++i) {
    if (match[i] < 0) continue;
    tp += shared[i][match[i]];
    if (f[i][match[i]] >= 0.75) ++out.osd_objects_f75;
  }
  out.overlap_precision = all_seg > 0 ? tp / all_seg : (gts.empty() ? 1.0 : 0.0);
  out.overlap_recall = all_gt > 0 ? tp / all_gt : 1.0;
  const double pr = out.overlap_precision + out.overlap_recall;
  out.overlap_f = pr > 0 ? 2 * out.overlap_precision * out.overlap_recall / pr : 0.0;
  if (!out.objects.empty()) {
    out.mean_iou = sum / out.objects.size();
    out.found_fraction = static_cast<double>(found) / out.objects.size();
  }
  return out;
}

}  // namespace octoclear::perception

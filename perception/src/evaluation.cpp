#include "octoclear/perception/evaluation.h"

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
  if (!out.objects.empty()) {
    out.mean_iou = sum / out.objects.size();
    out.found_fraction = static_cast<double>(found) / out.objects.size();
  }
  return out;
}

}  // namespace octoclear::perception

#pragma once
/// Scoring a segmentation against ground-truth labels: per ground-truth object the
/// best-matching predicted segment's point IoU, objects found (IoU >= 0.5), over- and
/// under-segmentation counts. Predicted labels are in the ground-truth scheme (0 none,
/// 1 table, 2 + k object k); ground truth in one of the schemes below.
#include <cstdint>
#include <string>
#include <vector>

namespace octoclear::perception {

/// How ground-truth labels name objects.
enum class GtScheme {
  Objects,     ///< 0 none, 1 table, 2 + k object k (the generator's clouds)
  MosdParts,   ///< mOSD raw labels: 1-9 table, >= 20 one visible part each
  MosdObjects, ///< mOSD labels merged per object: label / 10 >= 2
};

/// One ground-truth object (or part) and its best-matching segment.
struct ObjectMatch {
  int gt_label = 0;        ///< in the chosen scheme (mOSD objects: label / 10)
  int gt_points = 0;
  int best_segment = -1;   ///< predicted label, -1 when no segment overlaps
  double iou = 0.0;        ///< point IoU with the best segment
  bool found = false;      ///< iou >= 0.5
  int segments_overlapping = 0;  ///< predicted segments with >= 50 % of their points on it
};

struct SegmentationScore {
  std::vector<ObjectMatch> objects;  ///< ground-truth objects with >= min_gt_points points
  int predicted_segments = 0;
  int over_segmented = 0;   ///< gt objects covered by >= 2 segments (each >= 50 % on it, >= 20 points)
  int under_segmented = 0;  ///< segments holding >= 20 % of each of >= 2 gt objects
  double mean_iou = 0.0;    ///< over `objects`; 0 when none
  double found_fraction = 0.0;
  /// The Object Segmentation Database protocol (as in UOIS-Net and its successors): every
  /// ground-truth object (no size floor) is matched one-to-one to a predicted segment by the
  /// Hungarian method maximising the summed F-measure of the pairs; then overlap precision =
  /// sum of matched intersections / all predicted object points, recall = the same over all
  /// ground-truth object points, F their harmonic mean. Fractions 0..1. With no ground-truth
  /// object and no segment all three are 1.
  double overlap_precision = 0.0;
  double overlap_recall = 0.0;
  double overlap_f = 0.0;
  int osd_objects = 0;      ///< ground-truth objects in the OSD figures (all, no size floor)
  int osd_objects_f75 = 0;  ///< of those, matched with a pair F-measure >= 0.75
};

/// Assigns rows to columns minimising the summed cost of a rectangular matrix (the Hungarian
/// method, O(n^3)); `cost[i][j]` row i, column j, all rows the same length. Returns for each
/// row its column, or -1 when there are more rows than columns and the row is left out.
std::vector<int> minCostAssignment(const std::vector<std::vector<double>>& cost);

/// Scores `predicted` against `ground_truth` (same size, one per point). Ground-truth objects
/// with fewer than `min_gt_points` points are left out. Throws octoclear::Error on a size
/// mismatch.
SegmentationScore scoreSegmentation(const std::vector<std::int32_t>& ground_truth,
                                    const std::vector<std::int32_t>& predicted, GtScheme scheme,
                                    int min_gt_points = 1);

/// The object key of a ground-truth label in a scheme (-1: not an object).
int gtObjectKey(std::int32_t label, GtScheme scheme);

}  // namespace octoclear::perception

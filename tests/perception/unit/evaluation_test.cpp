#include <gtest/gtest.h>

#include "octoclear/perception/evaluation.h"
#include "octoclear/world_model/error.h"

namespace octoclear::perception {
namespace {

TEST(ScoreSegmentation, PerfectMatchHasIoUOne) {
  const std::vector<std::int32_t> gt{0, 1, 1, 2, 2, 3, 3, 3};
  const std::vector<std::int32_t> pr{0, 1, 1, 5, 5, 2, 2, 2};  // ids may differ
  const auto s = scoreSegmentation(gt, pr, GtScheme::Objects);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_DOUBLE_EQ(s.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(s.found_fraction, 1.0);
  EXPECT_EQ(s.over_segmented, 0);
  EXPECT_EQ(s.under_segmented, 0);
}

TEST(ScoreSegmentation, CountsSplitsAndMerges) {
  // Object 2 split in two halves of 30 points; objects 3 and 4 merged into one segment.
  std::vector<std::int32_t> gt, pr;
  for (int i = 0; i < 60; ++i) {
    gt.push_back(2);
    pr.push_back(i < 30 ? 2 : 3);
  }
  for (int i = 0; i < 40; ++i) {
    gt.push_back(i < 20 ? 3 : 4);
    pr.push_back(4);
  }
  const auto s = scoreSegmentation(gt, pr, GtScheme::Objects);
  EXPECT_EQ(s.over_segmented, 1);
  EXPECT_EQ(s.under_segmented, 1);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_DOUBLE_EQ(s.objects[0].iou, 0.5);
  EXPECT_TRUE(s.objects[0].found);
  EXPECT_DOUBLE_EQ(s.objects[1].iou, 0.5);
}

TEST(ScoreSegmentation, MosdPartsAndObjects) {
  // One mOSD object with parts 20 and 21, segmented as one segment; table label 3.
  const std::vector<std::int32_t> gt{3, 3, 20, 20, 21, 21};
  const std::vector<std::int32_t> pr{1, 1, 2, 2, 2, 2};
  const auto parts = scoreSegmentation(gt, pr, GtScheme::MosdParts);
  const auto objects = scoreSegmentation(gt, pr, GtScheme::MosdObjects);
  ASSERT_EQ(parts.objects.size(), 2u);
  EXPECT_DOUBLE_EQ(parts.mean_iou, 0.5);
  ASSERT_EQ(objects.objects.size(), 1u);
  EXPECT_EQ(objects.objects[0].gt_label, 2);
  EXPECT_DOUBLE_EQ(objects.mean_iou, 1.0);
}

TEST(MinCostAssignment, FindsTheOptimumNotTheGreedyChoice) {
  // Greedy takes (0,0) = 1 and then (1,1) = 10; the optimum is (0,1) + (1,0) = 2 + 2.
  const auto m = minCostAssignment({{1, 2}, {2, 10}});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0], 1);
  EXPECT_EQ(m[1], 0);
  // More rows than columns: one row is left out (-1), the cheaper assignment kept.
  const auto r = minCostAssignment({{5}, {1}, {3}});
  EXPECT_EQ(r[0], -1);
  EXPECT_EQ(r[1], 0);
  EXPECT_EQ(r[2], -1);
  // More columns than rows.
  const auto c = minCostAssignment({{4, 3, 0.5}});
  EXPECT_EQ(c[0], 2);
  EXPECT_TRUE(minCostAssignment({}).empty());
}

TEST(ScoreSegmentation, OsdOverlapUsesOneToOneMatching) {
  // Object 2: 60 points split 40 + 20 over segments 5 and 6; object 3: 40 points, half in
  // segment 6 (which therefore holds 20 + 20), half unlabelled. Segment 7: 10 table points.
  std::vector<std::int32_t> gt, pr;
  for (int i = 0; i < 60; ++i) {
    gt.push_back(2);
    pr.push_back(i < 40 ? 5 : 6);
  }
  for (int i = 0; i < 40; ++i) {
    gt.push_back(3);
    pr.push_back(i < 20 ? 6 : 0);
  }
  for (int i = 0; i < 10; ++i) {
    gt.push_back(1);
    pr.push_back(7);
  }
  const auto s = scoreSegmentation(gt, pr, GtScheme::Objects);
  // Matching: 2 -> 5 (F = 2*1*(2/3)/(5/3) = 0.8), 3 -> 6 (F = 0.5). Matched points 40 + 20.
  EXPECT_EQ(s.osd_objects, 2);
  EXPECT_EQ(s.osd_objects_f75, 1);
  EXPECT_DOUBLE_EQ(s.overlap_precision, 60.0 / 90.0);  // 40 + 40 + 10 predicted object points
  EXPECT_DOUBLE_EQ(s.overlap_recall, 60.0 / 100.0);
  EXPECT_NEAR(s.overlap_f, 2 * (60.0 / 90) * 0.6 / (60.0 / 90 + 0.6), 1e-12);
}

TEST(ScoreSegmentation, OsdPerfectAndEmpty) {
  const auto s = scoreSegmentation({1, 2, 2, 3}, {1, 4, 4, 2}, GtScheme::Objects);
  EXPECT_DOUBLE_EQ(s.overlap_f, 1.0);
  EXPECT_EQ(s.osd_objects_f75, 2);
  const auto none = scoreSegmentation({1, 1}, {1, 0}, GtScheme::Objects);
  EXPECT_DOUBLE_EQ(none.overlap_precision, 1.0);
  EXPECT_DOUBLE_EQ(none.overlap_recall, 1.0);
  const auto missed = scoreSegmentation({2, 2}, {0, 0}, GtScheme::Objects);
  EXPECT_DOUBLE_EQ(missed.overlap_recall, 0.0);
  EXPECT_DOUBLE_EQ(missed.overlap_f, 0.0);
  EXPECT_EQ(missed.osd_objects, 1);
}

TEST(ScoreSegmentation, SizeMismatchIsAnError) {
  EXPECT_THROW(scoreSegmentation({1, 2}, {1}, GtScheme::Objects), Error);
}

}  // namespace
}  // namespace octoclear::perception

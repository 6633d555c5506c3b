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

TEST(ScoreSegmentation, SizeMismatchIsAnError) {
  EXPECT_THROW(scoreSegmentation({1, 2}, {1}, GtScheme::Objects), Error);
}

}  // namespace
}  // namespace octoclear::perception

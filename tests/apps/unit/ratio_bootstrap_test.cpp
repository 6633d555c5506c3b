// The put-down ratio of `octoclear bench` and its bootstrap interval (apps/src/core/ratio_bootstrap.h):
// the ratio of the means, an interval that holds it, the same numbers for the same input, and
// the degenerate cases ("–" in summary.md) as NaN rather than inf or a made-up bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/ratio_bootstrap.h"

namespace octoclear::apps {
namespace {

/// 40 scenes of made-up put-downs, one to three paired repeats each (a bench with repeats).
struct Units {
  std::vector<RatioScene> scenes;
  double method_mean = 0, reference_mean = 0;  ///< over the units (scene, repeat)
};
Units someScenes() {
  Units u;
  double sum_m = 0, sum_r = 0;
  int units = 0;
  for (int s = 0; s < 40; ++s) {
    RatioScene scene;
    const int repeats = 1 + s % 3;
    for (int r = 0; r < repeats; ++r) {
      const double m = (s * 7 + r * 3) % 4;      // 0 .. 3
      const double ref = (s * 5 + r * 11) % 6;   // 0 .. 5
      scene.method += m;
      scene.reference += ref;
      sum_m += m;
      sum_r += ref;
      ++units;
    }
    u.scenes.push_back(scene);
  }
  u.method_mean = sum_m / units;
  u.reference_mean = sum_r / units;
  return u;
}

TEST(RatioBootstrap, TheRatioIsTheRatioOfTheMeansAndTheIntervalHoldsIt) {
  const Units u = someScenes();
  const RatioInterval r = bootstrapRatio(u.scenes);
  EXPECT_EQ(r.scenes, 40);
  EXPECT_NEAR(r.ratio, u.method_mean / u.reference_mean, 1e-12);
  ASSERT_TRUE(std::isfinite(r.low));
  ASSERT_TRUE(std::isfinite(r.high));
  EXPECT_LT(r.low, r.ratio);
  EXPECT_GT(r.high, r.ratio);
  // 40 scenes of spread-out counts: an interval, not a point, and not the whole range.
  EXPECT_GT(r.high - r.low, 0.05);
  EXPECT_LT(r.high - r.low, 0.8 * r.ratio);
}

TEST(RatioBootstrap, SameInputSameInterval) {
  const Units u = someScenes();
  const RatioInterval a = bootstrapRatio(u.scenes), b = bootstrapRatio(u.scenes);
  EXPECT_EQ(a.ratio, b.ratio);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  // The seed is what fixes it: another seed resamples other scenes.
  const RatioInterval c = bootstrapRatio(u.scenes, kRatioBootstrapResamples, 0.95, kRatioBootstrapSeed + 1);
  EXPECT_EQ(c.ratio, a.ratio);
  EXPECT_TRUE(c.low != a.low || c.high != a.high);
  // A wider confidence gives a wider interval from the same resamples.
  const RatioInterval w = bootstrapRatio(u.scenes, kRatioBootstrapResamples, 0.99);
  EXPECT_LE(w.low, a.low);
  EXPECT_GE(w.high, a.high);
}

// Two scenes A (1 of 1) and B (3 of 1): a resample is AA (ratio 1, a quarter of them), AB or BA
// (2) or BB (3), so the 51st smallest of 2000 is 1 and the 51st largest is 3.
TEST(RatioBootstrap, TwoScenesGiveTheirOwnRatiosAsBounds) {
  const RatioInterval r = bootstrapRatio({{1, 1}, {3, 1}});
  EXPECT_DOUBLE_EQ(r.ratio, 2.0);
  EXPECT_DOUBLE_EQ(r.low, 1.0);
  EXPECT_DOUBLE_EQ(r.high, 3.0);
}

// Four scenes of 0, 1, 2 and 3 put-downs against 1 each: a resample's sum is at most 1 in
// 5 of 256 draws (2 %) and at most 2 in 15 (6 %), so the 51st smallest ratio of 2000 is 2 / 4,
// and by symmetry the 51st largest is 10 / 4 (the largest of all would be 3).
TEST(RatioBootstrap, TheBoundsAreThe2Point5PercentTails) {
  const RatioInterval r = bootstrapRatio({{0, 1}, {1, 1}, {2, 1}, {3, 1}});
  EXPECT_DOUBLE_EQ(r.ratio, 1.5);
  EXPECT_DOUBLE_EQ(r.low, 0.5);
  EXPECT_DOUBLE_EQ(r.high, 2.5);
}

// The interval of a fixed input, pinned: it depends only on std::mt19937_64 (whose output the
// standard fixes), uniformBelow and the quantile rule, so it is the same on every platform,
// and a change to any of them shows here.
TEST(RatioBootstrap, TheIntervalOfAFixedInputIsPinned) {
  const RatioInterval r = bootstrapRatio(someScenes().scenes);
  EXPECT_DOUBLE_EQ(r.ratio, 117.0 / 201.0);
  EXPECT_DOUBLE_EQ(r.low, 0.47945205479452052);
  EXPECT_DOUBLE_EQ(r.high, 0.69999999999999996);
}

TEST(RatioBootstrap, DegenerateCasesAreNaNNotInfinity) {
  const RatioInterval empty = bootstrapRatio({});
  EXPECT_EQ(empty.scenes, 0);
  EXPECT_TRUE(std::isnan(empty.ratio));
  EXPECT_TRUE(std::isnan(empty.low));
  EXPECT_TRUE(std::isnan(empty.high));
  // The reference never put anything down: no ratio.
  const RatioInterval zero = bootstrapRatio({{2, 0}, {1, 0}, {0, 0}});
  EXPECT_EQ(zero.scenes, 3);
  EXPECT_TRUE(std::isnan(zero.ratio));
  EXPECT_TRUE(std::isnan(zero.low));
  EXPECT_TRUE(std::isnan(zero.high));
  // One scene: a ratio, but nothing to resample.
  const RatioInterval one = bootstrapRatio({{3, 4}});
  EXPECT_DOUBLE_EQ(one.ratio, 0.75);
  EXPECT_TRUE(std::isnan(one.low));
  EXPECT_TRUE(std::isnan(one.high));
  // Every scene alike: every resample gives the same ratio.
  const RatioInterval same = bootstrapRatio(std::vector<RatioScene>(10, {1, 2}));
  EXPECT_DOUBLE_EQ(same.ratio, 0.5);
  EXPECT_DOUBLE_EQ(same.low, 0.5);
  EXPECT_DOUBLE_EQ(same.high, 0.5);
}

// A (1 of 0) and B (1 of 1): a quarter of the resamples are AA, with no reference put-down.
TEST(RatioBootstrap, AResampleWithoutReferencePutDownsIsUnbounded) {
  const RatioInterval r = bootstrapRatio({{1, 0}, {1, 1}});
  EXPECT_DOUBLE_EQ(r.ratio, 2.0);
  EXPECT_DOUBLE_EQ(r.low, 1.0);
  EXPECT_TRUE(std::isinf(r.high) && r.high > 0);
}

// std::mt19937_64's output is fixed by the standard (its 10000th number from the default seed),
// and uniformBelow uses nothing else: the same indices, and so the same interval, everywhere.
TEST(RatioBootstrap, IndicesDependOnlyOnTheStandardGenerator) {
  std::mt19937_64 standard;
  standard.discard(9999);
  EXPECT_EQ(standard(), 9981545732273789042ull);

  std::mt19937_64 a(kRatioBootstrapSeed), b(kRatioBootstrapSeed);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const std::uint64_t x = uniformBelow(a, 7);
    ASSERT_LT(x, 7u);
    ++counts[x];
    EXPECT_EQ(uniformBelow(b, 7), x);
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  std::mt19937_64 c(1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(uniformBelow(c, 1), 0u);
  // Below 2^64 mod n the raw number is drawn again: n = 2^63 + 1 rejects nearly half.
  std::mt19937_64 d(3), raw(3);
  const std::uint64_t n = (1ull << 63) + 1;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = uniformBelow(d, n);
    std::uint64_t y = raw();
    while (y < (0 - n) % n) y = raw();
    EXPECT_EQ(x, y % n);
  }
}

}  // namespace
}  // namespace octoclear::apps

// The exact search of --method optimal on hand-made blocking graphs with known minima.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "octoclear/tamp/optimal.h"

namespace octoclear::tamp {
namespace {

BlockingGraph graph(int target, std::map<int, std::vector<std::vector<int>>> alts) {
  BlockingGraph g;
  g.target_id = target;
  g.alternatives = std::move(alts);
  return g;
}

/// Checks a solution against the graph: each object's chosen alternative is cleared by the
/// objects before it, the target's by all of them.
void expectValid(const BlockingGraph& g, const ClearanceSolution& s) {
  std::set<int> gone;
  for (int o : s.order) {
    ASSERT_NE(o, g.target_id);
    const int c = s.choice.at(o);
    ASSERT_GE(c, 0);
    for (int b : g.alternatives.at(o)[static_cast<std::size_t>(c)]) EXPECT_TRUE(gone.count(b)) << o << " needs " << b;
    gone.insert(o);
  }
  const int c = s.choice.at(g.target_id);
  ASSERT_GE(c, 0);
  for (int b : g.alternatives.at(g.target_id)[static_cast<std::size_t>(c)]) EXPECT_TRUE(gone.count(b));
}

TEST(OptimalSearch, FreeTargetNeedsNothing) {
  const auto g = graph(1, {{1, {{2, 3}, {}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 0);
  EXPECT_EQ(r.lower_bound, 0);
  EXPECT_TRUE(r.exhausted);
}

TEST(OptimalSearch, AChainCostsItsLength) {
  // 1 <- 2 <- 3 <- 4 (each blocked by the next); 4 is free.
  const auto g = graph(1, {{1, {{2}}}, {2, {{3}}}, {3, {{4}}}, {4, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 3);
  EXPECT_EQ(r.accepted->order, (std::vector<int>{4, 3, 2}));
  expectValid(g, *r.accepted);
}

TEST(OptimalSearch, OneBigSetBeatsALongChain) {
  // The target: {2, 3} (both free), or {4} where 4 needs 5, 5 needs 6, 6 needs 7: 4 objects.
  const auto g = graph(1, {{1, {{4}, {2, 3}}}, {2, {{}}}, {3, {{}}}, {4, {{5}}}, {5, {{6}}}, {6, {{7}}}, {7, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 2);
  expectValid(g, *r.accepted);
}

TEST(OptimalSearch, AShortChainBeatsOneBigSet) {
  // {2, 3, 4} all free, or {5} where 5 needs 6 (free): 2 objects.
  const auto g = graph(1, {{1, {{2, 3, 4}, {5}}}, {2, {{}}}, {3, {{}}}, {4, {{}}}, {5, {{6}}}, {6, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 2);
  EXPECT_EQ(r.accepted->order, (std::vector<int>{6, 5}));
}

TEST(OptimalSearch, SharedBlockersCountOnce) {
  // The target needs 2 and 3; both need 4 gone: 3 objects, not 4.
  const auto g = graph(1, {{1, {{2, 3}}}, {2, {{4}}}, {3, {{4}}}, {4, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 3);
  EXPECT_EQ(r.accepted->order.front(), 4);
  expectValid(g, *r.accepted);
}

TEST(OptimalSearch, ACycleIsBrokenByAnotherAlternative) {
  // 2 needs 3, 3 needs 2 (a cycle), but 3 also has {4}, 4 free: {2, 3, 4}.
  const auto g = graph(1, {{1, {{2}}}, {2, {{3}}}, {3, {{2}, {4}}}, {4, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 3);
  EXPECT_EQ(r.accepted->order, (std::vector<int>{4, 3, 2}));
}

TEST(OptimalSearch, APureCycleIsInfeasible) {
  const auto g = graph(1, {{1, {{2}}}, {2, {{3}}}, {3, {{2}}}});
  const auto r = solveMinimumClearance(g, {});
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(r.infeasible);
  EXPECT_TRUE(r.exhausted);
}

TEST(OptimalSearch, AlternativesThroughTheTargetAreUnusable) {
  // 2's cheap alternative passes the target; its other needs 3.
  const auto g = graph(1, {{1, {{2}}}, {2, {{1}, {3}}}, {3, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 2);
}

TEST(OptimalSearch, AnUnreachableTargetIsInfeasible) {
  const auto g = graph(1, {{1, {}}});
  const auto r = solveMinimumClearance(g, {});
  EXPECT_TRUE(r.infeasible);
  EXPECT_EQ(r.lower_bound, 0);
}

TEST(OptimalSearch, UnknownObjectsAreTreatedAsFreeAndMarked) {
  // 3 was never expanded: the relaxation lets it go for nothing.
  const auto g = graph(1, {{1, {{2}}}, {2, {{3}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 2);
  EXPECT_EQ(r.accepted->unknown, (std::vector<int>{3}));
}

TEST(OptimalSearch, ARejectedSolutionLeadsToTheNextOne) {
  // Two optimal sets of size 1 ({2} and {3}); the first offered is rejected, then {3}; with
  // both rejected the next size is offered.
  const auto g = graph(1, {{1, {{2}, {3}, {4, 5}}}, {2, {{}}}, {3, {{}}}, {4, {{}}}, {5, {{}}}});
  std::vector<std::vector<int>> offered;
  const auto r = solveMinimumClearance(g, {}, [&](const ClearanceSolution& s) {
    offered.push_back(s.order);
    return s.size() == 2;
  });
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 2);
  EXPECT_EQ(r.lower_bound, 1);  // the relaxation's minimum stays 1
  ASSERT_EQ(offered.size(), 3u);
  EXPECT_EQ(offered[0].size(), 1u);
  EXPECT_EQ(offered[1].size(), 1u);
  EXPECT_NE(offered[0], offered[1]);
}

TEST(OptimalSearch, TheNodeBudgetLeavesAProvenLowerBound) {
  // A wide graph: the target needs 6 objects each with 3 alternatives of 2 fresh objects.
  std::map<int, std::vector<std::vector<int>>> alts;
  alts[1] = {{2, 3, 4, 5, 6, 7}};
  int next = 100;
  for (int o = 2; o <= 7; ++o) {
    for (int k = 0; k < 3; ++k) {
      alts[o].push_back({next, next + 1});
      alts[next] = {{}};
      alts[next + 1] = {{}};
      next += 2;
    }
  }
  const auto g = graph(1, alts);
  ClearanceSearchConfig c;
  c.max_nodes = 5;
  const auto r = solveMinimumClearance(g, c);
  EXPECT_TRUE(r.budget_hit);
  EXPECT_FALSE(r.exhausted);
  EXPECT_GE(r.lower_bound, 6);
  EXPECT_LE(r.lower_bound, 18);
  const auto full = solveMinimumClearance(g, {});
  ASSERT_TRUE(full.accepted);
  EXPECT_EQ(full.accepted->size(), 18);
}

TEST(OptimalSearch, SupersetAlternativesArePruned) {
  const auto g = graph(1, {{1, {{2, 3}, {2}}}, {2, {{}}}, {3, {{}}}});
  const auto r = solveMinimumClearance(g, {});
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->order, (std::vector<int>{2}));
  EXPECT_EQ(r.accepted->choice.at(1), 1);
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(OptimalSearch, ExcludingEverySetOfTheMinimumSizeRaisesTheBound) {
  // {2} or {3, 4}; {2} has no put-down: the bound is 2 and {3, 4} is the optimum.
  const auto g = graph(1, {{1, {{2}, {3, 4}}}, {2, {{}}}, {3, {{}}}, {4, {{}}}});
  const auto r = solveMinimumClearance(g, {}, {}, [](const ClearanceSolution& s) { return s.order == std::vector<int>{2}; });
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(sorted(r.accepted->order), (std::vector<int>{3, 4}));
  EXPECT_EQ(r.lower_bound, 2);
  EXPECT_TRUE(r.raised_by_exclusion);
  EXPECT_EQ(r.excluded, 1);
  EXPECT_TRUE(r.exhausted);
  // Without the exclusion the relaxation's minimum is 1.
  EXPECT_EQ(solveMinimumClearance(g, {}).lower_bound, 1);
}

TEST(OptimalSearch, OneSetOfTheMinimumSizeLeftKeepsTheBound) {
  // {2} is excluded, {3} is not: the bound stays 1, whatever `accept` says of {3}.
  const auto g = graph(1, {{1, {{2}, {3}, {4, 5}}}, {2, {{}}}, {3, {{}}}, {4, {{}}}, {5, {{}}}});
  const auto ex = [](const ClearanceSolution& s) { return s.order == std::vector<int>{2}; };
  const auto r = solveMinimumClearance(g, {}, [](const ClearanceSolution& s) { return s.size() == 2; }, ex);
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 2);
  EXPECT_EQ(r.lower_bound, 1);
  EXPECT_FALSE(r.raised_by_exclusion);
}

TEST(OptimalSearch, ExclusionRaisesTheBoundByOneAtMost) {
  // Every set of size 1 and 2 is excluded; the bound is 2, not 3: a set of size 2 may be the
  // excluded one plus an object no path passes, which the search does not enumerate.
  const auto g = graph(1, {{1, {{2}, {3, 4}, {5, 6, 7}}}, {2, {{}}}, {3, {{}}}, {4, {{}}}, {5, {{}}}, {6, {{}}}, {7, {{}}}});
  const auto r = solveMinimumClearance(g, {}, {}, [](const ClearanceSolution& s) { return s.size() <= 2; });
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.accepted->size(), 3);
  EXPECT_EQ(r.lower_bound, 2);
  EXPECT_EQ(r.excluded, 2);
}

TEST(OptimalSearch, ADepthNotSearchedToTheEndRaisesNothing) {
  // The node budget ends the search inside the first depth with solutions: even with every
  // solution seen excluded, the bound stays the relaxation's.
  const auto g = graph(1, {{1, {{2}, {3}, {4}}}, {2, {{}}}, {3, {{}}}, {4, {{}}}});
  ClearanceSearchConfig c;
  c.max_nodes = 3;
  const auto r = solveMinimumClearance(g, c, {}, [](const ClearanceSolution&) { return true; });
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(r.budget_hit);
  EXPECT_FALSE(r.raised_by_exclusion);
  EXPECT_EQ(r.lower_bound, 1);
  // Searched to the end, all three excluded: 2.
  const auto full = solveMinimumClearance(g, {}, {}, [](const ClearanceSolution&) { return true; });
  EXPECT_TRUE(full.raised_by_exclusion);
  EXPECT_EQ(full.lower_bound, 2);
}

}  // namespace
}  // namespace octoclear::tamp

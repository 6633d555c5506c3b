// The exact search of `--method optimal` (optimal.h): the minimum set of objects to move so
// that the target has an alternative whose blockers are all gone, every moved object having
// one whose blockers are moved before it. Pure combinatorics, no motion level.
#include <algorithm>
#include <set>

#include "octoclear/tamp/optimal.h"

namespace octoclear::tamp {
namespace {

/// An object's usable alternatives: sorted blocker sets without the target or the object
/// itself, duplicates and supersets of another dropped; `index` is the graph's index.
struct Alt {
  std::vector<int> blockers;
  int index = -1;
};

bool subsetOf(const std::vector<int>& a, const std::vector<int>& b) {  // both sorted
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

class Search {
 public:
  Search(const BlockingGraph& g, const ClearanceSearchConfig& c, const std::function<bool(const ClearanceSolution&)>& a,
         const std::function<bool(const ClearanceSolution&)>& e)
      : g_(g), cfg_(c), accept_(a), exclude_(e) {
    for (const auto& [o, alts] : g.alternatives) {
      std::vector<Alt> v;
      for (std::size_t i = 0; i < alts.size(); ++i) {
        std::vector<int> b = alts[i];
        std::sort(b.begin(), b.end());
        b.erase(std::unique(b.begin(), b.end()), b.end());
        if (std::find(b.begin(), b.end(), g.target_id) != b.end() || std::find(b.begin(), b.end(), o) != b.end())
          continue;
        v.push_back({b, static_cast<int>(i)});
      }
      // Drop duplicates and supersets (needing more gone is never better); smaller first.
      std::stable_sort(v.begin(), v.end(), [](const Alt& x, const Alt& y) { return x.blockers.size() < y.blockers.size(); });
      std::vector<Alt> kept;
      for (const Alt& x : v) {
        bool dominated = false;
        for (const Alt& k : kept) dominated |= subsetOf(k.blockers, x.blockers);
        if (!dominated) kept.push_back(x);
      }
      alts_[o] = std::move(kept);
      universe_.insert(o);
      for (const auto& a : alts)
        for (int b : a) universe_.insert(b);
    }
    universe_.erase(g.target_id);
  }

  ClearanceSearchResult run() {
    const auto t = alts_.find(g_.target_id);
    int lb0 = 0;
    if (t != alts_.end()) {
      if (t->second.empty()) {
        res_.infeasible = true;
        res_.exhausted = true;
        return res_;
      }
      lb0 = static_cast<int>(t->second.front().blockers.size());
    }
    res_.lower_bound = lb0;
    const int max_limit = static_cast<int>(universe_.size());
    for (int limit = lb0; limit <= max_limit; ++limit) {
      visited_.clear();
      r_.clear();
      open_ = {g_.target_id};
      const bool found_before = res_.relaxed_minimum >= 0;
      kept_ = 0;
      dfs(limit);
      // The first depth with solutions: when all of them were excluded and the depth was
      // searched to the end, no set of this size works.
      if (!found_before && res_.relaxed_minimum >= 0 && kept_ == 0 && !stop_) res_.raised_by_exclusion = true;
      if (stop_) break;
      if (!found_before && res_.relaxed_minimum < 0) res_.lower_bound = limit + 1;  // nothing of this size
    }
    // Exhausted: the relaxation's minimum is known (found, or no set works at all).
    res_.exhausted = res_.relaxed_minimum >= 0 || !stop_;
    res_.infeasible = !stop_ && res_.relaxed_minimum < 0;
    if (res_.relaxed_minimum >= 0) res_.lower_bound = res_.relaxed_minimum + (res_.raised_by_exclusion ? 1 : 0);
    return res_;
  }

 private:
  const std::vector<Alt>* altsOf(int o) const {
    const auto it = alts_.find(o);
    return it == alts_.end() ? nullptr : &it->second;
  }
  std::size_t newCount(const std::vector<int>& b) const {
    std::size_t n = 0;
    for (int x : b) n += !r_.count(x);
    return n;
  }
  /// Whether R can be ordered (greedy: removing more never hurts), with the target reachable.
  std::optional<ClearanceSolution> orderOf(const std::set<int>& R) const {
    ClearanceSolution s;
    std::set<int> gone;
    for (bool progress = true; progress && gone.size() < R.size();) {
      progress = false;
      for (int o : R) {
        if (gone.count(o)) continue;
        const auto* alts = altsOf(o);
        int pick = -2;
        if (!alts) pick = -1;
        else
          for (const Alt& a : *alts)
            if (std::all_of(a.blockers.begin(), a.blockers.end(), [&](int b) { return gone.count(b) > 0; })) {
              pick = a.index;
              break;
            }
        if (pick == -2) continue;
        gone.insert(o);
        s.order.push_back(o);
        s.choice[o] = pick;
        if (pick == -1) s.unknown.push_back(o);
        progress = true;
      }
    }
    if (gone.size() < R.size()) return std::nullopt;
    const auto* ta = altsOf(g_.target_id);
    if (!ta) {
      s.choice[g_.target_id] = -1;
      return s;
    }
    for (const Alt& a : *ta)
      if (subsetOf(a.blockers, std::vector<int>(R.begin(), R.end()))) {
        s.choice[g_.target_id] = a.index;
        return s;
      }
    return std::nullopt;
  }
  void leaf() {
    const std::vector<int> key(r_.begin(), r_.end());
    if (!offered_.insert(key).second) return;
    const auto s = orderOf(r_);
    if (!s) return;
    if (res_.relaxed_minimum < 0 || s->size() < res_.relaxed_minimum) res_.relaxed_minimum = s->size();
    // `exclude` is asked only when the set is not taken (it costs the caller motion calls).
    if (!accept_ && exclude_ && exclude_(*s)) {
      ++res_.excluded;
      return;
    }
    ++res_.offered;
    if (!accept_ || accept_(*s)) {
      ++kept_;
      res_.accepted = *s;
      stop_ = true;
      return;
    }
    if (exclude_ && exclude_(*s)) ++res_.excluded;
    else ++kept_;
    if (cfg_.max_accept_calls > 0 && res_.offered >= cfg_.max_accept_calls) {
      res_.budget_hit = true;
      stop_ = true;
    }
  }
  void dfs(int limit) {
    if (stop_) return;
    if (cfg_.max_nodes > 0 && res_.nodes >= cfg_.max_nodes) {
      res_.budget_hit = true;
      stop_ = true;
      return;
    }
    ++res_.nodes;
    if (open_.empty()) {
      leaf();
      return;
    }
    std::vector<int> key(r_.begin(), r_.end());
    key.push_back(-1);
    key.insert(key.end(), open_.begin(), open_.end());
    if (!visited_.insert(key).second) return;
    // The bound: each open object needs at least its cheapest alternative's new objects.
    int x = -1;
    std::size_t x_alts = 0, h = 0;
    for (int o : open_) {
      const auto* alts = altsOf(o);
      if (!alts) {  // unknown: needs nothing; justify it first
        x = o;
        x_alts = 0;
        break;
      }
      if (alts->empty()) return;
      std::size_t m = static_cast<std::size_t>(-1);
      for (const Alt& a : *alts) m = std::min(m, newCount(a.blockers));
      h = std::max(h, m);
      if (x < 0 || alts->size() < x_alts) {
        x = o;
        x_alts = alts->size();
      }
    }
    if (static_cast<int>(r_.size() + h) > limit) return;
    open_.erase(x);
    const auto* alts = altsOf(x);
    if (!alts) {
      dfs(limit);
    } else {
      std::vector<const Alt*> order;
      for (const Alt& a : *alts) order.push_back(&a);
      std::stable_sort(order.begin(), order.end(),
                       [&](const Alt* a, const Alt* b) { return newCount(a->blockers) < newCount(b->blockers); });
      for (const Alt* a : order) {
        std::vector<int> added;
        for (int b : a->blockers)
          if (!r_.count(b)) added.push_back(b);
        if (static_cast<int>(r_.size() + added.size()) > limit) continue;
        for (int b : added) {
          r_.insert(b);
          open_.insert(b);
        }
        dfs(limit);
        for (int b : added) {
          r_.erase(b);
          open_.erase(b);
        }
        if (stop_) break;
      }
    }
    open_.insert(x);
  }

  const BlockingGraph& g_;
  const ClearanceSearchConfig& cfg_;
  const std::function<bool(const ClearanceSolution&)>& accept_;
  const std::function<bool(const ClearanceSolution&)>& exclude_;
  int kept_ = 0;  ///< solutions of the current depth not excluded
  std::map<int, std::vector<Alt>> alts_;
  std::set<int> universe_;
  ClearanceSearchResult res_;
  std::set<int> r_, open_;
  std::set<std::vector<int>> visited_, offered_;
  bool stop_ = false;
};

}  // namespace

ClearanceSearchResult solveMinimumClearance(const BlockingGraph& graph, const ClearanceSearchConfig& config,
                                            const std::function<bool(const ClearanceSolution&)>& accept) {
  return solveMinimumClearance(graph, config, accept, {});
}

ClearanceSearchResult solveMinimumClearance(const BlockingGraph& graph, const ClearanceSearchConfig& config,
                                            const std::function<bool(const ClearanceSolution&)>& accept,
                                            const std::function<bool(const ClearanceSolution&)>& exclude) {
  Search s(graph, config, accept, exclude);
  return s.run();
}

}  // namespace octoclear::tamp

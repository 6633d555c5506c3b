// FF's relaxed planning graph, relaxed-plan extraction, helpful actions and h^max.
#include "ff_heuristic.h"

#include <algorithm>

namespace octoclear::pddl {

FfHeuristic::FfHeuristic(const GroundTaskData& t, bool ff_marking) : t_(t), mark_mode_(ff_marking ? 1 : 0) {
  compileNegations();
  buildOperators();
  buildIndexes();
}

// Gives every fact that occurs negated (in a precondition, a condition or the goal) a
// relaxed "not p" fact, numbered after the fluent facts.
void FfHeuristic::compileNegations() {
  nf_ = static_cast<int>(t_.fact_names.size());
  neg_of_.assign(nf_, -1);
  auto need_neg = [&](int f) {
    if (neg_of_[f] < 0) {
      neg_of_[f] = nf_ + static_cast<int>(neg_facts_.size());
      neg_facts_.push_back(f);
    }
  };
  for (const auto& a : t_.actions) {
    for (int f : a.pre.neg) need_neg(f);
    for (const auto& c : a.conditional)
      for (int f : c.condition.neg) need_neg(f);
  }
  for (int f : t_.goal.neg) need_neg(f);
  nrf_ = nf_ + static_cast<int>(neg_facts_.size());
}

// One relaxed operator per action (kept even without effects, so that operator o < the
// number of actions is action o) and one per conditional effect; the relaxed goal.
void FfHeuristic::buildOperators() {
  auto relax = [&](const GroundCondition& c, std::vector<int>& out) {
    for (int f : c.pos) out.push_back(f);
    for (int f : c.neg) out.push_back(neg_of_[f]);
  };
  auto effs = [&](const std::vector<int>& add, const std::vector<int>& del, std::vector<int>& out) {
    for (int f : add) out.push_back(f);
    for (int f : del)
      if (neg_of_[f] >= 0) out.push_back(neg_of_[f]);
  };
  for (std::size_t a = 0; a < t_.actions.size(); ++a) {
    const auto& act = t_.actions[a];
    RelaxedOp op;
    op.action = static_cast<int>(a);
    relax(act.pre, op.pre);
    effs(act.add, act.del, op.eff);
    op.del = act.del;
    ops_.push_back(op);
    for (const auto& c : act.conditional) {
      RelaxedOp co;
      co.action = static_cast<int>(a);
      relax(act.pre, co.pre);
      relax(c.condition, co.pre);
      std::sort(co.pre.begin(), co.pre.end());
      co.pre.erase(std::unique(co.pre.begin(), co.pre.end()), co.pre.end());
      effs(c.add, c.del, co.eff);
      co.del = act.del;
      co.del.insert(co.del.end(), c.del.begin(), c.del.end());
      if (!co.eff.empty()) ops_.push_back(co);
    }
  }
  relax(t_.goal, goal_);
  full_goal_ = goal_;
}

// The fact -> operator indexes and their flat (CSR) copies for the hot loops of graph(), and
// the scratch arrays.
void FfHeuristic::buildIndexes() {
  protect_.assign(nf_, 0);
  pre_of_.assign(nrf_, {});
  adders_.assign(nrf_, {});
  for (std::size_t o = 0; o < ops_.size(); ++o) {
    for (int f : ops_[o].pre) pre_of_[f].push_back(static_cast<int>(o));
    for (int f : ops_[o].eff) adders_[f].push_back(static_cast<int>(o));
    if (ops_[o].pre.empty()) no_pre_.push_back(static_cast<int>(o));
  }
  pre_count_.resize(ops_.size());
  eff_begin_.assign(1, 0);
  for (std::size_t o = 0; o < ops_.size(); ++o) {
    pre_count_[o] = static_cast<int>(ops_[o].pre.size());
    eff_flat_.insert(eff_flat_.end(), ops_[o].eff.begin(), ops_[o].eff.end());
    eff_begin_.push_back(static_cast<int>(eff_flat_.size()));
  }
  pre_of_begin_.assign(1, 0);
  for (int f = 0; f < nrf_; ++f) {
    for (int o : pre_of_[f]) {
      pre_of_flat_.push_back(o);
      pre_of_single_.push_back(ops_[o].eff.size() == 1 ? ops_[o].eff[0] : -1);
    }
    pre_of_begin_.push_back(static_cast<int>(pre_of_flat_.size()));
  }
  layer_.assign(nrf_, kInfinity);
  achiever_.assign(nrf_, -1);
  int max_pre = 0;
  pre_begin_.assign(1, 0);
  for (const auto& op : ops_) {
    max_pre = std::max(max_pre, static_cast<int>(op.pre.size()));
    pre_flat_.insert(pre_flat_.end(), op.pre.begin(), op.pre.end());
    pre_begin_.push_back(static_cast<int>(pre_flat_.size()));
  }
  small_counters_ = max_pre < 65535;
  for (const auto& op : ops_) op_action_.push_back(op.action);
  if (small_counters_) counter16_.assign(ops_.size(), 0);
  else counter32_.assign(ops_.size(), 0);
  marked_.assign(nrf_, 0);
  tstamp_.assign(nrf_, 0);
  tstep_.assign(nrf_, 0);
  used_.assign(t_.actions.size(), 0);
  helpful_mark_.assign(t_.actions.size(), 0);
}

void FfHeuristic::protectFacts(const std::vector<int>& f) {
  ++pstamp_;
  for (int x : f) protect_[x] = pstamp_;
  any_protected_ = !f.empty();
}

bool FfHeuristic::graph(const Word* s) {
  return small_counters_ ? graphWith(s, counter16_) : graphWith(s, counter32_);
}

// The graph with counters of type C (16 bits when every precondition is that short, so
// the counter array stays in cache; the hot loops use raw pointers). An operator's level
// is not stored: it is the largest layer of its preconditions (opLevel()).
template <typename C>
bool FfHeuristic::graphWith(const Word* s, std::vector<C>& counters) {
  int* const layer = layer_.data();
  int* const achiever = achiever_.data();
  C* const counter = counters.data();
  const int* const pre_of_begin = pre_of_begin_.data();
  const int* const pre_of_flat = pre_of_flat_.data();
  const int* const pre_of_single = pre_of_single_.data();
  const int* const eff_begin = eff_begin_.data();
  const int* const eff_flat = eff_flat_.data();
  std::fill(layer_.begin(), layer_.end(), kInfinity);
  for (std::size_t o = 0; o < pre_count_.size(); ++o) counter[o] = static_cast<C>(pre_count_[o]);
  cur_.clear();
  for (int f = 0; f < nf_; ++f)
    if (test(s, f)) { layer[f] = 0; cur_.push_back(f); }
  for (std::size_t i = 0; i < neg_facts_.size(); ++i)
    if (!test(s, neg_facts_[i])) { layer[nf_ + i] = 0; cur_.push_back(nf_ + static_cast<int>(i)); }
  int goals_left = 0;
  for (int g : goal_) goals_left += layer[g] == 0 ? 0 : 1;
  fired_.clear();
  for (int o : no_pre_) fired_.push_back(o);
  int level = 0;
  while (goals_left > 0) {
    // An operator with one effect that is already reached can add nothing: it is skipped
    // (its level, when extraction needs it, comes from its preconditions' layers).
    for (int f : cur_)
      for (int k = pre_of_begin[f], e = pre_of_begin[f + 1]; k < e; ++k) {
        const int single = pre_of_single[k];
        if (single >= 0 && layer[single] != kInfinity) continue;
        const int o = pre_of_flat[k];
        if (--counter[o] == 0) fired_.push_back(o);
      }
    if (fired_.empty()) return false;
    next_.clear();
    const int next_level = level + 1;
    for (int o : fired_) {
      for (int k = eff_begin[o], e = eff_begin[o + 1]; k < e; ++k) {
        const int f = eff_flat[k];
        if (layer[f] == kInfinity) {
          layer[f] = next_level;
          achiever[f] = o;
          next_.push_back(f);
        }
      }
    }
    fired_.clear();
    if (next_.empty()) return false;
    for (int g : goal_)
      if (layer[g] == next_level) --goals_left;
    cur_.swap(next_);
    ++level;
  }
  return true;
}

// Level at which operator o first applies in the last graph (its preconditions' largest
// layer; 0 without preconditions), and its difficulty (the sum of those layers).
int FfHeuristic::opLevel(int o) const {
  int l = 0;
  for (int k = pre_begin_[o], e = pre_begin_[o + 1]; k < e; ++k) l = std::max(l, layer_[pre_flat_[k]]);
  return l;
}

void FfHeuristic::levelAndDifficulty(int o, int& level, int& diff) const {
  int l = 0, d = 0;
  for (int k = pre_begin_[o], e = pre_begin_[o + 1]; k < e; ++k) {
    const int x = layer_[pre_flat_[k]];
    l = std::max(l, x);
    d += x;
  }
  level = l;
  diff = d;
}

int FfHeuristic::difficulty(int o) const {
  int d = 0;
  for (int k = pre_begin_[o], e = pre_begin_[o + 1]; k < e; ++k) d += layer_[pre_flat_[k]];
  return d;
}

int FfHeuristic::hmax(const Word* s) {
  if (!graph(s)) return kInfinity;
  int h = 0;
  for (int g : goal_) h = std::max(h, layer_[g]);
  return h;
}

int FfHeuristic::hff(const Word* s, std::vector<int>* helpful) {
  const bool check_deletes = any_protected_;
  any_protected_ = false;
  if (!graph(s)) return kInfinity;
  const int h = extractRelaxedPlan(check_deletes);
  if (h >= kInfinity) return h;
  if (helpful) helpfulActions(*helpful);
  return h;
}

// Backward extraction by layers on the last graph; each subgoal gets its cheapest achiever
// of the previous layer; returns the number of distinct actions chosen, or kInfinity when
// `check_deletes` and a chosen operator deletes a protected fact. Keeps the layer-1
// subgoals (g1_) for helpfulActions().
int FfHeuristic::extractRelaxedPlan(bool check_deletes) {
  ++stamp_;
  int h = 0;
  std::vector<std::vector<int>>& buckets = buckets_;
  int top = 0;
  for (int g : goal_) top = std::max(top, layer_[g]);
  if (static_cast<int>(buckets.size()) <= top) buckets.resize(top + 1);
  for (int i = 0; i <= top; ++i) buckets[i].clear();
  for (int g : goal_)
    if (layer_[g] > 0 && marked_[g] != stamp_) { marked_[g] = stamp_; buckets[layer_[g]].push_back(g); }
  g1_.clear();
  for (int i = top; i > 0; --i) {
    for (std::size_t k = 0; k < buckets[i].size(); ++k) {
      const int g = buckets[i][k];
      if (i == 1) g1_.push_back(g);  // FF: helpful actions come from every layer-1 subgoal
      if (mark_mode_ == 1 && tstamp_[g] == stamp_ && (tstep_[g] == i || tstep_[g] == i + 1)) continue;
      // Achiever: among adders at level i-1, the one with the smallest difficulty (sum of
      // precondition layers), ties by index (FF's choice).
      int best = achiever_[g];
      int best_diff = difficulty(best);
      for (int o : adders_[g]) {
        if (o == best) continue;
        int lvl, d;
        levelAndDifficulty(o, lvl, d);
        if (lvl != i - 1) continue;
        if (d < best_diff || (d == best_diff && o < best)) { best = o; best_diff = d; }
      }
      const RelaxedOp& op = ops_[best];
      if (used_[op.action] != stamp_) { used_[op.action] = stamp_; ++h; }
      if (check_deletes)
        for (int d : op.del)
          if (protect_[d] == pstamp_) return kInfinity;
      for (int p : op.pre)
        if (layer_[p] > 0 && marked_[p] != stamp_) {
          if (mark_mode_ == 1 && tstamp_[p] == stamp_ && tstep_[p] == i) continue;
          marked_[p] = stamp_;
          buckets[layer_[p]].push_back(p);
        }
      if (mark_mode_ != 0)
        for (int f : op.eff) {
          tstamp_[f] = stamp_;
          tstep_[f] = i;
        }
    }
  }
  return h;
}

// The actions whose operator applies at level 0 and adds a layer-1 subgoal, sorted.
void FfHeuristic::helpfulActions(std::vector<int>& helpful) {
  helpful.clear();
  ++hstamp_;
  for (int g : g1_)
    for (int o : adders_[g])
      if (opLevel(o) == 0 && helpful_mark_[op_action_[o]] != hstamp_) {
        helpful_mark_[op_action_[o]] = hstamp_;
        helpful.push_back(op_action_[o]);
      }
  std::sort(helpful.begin(), helpful.end());
}

}  // namespace octoclear::pddl

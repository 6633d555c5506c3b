// FF-family search on a grounded task: bitset states in one pool with an open-addressing
// hash table, successor generation indexed by a precondition fact, the FF heuristic on a
// relaxed planning graph (negative conditions compiled into "not p" facts) with helpful
// actions, enforced hill-climbing, greedy best-first search and A*.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <iterator>
#include <queue>

#include "ground_data.h"
#include "octoclear/world_model/error.h"

namespace octoclear::pddl {
namespace {

using Clock = std::chrono::steady_clock;
using Word = std::uint64_t;
constexpr int kInf = std::numeric_limits<int>::max() / 4;

inline bool test(const Word* s, int f) { return (s[f >> 6] >> (f & 63)) & 1u; }
inline void set(Word* s, int f) { s[f >> 6] |= Word{1} << (f & 63); }
inline void clr(Word* s, int f) { s[f >> 6] &= ~(Word{1} << (f & 63)); }

// All states, packed; deduplicated by a hash table.
class StateRegistry {
 public:
  explicit StateRegistry(std::size_t words) : w_(words) { table_.assign(1024, -1); }
  std::size_t words() const { return w_; }
  std::size_t size() const { return n_; }
  const Word* get(int id) const { return &pool_[static_cast<std::size_t>(id) * w_]; }
  std::size_t bytes() const { return pool_.capacity() * sizeof(Word) + table_.size() * sizeof(int); }
  // Returns (id, inserted).
  std::pair<int, bool> insert(const Word* s) {
    if ((n_ + 1) * 2 > table_.size()) grow();
    std::size_t h = hash(s) & (table_.size() - 1);
    while (table_[h] >= 0) {
      if (std::memcmp(get(table_[h]), s, w_ * sizeof(Word)) == 0) return {table_[h], false};
      h = (h + 1) & (table_.size() - 1);
    }
    const int id = static_cast<int>(n_++);
    pool_.insert(pool_.end(), s, s + w_);
    table_[h] = id;
    return {id, true};
  }

 private:
  std::size_t w_;
  std::size_t n_ = 0;
  std::vector<Word> pool_;
  std::vector<int> table_;
  std::size_t hash(const Word* s) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = 0; i < w_; ++i) {
      h ^= s[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdull;
    }
    return static_cast<std::size_t>(h ^ (h >> 33));
  }
  void grow() {
    std::vector<int> t(table_.size() * 2, -1);
    for (std::size_t id = 0; id < n_; ++id) {
      std::size_t h = hash(get(static_cast<int>(id))) & (t.size() - 1);
      while (t[h] >= 0) h = (h + 1) & (t.size() - 1);
      t[h] = static_cast<int>(id);
    }
    table_.swap(t);
  }
};

// Relaxed operator: one per action (unconditional effects) and one per conditional effect.
struct RelaxedOp {
  std::vector<int> pre;  // relaxed fact ids
  std::vector<int> eff;
  std::vector<int> del;  // fluent facts deleted (for added-goal deletion)
  int action;
};

class Heuristic {
 public:
  Heuristic(const GroundTaskData& t, bool ff_marking) : t_(t), mark_mode_(ff_marking ? 1 : 0) {
    nf_ = static_cast<int>(t.fact_names.size());
    neg_of_.assign(nf_, -1);
    auto need_neg = [&](int f) {
      if (neg_of_[f] < 0) {
        neg_of_[f] = nf_ + static_cast<int>(neg_facts_.size());
        neg_facts_.push_back(f);
      }
    };
    for (const auto& a : t.actions) {
      for (int f : a.pre.neg) need_neg(f);
      for (const auto& c : a.conditional)
        for (int f : c.condition.neg) need_neg(f);
    }
    for (int f : t.goal.neg) need_neg(f);
    nrf_ = nf_ + static_cast<int>(neg_facts_.size());
    auto relax = [&](const GroundCondition& c, std::vector<int>& out) {
      for (int f : c.pos) out.push_back(f);
      for (int f : c.neg) out.push_back(neg_of_[f]);
    };
    auto effs = [&](const std::vector<int>& add, const std::vector<int>& del, std::vector<int>& out) {
      for (int f : add) out.push_back(f);
      for (int f : del)
        if (neg_of_[f] >= 0) out.push_back(neg_of_[f]);
    };
    for (std::size_t a = 0; a < t.actions.size(); ++a) {
      const auto& act = t.actions[a];
      RelaxedOp op;
      op.action = static_cast<int>(a);
      relax(act.pre, op.pre);
      effs(act.add, act.del, op.eff);
      op.del = act.del;
      ops_.push_back(op);  // even with no effects: keeps op index == action index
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
    relax(t.goal, goal_);
    full_goal_ = goal_;
    protect_.assign(nf_, 0);
    pre_of_.assign(nrf_, {});
    adders_.assign(nrf_, {});
    for (std::size_t o = 0; o < ops_.size(); ++o) {
      for (int f : ops_[o].pre) pre_of_[f].push_back(static_cast<int>(o));
      for (int f : ops_[o].eff) adders_[f].push_back(static_cast<int>(o));
      if (ops_[o].pre.empty()) no_pre_.push_back(static_cast<int>(o));
    }
    // Flat (CSR) copies of the hot arrays of graph().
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
    layer_.assign(nrf_, kInf);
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
    used_.assign(t.actions.size(), 0);
    helpful_mark_.assign(t.actions.size(), 0);
  }

  // Restricts the goal to the fluent facts `g` (a goal-agenda entry); an empty vector
  // restores the task's goal.
  void setGoal(const std::vector<int>& g) { goal_ = g.empty() ? full_goal_ : g; }

  // Added-goal deletion (FF): the next hff() returns kInf when its relaxed plan deletes one
  // of the facts `f` (the goals the last action has just achieved). Cleared by every hff().
  void protectFacts(const std::vector<int>& f) {
    ++pstamp_;
    for (int x : f) protect_[x] = pstamp_;
    any_protected_ = !f.empty();
  }

  // Builds the relaxed planning graph from `s` until the goal is reached. Returns false on a
  // dead end (some goal fact unreachable).
  bool graph(const Word* s) {
    return small_counters_ ? graphWith(s, counter16_) : graphWith(s, counter32_);
  }

  // The graph with counters of type C (16 bits when every precondition is that short, so
  // the counter array stays in cache; the hot loops use raw pointers). An operator's level
  // is not stored: it is the largest layer of its preconditions (opLevel()).
  template <typename C>
  bool graphWith(const Word* s, std::vector<C>& counters) {
    int* const layer = layer_.data();
    int* const achiever = achiever_.data();
    C* const counter = counters.data();
    const int* const pre_of_begin = pre_of_begin_.data();
    const int* const pre_of_flat = pre_of_flat_.data();
    const int* const pre_of_single = pre_of_single_.data();
    const int* const eff_begin = eff_begin_.data();
    const int* const eff_flat = eff_flat_.data();
    std::fill(layer_.begin(), layer_.end(), kInf);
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
          if (single >= 0 && layer[single] != kInf) continue;
          const int o = pre_of_flat[k];
          if (--counter[o] == 0) fired_.push_back(o);
        }
      if (fired_.empty()) return false;
      next_.clear();
      const int next_level = level + 1;
      for (int o : fired_) {
        for (int k = eff_begin[o], e = eff_begin[o + 1]; k < e; ++k) {
          const int f = eff_flat[k];
          if (layer[f] == kInf) {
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
  int opLevel(int o) const {
    int l = 0;
    for (int k = pre_begin_[o], e = pre_begin_[o + 1]; k < e; ++k) l = std::max(l, layer_[pre_flat_[k]]);
    return l;
  }
  void levelAndDifficulty(int o, int& level, int& diff) const {
    int l = 0, d = 0;
    for (int k = pre_begin_[o], e = pre_begin_[o + 1]; k < e; ++k) {
      const int x = layer_[pre_flat_[k]];
      l = std::max(l, x);
      d += x;
    }
    level = l;
    diff = d;
  }

  int hmax(const Word* s) {
    if (!graph(s)) return kInf;
    int h = 0;
    for (int g : goal_) h = std::max(h, layer_[g]);
    return h;
  }

  // hFF; fills `helpful` (sorted action ids) when non-null.
  int hff(const Word* s, std::vector<int>* helpful) {
    const bool check_deletes = any_protected_;
    any_protected_ = false;
    if (!graph(s)) return kInf;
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
    // Backward extraction by layers; each subgoal gets its cheapest achiever of the previous
    // layer; h counts the distinct actions chosen.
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
            if (protect_[d] == pstamp_) return kInf;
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
    if (helpful) {
      helpful->clear();
      ++hstamp_;
      for (int g : g1_)
        for (int o : adders_[g])
          if (opLevel(o) == 0 && helpful_mark_[op_action_[o]] != hstamp_) {
            helpful_mark_[op_action_[o]] = hstamp_;
            helpful->push_back(op_action_[o]);
          }
      std::sort(helpful->begin(), helpful->end());
    }
    return h;
  }

 private:
  const GroundTaskData& t_;
  int nf_ = 0, nrf_ = 0;
  std::vector<int> neg_of_, neg_facts_, goal_, full_goal_, no_pre_, protect_;
  int pstamp_ = 0;
  bool any_protected_ = false;
  std::vector<RelaxedOp> ops_;
  std::vector<std::vector<int>> pre_of_, adders_, buckets_;
  std::vector<int> layer_, achiever_, cur_, next_, fired_, g1_;
  std::vector<std::uint16_t> counter16_;
  std::vector<int> counter32_, pre_begin_, pre_flat_;
  bool small_counters_ = true;
  std::vector<int> marked_, used_, helpful_mark_, tstamp_, tstep_;
  std::vector<int> pre_count_, eff_begin_, eff_flat_, pre_of_begin_, pre_of_flat_;
  std::vector<int> pre_of_single_;
  std::vector<int> op_action_;      // ops_[o].action, flat  // beside pre_of_flat_: the operator's only effect, or -1
  int stamp_ = 0, hstamp_ = 0;
  // 1: FF's extraction (facts added by a chosen action count as true at that layer and the
  // one below); 0: every subgoal gets its own achiever (more informed on some domains, e.g.
  // depots, used by the complete fallback search).
  int mark_mode_;
  int difficulty(int o) const {
    int d = 0;
    for (int k = pre_begin_[o], e = pre_begin_[o + 1]; k < e; ++k) d += layer_[pre_flat_[k]];
    return d;
  }
};

class Searcher {
 public:
  Searcher(const GroundTaskData& t, const SearchConfig& c, Clock::time_point start)
      : t_(t), c_(c), start_(start), reg_((t.fact_names.size() + 63) / 64 + (t.fact_names.empty() ? 1 : 0)),
        h_(t, true), hb_(t, false) {
    deadline_ = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.timeout_s));
    const std::size_t n = t.actions.size();
    by_fact_.assign(t.fact_names.size(), {});
    for (std::size_t a = 0; a < n; ++a) {
      const auto& pre = t.actions[a].pre.pos;
      if (pre.empty()) always_.push_back(static_cast<int>(a));
      else by_fact_[pre[0]].push_back(static_cast<int>(a));
    }
    tmp_.assign(reg_.words(), 0);
  }

  SolveResult run(const std::vector<int>& init) {
    SolveResult r;
    std::vector<Word> s0(reg_.words(), 0);
    for (int f : init) set(s0.data(), f);
    const int root = reg_.insert(s0.data()).first;
    parent_.push_back(-1);
    via_.push_back(-1);
    g_.push_back(0);
    std::vector<int> helpful;
    const int h0 = h_.hff(reg_.get(root), &helpful);
    ++stats_.evaluated;
    stats_.initial_h = h0 >= kInf ? -1 : h0;
    if (h0 >= kInf) {
      r.status = SolveStatus::Unsolvable;
      r.message = "the goal is not reachable even when delete effects are ignored";
      return finish(r);
    }
    int goal_state = -1;
    if (c_.planner == "ff") {
      // 1. Hill-climbing through FF's goal agenda, with added-goal deletion.
      const std::vector<std::vector<int>> agenda = goalAgenda(init);
      if (agenda.size() > 1) {
        stats_.goal_agenda_entries = agenda.size();
        std::vector<int> goal_so_far, path;
        int cur = root;
        for (const auto& entry : agenda) {
          goal_so_far.insert(goal_so_far.end(), entry.begin(), entry.end());
          h_.setGoal(goal_so_far);
          cur = ehc(cur, r, h_, goal_so_far, true, path);
          if (cur < 0) break;
        }
        h_.setGoal({});
        if (r.status == SolveStatus::Timeout || r.status == SolveStatus::OutOfMemory) return finish(r);
        if (cur >= 0 && isGoal(reg_.get(cur))) { goal_state = cur; ehc_path_ = path; }
      }
      // 2. Hill-climbing on the whole goal with FF's extraction, then 3. with the
      // per-subgoal-achiever extraction, whose plateaus differ.
      for (int attempt = 0; attempt < 2 && goal_state < 0; ++attempt) {
        Heuristic& heur = attempt == 0 ? h_ : hb_;
        std::vector<int> path;
        const int cur = ehc(root, r, heur, t_.goal.pos, attempt == 0, path);
        if (r.status == SolveStatus::Timeout || r.status == SolveStatus::OutOfMemory) return finish(r);
        if (cur >= 0 && isGoal(reg_.get(cur))) { goal_state = cur; ehc_path_ = path; }
      }
      if (goal_state >= 0) ehc_done_ = true;
      else stats_.ehc_failed = true;
    }
    if (goal_state < 0) {
      if (c_.planner == "astar") goal_state = astar(root, r);
      else goal_state = gbfs(root, h0, r, c_.planner == "ff" ? 5 : 0);
      if (goal_state < 0) return finish(r);
    }
    // Reconstruct.
    std::vector<int> acts;
    if (ehc_done_) {
      acts = ehc_path_;
    } else {
      for (int s = goal_state; parent_[s] >= 0; s = parent_[s]) acts.push_back(via_[s]);
      std::reverse(acts.begin(), acts.end());
    }
    acts = eliminateRedundant(init, acts);
    for (int a : acts) {
      const auto& ga = t_.actions[a];
      if (ga.name == "__goal") continue;
      r.plan.push_back({ga.name, ga.args});
    }
    r.status = SolveStatus::Solved;
    return finish(r);
  }

 private:
  const GroundTaskData& t_;
  const SearchConfig& c_;
  Clock::time_point start_, deadline_;
  StateRegistry reg_;
  Heuristic h_;   // FF's hFF, for hill-climbing and its helpful actions
  Heuristic hb_;  // the variant for the complete best-first search
  SearchStats stats_;
  std::vector<std::vector<int>> by_fact_;
  std::vector<int> always_;
  std::vector<Word> tmp_;
  std::vector<int> parent_, via_, g_;
  std::vector<int> ehc_path_;
  bool ehc_done_ = false;

  SolveResult& finish(SolveResult& r) {
    r.stats = stats_;
    r.stats.grounded_actions = t_.actions.size();
    r.stats.grounded_facts = t_.fact_names.size();
    return r;
  }
  bool isGoal(const Word* s) const {
    for (int f : t_.goal.pos) if (!test(s, f)) return false;
    for (int f : t_.goal.neg) if (test(s, f)) return false;
    return true;
  }
  bool applicable(const GroundAction& a, const Word* s) const {
    for (int f : a.pre.pos) if (!test(s, f)) return false;
    for (int f : a.pre.neg) if (test(s, f)) return false;
    return true;
  }
  void applicableActions(const Word* s, std::vector<int>& out) const {
    out.clear();
    for (int a : always_) if (applicable(t_.actions[a], s)) out.push_back(a);
    const std::size_t w = reg_.words();
    for (std::size_t i = 0; i < w; ++i) {
      Word bits = s[i];
      while (bits) {
        const int b = __builtin_ctzll(bits);
        bits &= bits - 1;
        const int f = static_cast<int>(i * 64 + b);
        if (f >= static_cast<int>(by_fact_.size())) break;
        for (int a : by_fact_[f]) if (applicable(t_.actions[a], s)) out.push_back(a);
      }
    }
    std::sort(out.begin(), out.end());
  }
  // Successor of s by a; returns (id, new).
  std::pair<int, bool> successor(int sid, int a) {
    const Word* s = reg_.get(sid);
    std::copy(s, s + reg_.words(), tmp_.begin());
    const auto& ga = t_.actions[a];
    fire_.clear();
    for (std::size_t c = 0; c < ga.conditional.size(); ++c) {
      const auto& ce = ga.conditional[c];
      bool ok = true;
      for (int f : ce.condition.pos) if (!test(s, f)) { ok = false; break; }
      if (ok) for (int f : ce.condition.neg) if (test(s, f)) { ok = false; break; }
      if (ok) fire_.push_back(static_cast<int>(c));
    }
    for (int f : ga.del) clr(tmp_.data(), f);
    for (int c : fire_) for (int f : ga.conditional[c].del) clr(tmp_.data(), f);
    for (int f : ga.add) set(tmp_.data(), f);
    for (int c : fire_) for (int f : ga.conditional[c].add) set(tmp_.data(), f);
    auto res = reg_.insert(tmp_.data());
    ++stats_.generated;
    if (res.second) {
      parent_.push_back(sid);
      via_.push_back(a);
      g_.push_back(g_[sid] + 1);
    }
    return res;
  }
  std::vector<int> fire_;

  // Applies `a` to the state in `w` (conditions evaluated on the state before).
  void applyTo(std::vector<Word>& w, int a) {
    const auto& ga = t_.actions[a];
    fire_.clear();
    for (std::size_t c = 0; c < ga.conditional.size(); ++c) {
      const auto& ce = ga.conditional[c];
      bool ok = true;
      for (int f : ce.condition.pos) if (!test(w.data(), f)) { ok = false; break; }
      if (ok) for (int f : ce.condition.neg) if (test(w.data(), f)) { ok = false; break; }
      if (ok) fire_.push_back(static_cast<int>(c));
    }
    for (int f : ga.del) clr(w.data(), f);
    for (int c : fire_) for (int f : ga.conditional[c].del) clr(w.data(), f);
    for (int f : ga.add) set(w.data(), f);
    for (int c : fire_) for (int f : ga.conditional[c].add) set(w.data(), f);
  }
  // Action elimination (Nakhost & Mueller 2010): drop step i together with the later steps
  // that become inapplicable without it, when the rest still reaches the goal; repeat.
  std::vector<int> eliminateRedundant(const std::vector<int>& init, std::vector<int> plan) {
    std::vector<Word> s0(reg_.words(), 0);
    for (int f : init) set(s0.data(), f);
    bool changed = true;
    while (changed && Clock::now() < deadline_) {
      changed = false;
      std::vector<Word> prefix = s0;  // state before step i
      for (std::size_t i = 0; i < plan.size(); ++i) {
        std::vector<Word> w = prefix;
        std::vector<char> keep(plan.size(), 1);
        keep[i] = 0;
        for (std::size_t j = i + 1; j < plan.size(); ++j) {
          if (applicable(t_.actions[plan[j]], w.data())) applyTo(w, plan[j]);
          else keep[j] = 0;
        }
        if (isGoal(w.data())) {
          std::vector<int> shorter;
          for (std::size_t j = 0; j < plan.size(); ++j)
            if (keep[j]) shorter.push_back(plan[j]);
          plan.swap(shorter);
          changed = true;
          --i;  // re-examine the step now at position i (prefix is unchanged)
          continue;
        }
        applyTo(prefix, plan[i]);
      }
    }
    return plan;
  }

  bool outOfBudget(SolveResult& r) {
    if (Clock::now() > deadline_) {
      r.status = SolveStatus::Timeout;
      r.message = "no plan within the time budget of " + std::to_string(c_.timeout_s) + " s";
      return true;
    }
    const std::size_t bytes = reg_.bytes() + parent_.capacity() * 12 + extra_bytes_;
    if (bytes > c_.memory_limit_mb * 1024ull * 1024ull) {
      r.status = SolveStatus::OutOfMemory;
      r.message = "the search exceeded its memory budget of " + std::to_string(c_.memory_limit_mb) + " MiB";
      return true;
    }
    return false;
  }
  std::size_t extra_bytes_ = 0;

  // Enforced hill-climbing with helpful actions from `start` until `heur`'s current goal holds
  // (h = 0), appending the actions to `path`. With `agd`, FF's added-goal deletion: a
  // successor whose relaxed plan deletes a goal fact the last action has just achieved is
  // dropped. A breadth-first step that finds no better state over helpful actions is
  // repeated once over all applicable actions. Returns the reached state or -1 (stuck, or a
  // budget ran out: r.status says which).
  int ehc(int start, SolveResult& r, Heuristic& heur, const std::vector<int>& goal_facts, bool agd,
          std::vector<int>& path) {
    int cur = start;
    std::vector<int> helpful, acts, added;
    int hcur = heur.hff(reg_.get(cur), &helpful);
    ++stats_.evaluated;
    if (hcur >= kInf) return -1;
    struct Node { int state; int parent; int action; };
    std::vector<Node> nodes;
    std::vector<std::vector<int>> node_helpful;
    bool full = false;  // this step searches every applicable action (helpful ones failed)
    std::vector<int> cur_helpful;
    while (hcur > 0) {
      // Breadth-first search from cur over helpful successors for a state with smaller h.
      // When the helpful actions lead nowhere, the step is repeated once over all actions.
      if (!full) cur_helpful = helpful;
      nodes.assign(1, Node{cur, -1, -1});
      node_helpful.clear();
      if (full) { std::vector<int> all; applicableActions(reg_.get(cur), all); node_helpful.push_back(std::move(all)); }
      else node_helpful.push_back(std::move(helpful));
      ++visit_stamp_;
      auto seen = [&](int st) {
        if (static_cast<std::size_t>(st) >= visit_.size()) visit_.resize(reg_.size() + 1024, 0);
        return visit_[st] == visit_stamp_;
      };
      auto mark = [&](int st) { seen(st); visit_[st] = visit_stamp_; };
      mark(cur);
      int found = -1, hfound = 0;
      std::vector<int> found_helpful;
      for (std::size_t qi = 0; qi < nodes.size() && found < 0; ++qi) {
        // A plateau this wide is searched better by the complete best-first search.
        if (c_.ehc_plateau_limit > 0 && qi >= c_.ehc_plateau_limit) return -1;
        ++stats_.expanded;
        if (outOfBudget(r)) return -1;
        const int s = nodes[qi].state;
        std::vector<int> hs = std::move(node_helpful[qi]);
        for (int a : hs) {
          auto [child, fresh] = successor(s, a);
          (void)fresh;
          if (seen(child)) continue;
          mark(child);
          if (agd) {
            added.clear();
            const Word* ps = reg_.get(s);
            const Word* cs = reg_.get(child);
            for (int g : goal_facts)
              if (test(cs, g) && !test(ps, g)) added.push_back(g);
            heur.protectFacts(added);
          }
          std::vector<int> ch;
          const int hc = heur.hff(reg_.get(child), &ch);
          if (full && hc < kInf) applicableActions(reg_.get(child), ch);
          ++stats_.evaluated;
          if ((stats_.evaluated & 15) == 0 && outOfBudget(r)) return -1;
          if (hc >= kInf) continue;
          nodes.push_back({child, static_cast<int>(qi), a});
          if (hc < hcur) {
            found = static_cast<int>(nodes.size()) - 1;
            hfound = hc;
            found_helpful = std::move(ch);
            break;
          }
          node_helpful.push_back(std::move(ch));
        }
      }
      if (found < 0) {
        if (full) return -1;
        full = true;
        helpful = cur_helpful;
        continue;
      }
      if (full) {  // back to helpful actions: the found state's helpful set
        full = false;
        heur.hff(reg_.get(nodes[found].state), &found_helpful);
        ++stats_.evaluated;
      }
      acts.clear();
      for (int n = found; nodes[n].parent >= 0; n = nodes[n].parent) acts.push_back(nodes[n].action);
      std::reverse(acts.begin(), acts.end());
      path.insert(path.end(), acts.begin(), acts.end());
      cur = nodes[found].state;
      hcur = hfound;
      helpful = std::move(found_helpful);
    }
    return cur;
  }
  std::vector<int> visit_;
  int visit_stamp_ = 0;

  std::vector<int> t_op_action_;

  // Pairs of fluent facts that are never true together in a reachable state, by the h^2
  // fixpoint (Haslum & Geffner 2000) over the ground actions (negative preconditions
  // ignored, conditional effects taken as possible adds: an over-approximation of the
  // reachable pairs, so every pair reported is a true mutex). Row-major bit matrix
  // (bit q of row p set: p and q are mutex); empty when the task is too large for the
  // fixpoint to pay (more than 8000 facts or ~5e7 pair updates per sweep) or the deadline
  // passes.
  std::vector<Word> mutexPairs(const std::vector<int>& init) {
    const int nf = static_cast<int>(t_.fact_names.size());
    const std::size_t mw = (static_cast<std::size_t>(nf) + 63) / 64;
    double work = 0;
    for (const auto& a : t_.actions) {
      std::size_t adds = a.add.size();
      for (const auto& c : a.conditional) adds += c.add.size();
      work += static_cast<double>(adds) * nf * (1 + a.pre.pos.size());
    }
    if (nf == 0 || nf > 8000 || work > 5e7) return {};  // 8000 facts: two 8 MB bit matrices
    std::vector<Word> reach(static_cast<std::size_t>(nf) * mw, 0);  // reachable pairs (p, q), p == q: p reachable
    auto pr = [&](int p, int q) { return test(&reach[static_cast<std::size_t>(p) * mw], q); };
    bool changed = false;
    auto addPair = [&](int p, int q) {
      if (!pr(p, q)) { set(&reach[static_cast<std::size_t>(p) * mw], q); set(&reach[static_cast<std::size_t>(q) * mw], p); changed = true; }
    };
    for (int p : init) for (int q : init) addPair(p, q);
    std::vector<int> adds, dels;
    std::vector<char> is_add(nf, 0), is_del(nf, 0);
    do {
      changed = false;
      if (Clock::now() > deadline_) return {};
      for (const auto& a : t_.actions) {
        const auto& pre = a.pre.pos;
        bool ok = true;
        for (std::size_t i = 0; i < pre.size() && ok; ++i)
          for (std::size_t j = i; j < pre.size() && ok; ++j) ok = pr(pre[i], pre[j]);
        if (!ok) continue;
        adds = a.add;
        for (const auto& c : a.conditional) adds.insert(adds.end(), c.add.begin(), c.add.end());
        dels = a.del;
        for (int f : adds) is_add[f] = 1;
        for (int f : dels) is_del[f] = 1;
        for (int p : adds) {
          for (int q : adds) addPair(p, q);
          // q survives the action and was reachable with every precondition.
          for (int q = 0; q < nf; ++q) {
            if (is_del[q] || is_add[q] || pr(p, q)) continue;
            bool all = true;
            for (int r : pre) if (!pr(q, r)) { all = false; break; }
            if (all && pr(q, q)) addPair(p, q);
          }
        }
        for (int f : adds) is_add[f] = 0;
        for (int f : dels) is_del[f] = 0;
      }
    } while (changed);
    std::vector<Word> mutex(reach.size(), 0);
    for (int p = 0; p < nf; ++p)
      if (pr(p, p))
        for (int q = 0; q < nf; ++q)
          if (pr(q, q) && !pr(p, q)) set(&mutex[static_cast<std::size_t>(p) * mw], q);
    return mutex;
  }

  // FF's goal agenda (Koehler & Hoffmann 2000): goal A is ordered before goal B when A is
  // unreachable, with relaxed reachability, from the facts that may hold when B has just
  // been achieved (all but False(B), see below, and the other goals) without deleting B. Entries are the
  // layers of the ordering graph's condensation (goals in one cycle share an entry). Empty
  // when the goal is not a conjunction of at least two facts, or nothing is ordered.
  std::vector<std::vector<int>> goalAgenda(const std::vector<int>& init) {
    std::vector<std::vector<int>> agenda;
    const std::vector<int>& G = t_.goal.pos;
    const int ng = static_cast<int>(G.size());
    if (!t_.goal.neg.empty() || ng < 2 || ng > 512) return agenda;
    const int nf = static_cast<int>(t_.fact_names.size());
    const int na = static_cast<int>(t_.actions.size());
    // Relaxed operators (positive preconditions only: optimistic, so fewer orderings).
    struct Op { const std::vector<int>* pre; const std::vector<int>* cpre; const std::vector<int>* add;
                const std::vector<int>* del; const std::vector<int>* cdel; };
    std::vector<Op> ops;
    t_op_action_.clear();
    for (int a = 0; a < na; ++a) {
      const auto& ga = t_.actions[a];
      ops.push_back({&ga.pre.pos, nullptr, &ga.add, &ga.del, nullptr});
      t_op_action_.push_back(a);
      for (const auto& ce : ga.conditional) {
        ops.push_back({&ga.pre.pos, &ce.condition.pos, &ce.add, &ga.del, &ce.del});
        t_op_action_.push_back(a);
      }
    }
    const int no = static_cast<int>(ops.size());
    std::vector<std::vector<int>> pre_of(nf);
    std::vector<int> npre(no, 0), no_pre;
    for (int o = 0; o < no; ++o) {
      std::vector<int> p = *ops[o].pre;
      if (ops[o].cpre) p.insert(p.end(), ops[o].cpre->begin(), ops[o].cpre->end());
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
      for (int f : p) pre_of[f].push_back(o);
      npre[o] = static_cast<int>(p.size());
      if (p.empty()) no_pre.push_back(o);
    }
    auto has = [](const std::vector<int>* v, int f) { return v && std::find(v->begin(), v->end(), f) != v->end(); };
    // Achievers and deleters of each goal.
    std::vector<int> goal_slot(nf, -1);
    for (int i = 0; i < ng; ++i) goal_slot[G[i]] = i;
    std::vector<std::vector<int>> achievers(ng), deleters(ng);
    for (int o = 0; o < no; ++o) {
      for (int f : *ops[o].add) if (goal_slot[f] >= 0) achievers[goal_slot[f]].push_back(o);
      for (int f : *ops[o].del) if (goal_slot[f] >= 0) deleters[goal_slot[f]].push_back(o);
      if (ops[o].cdel) for (int f : *ops[o].cdel) if (goal_slot[f] >= 0) deleters[goal_slot[f]].push_back(o);
    }
    std::vector<int> deletes_b(no, -1);
    double explore_cost = nf, spent = 0;
    for (int o = 0; o < no; ++o) explore_cost += npre[o] + static_cast<double>(ops[o].add->size()) + 1;
    const std::vector<Word> mutex = mutexPairs(init);
    const std::size_t mw = (static_cast<std::size_t>(nf) + 63) / 64;
    auto mutexWith = [&](int p, int q) { return !mutex.empty() && test(&mutex[static_cast<std::size_t>(p) * mw], q); };
    std::vector<std::vector<char>> before(ng, std::vector<char>(ng, 0));  // before[a][b]: A before B
    std::vector<char> reached(nf), in_false(nf);
    std::vector<int> counter(no), queue;
    bool any = false;
    for (int bi = 0; bi < ng; ++bi) {
      if (Clock::now() > deadline_) return {};
      const int B = G[bi];
      // False(B): facts false in every state an achiever of B has just produced: deleted by
      // it, or mutex with a fact it adds, or mutex with a precondition and not added.
      std::fill(in_false.begin(), in_false.end(), 0);
      bool first = true;
      std::vector<int> fset;
      for (int o : deleters[bi]) deletes_b[o] = bi;
      for (int o : achievers[bi]) {
        std::vector<int> d = *ops[o].del;
        if (ops[o].cdel) d.insert(d.end(), ops[o].cdel->begin(), ops[o].cdel->end());
        if (!mutex.empty()) {
          std::vector<int> pre = *ops[o].pre;
          if (ops[o].cpre) pre.insert(pre.end(), ops[o].cpre->begin(), ops[o].cpre->end());
          const auto& ga = t_.actions[t_op_action_[o]];
          for (int q = 0; q < nf; ++q) {
            bool f = false;
            for (int p : *ops[o].add) if (mutexWith(p, q)) { f = true; break; }
            if (!f && !has(ops[o].add, q) && !has(&ga.add, q))
              for (int p : pre) if (mutexWith(p, q)) { f = true; break; }
            if (f) d.push_back(q);
          }
        }
        std::sort(d.begin(), d.end());
        d.erase(std::unique(d.begin(), d.end()), d.end());
        if (first) { fset = d; first = false; }
        else {
          std::vector<int> x;
          std::set_intersection(fset.begin(), fset.end(), d.begin(), d.end(), std::back_inserter(x));
          fset.swap(x);
        }
        if (fset.empty()) break;
      }
      for (int f : fset) if (f != B) in_false[f] = 1;
      // Relaxed exploration from every fact but False(B) and the other goals, without deleting B.
      for (int g : G) if (g != B) in_false[g] = 1;
      // Cheap first test: a goal with an achiever that keeps B and needs only start facts is
      // reachable; the fixpoint runs only when some goal fails it.
      bool all_quick = true;
      for (int ai = 0; ai < ng && all_quick; ++ai) {
        if (ai == bi) continue;
        bool quick = false;
        for (int o : achievers[ai]) {
          if (deletes_b[o] == bi) continue;
          bool ok = true;
          for (int p : *ops[o].pre) if (in_false[p]) { ok = false; break; }
          if (ok && ops[o].cpre) for (int p : *ops[o].cpre) if (in_false[p]) { ok = false; break; }
          if (ok) { quick = true; break; }
        }
        all_quick = quick;
      }
      if (all_quick) continue;
      // Work guard: at most ~1e8 operator visits for the whole agenda (else no agenda).
      spent += explore_cost;
      if (spent > 1e8) return {};
      std::fill(reached.begin(), reached.end(), 0);
      std::copy(npre.begin(), npre.end(), counter.begin());
      queue.clear();
      int goals_open = ng;  // stops as soon as every goal is reached (no ordering for B)
      auto reach = [&](int f) {
        if (!reached[f]) { reached[f] = 1; queue.push_back(f); if (goal_slot[f] >= 0) --goals_open; }
      };
      for (int f = 0; f < nf; ++f) if (!in_false[f]) reach(f);
      reach(B);
      std::vector<int> fire = no_pre;
      std::size_t qi = 0;
      while (goals_open > 0) {
        for (int o : fire) {
          if (deletes_b[o] == bi) continue;
          for (int f : *ops[o].add) reach(f);
        }
        fire.clear();
        if (qi >= queue.size()) break;
        for (; qi < queue.size(); ++qi)
          for (int o : pre_of[queue[qi]])
            if (--counter[o] == 0) fire.push_back(o);
        if (fire.empty()) break;
      }
      for (int ai = 0; ai < ng; ++ai)
        if (ai != bi && !reached[G[ai]]) { before[ai][bi] = 1; any = true; }
    }
    if (!any) return agenda;
    // Transitive closure, then layers: an entry's depth is the longest chain of goals strictly
    // ordered before it (goals on a cycle are in one entry).
    for (int k = 0; k < ng; ++k)
      for (int i = 0; i < ng; ++i)
        if (before[i][k])
          for (int j = 0; j < ng; ++j)
            if (before[k][j]) before[i][j] = 1;
    std::vector<int> depth(ng, 0);
    // strict(i, j): i before j and not j before i. Depth by repeated relaxation (a DAG on
    // the condensation, at most ng rounds).
    for (int round = 0; round < ng; ++round) {
      bool changed = false;
      for (int j = 0; j < ng; ++j)
        for (int i = 0; i < ng; ++i)
          if (before[i][j] && !before[j][i] && depth[j] < depth[i] + 1) { depth[j] = depth[i] + 1; changed = true; }
      if (!changed) break;
    }
    const int top = *std::max_element(depth.begin(), depth.end());
    if (top == 0) return agenda;
    agenda.assign(top + 1, {});
    for (int i = 0; i < ng; ++i) agenda[depth[i]].push_back(G[i]);
    agenda.erase(std::remove_if(agenda.begin(), agenda.end(), [](const std::vector<int>& e) { return e.empty(); }),
                 agenda.end());
    return agenda;
  }

  // Best-first search on hFF: greedy (weight 0: key h) or, as FF's complete fallback, weighted
  // (key g + weight * h). Ties: smaller h, then insertion order.
  int gbfs(int root, int h0, SolveResult& r, int weight) {
    using Entry = std::tuple<long, int, std::uint64_t, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    std::uint64_t order = 0;
    std::vector<char> closed(reg_.size(), 0);
    std::vector<char> queued(reg_.size() + 1024, 0);
    queued[root] = 1;
    h0 = hb_.hff(reg_.get(root), nullptr);
    auto key = [&](int s, int h) { return weight > 0 ? static_cast<long>(g_[s]) + static_cast<long>(weight) * h : h; };
    open.push({key(root, h0), h0, order++, root});
    std::vector<int> acts, helpful;
    while (!open.empty()) {
      auto [k, h, ord, s] = open.top();
      open.pop();
      (void)k; (void)h; (void)ord;
      if (static_cast<std::size_t>(s) >= closed.size()) closed.resize(reg_.size() + 1024, 0);
      if (closed[s]) continue;
      closed[s] = 1;
      if (isGoal(reg_.get(s))) return s;
      ++stats_.expanded;
      extra_bytes_ = open.size() * sizeof(Entry);
      if (outOfBudget(r)) return -1;
      applicableActions(reg_.get(s), acts);
      for (int a : acts) {
        auto [child, fresh] = successor(s, a);
        (void)fresh;
        if (static_cast<std::size_t>(child) >= queued.size()) queued.resize(reg_.size() + 1024, 0);
        if (queued[child]) continue;
        queued[child] = 1;
        const int hc = hb_.hff(reg_.get(child), nullptr);
        ++stats_.evaluated;
        if ((stats_.evaluated & 15) == 0 && outOfBudget(r)) return -1;
        if (hc >= kInf) continue;
        open.push({key(child, hc), hc, order++, child});
      }
    }
    r.status = SolveStatus::Unsolvable;
    r.message = "the complete search exhausted the reachable state space";
    return -1;
  }

  int astar(int root, SolveResult& r) {
    const bool blind = c_.astar_heuristic == "blind";
    auto H = [&](int s) {
      ++stats_.evaluated;
      if (blind) return isGoal(reg_.get(s)) ? 0 : 1;
      return h_.hmax(reg_.get(s));
    };
    using Entry = std::tuple<int, int, std::uint64_t, int>;  // f, h, order, state
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    std::uint64_t order = 0;
    std::vector<int> hval(1, H(root));
    std::vector<char> closed(1, 0);
    if (hval[0] >= kInf) {
      r.status = SolveStatus::Unsolvable;
      r.message = "the goal is not reachable even when delete effects are ignored";
      return -1;
    }
    open.push({hval[0], hval[0], order++, root});
    std::vector<int> acts;
    while (!open.empty()) {
      auto [f, h, ord, s] = open.top();
      open.pop();
      (void)ord;
      if (closed[s] || f != g_[s] + h) continue;
      closed[s] = 1;
      if (isGoal(reg_.get(s))) return s;
      ++stats_.expanded;
      extra_bytes_ = open.size() * sizeof(Entry) + hval.size() * 5;
      if (outOfBudget(r)) return -1;
      applicableActions(reg_.get(s), acts);
      for (int a : acts) {
        const int gs = g_[s];
        auto [child, fresh] = successor(s, a);
        if (fresh) {
          hval.push_back(H(child));
          closed.push_back(0);
        } else if (gs + 1 < g_[child]) {
          g_[child] = gs + 1;
          parent_[child] = s;
          via_[child] = a;
          closed[child] = 0;
        } else {
          continue;
        }
        if (hval[child] >= kInf) continue;
        open.push({g_[child] + hval[child], hval[child], order++, child});
      }
    }
    r.status = SolveStatus::Unsolvable;
    r.message = "A* exhausted the reachable state space";
    return -1;
  }
};

}  // namespace

SolveResult searchGrounded(const GroundTaskData& task, const std::vector<int>& init, const SearchConfig& config,
                           Clock::time_point start) {
  if (config.planner != "ff" && config.planner != "gbfs" && config.planner != "astar")
    throw Error("unknown planner '" + config.planner + "' (expected ff, gbfs, astar or external)");
  if (config.planner == "astar" && config.astar_heuristic != "hmax" && config.astar_heuristic != "blind")
    throw Error("unknown A* heuristic '" + config.astar_heuristic + "' (expected hmax or blind)");
  const auto t0 = Clock::now();
  SolveResult r;
  if (task.goal_impossible) {
    r.status = SolveStatus::Unsolvable;
    r.message = "the goal is false in every reachable state (grounding)";
    r.stats.grounded_actions = task.actions.size();
    r.stats.grounded_facts = task.fact_names.size();
  } else {
    Searcher s(task, config, start);
    r = s.run(init);
  }
  r.stats.search_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace octoclear::pddl

// The goal agenda: goal orderings by relaxed reachability, then their layers.
#include "goal_agenda.h"

#include <algorithm>
#include <iterator>

#include "h2_mutexes.h"

namespace octoclear::pddl {
namespace {

// A relaxed operator of the ordering test: an action's unconditional part, or one of its
// conditional effects (with the action's precondition and deletes).
struct AgendaOp {
  const std::vector<int>* pre;
  const std::vector<int>* cpre;  // the effect condition's positive facts, or null
  const std::vector<int>* add;
  const std::vector<int>* del;
  const std::vector<int>* cdel;  // the conditional effect's deletes, or null
  int action;
};

bool has(const std::vector<int>* v, int f) { return v && std::find(v->begin(), v->end(), f) != v->end(); }

// Decides for every pair of goals (A, B) whether A must be achieved before B.
class GoalOrdering {
 public:
  GoalOrdering(const GroundTaskData& task, const std::vector<int>& init, Clock::time_point deadline)
      : t_(task), G_(task.goal.pos), deadline_(deadline) {
    ng_ = static_cast<int>(G_.size());
    nf_ = static_cast<int>(t_.fact_names.size());
    buildOperators();
    mutex_ = h2MutexPairs(t_, init, deadline_);
    mw_ = (static_cast<std::size_t>(nf_) + 63) / 64;
  }

  // Fills before[a][b] (A before B); false when the deadline or the work guard stopped it.
  bool order(std::vector<std::vector<char>>& before, bool& any) {
    before.assign(ng_, std::vector<char>(ng_, 0));
    any = false;
    reached_.assign(nf_, 0);
    in_false_.assign(nf_, 0);
    counter_.assign(ops_.size(), 0);
    for (int bi = 0; bi < ng_; ++bi) {
      if (Clock::now() > deadline_) return false;
      markFalseSet(bi);
      if (allQuicklyReachable(bi)) continue;
      // Work guard: at most ~1e8 operator visits for the whole agenda (else no agenda).
      spent_ += explore_cost_;
      if (spent_ > 1e8) return false;
      exploreWithout(bi);
      for (int ai = 0; ai < ng_; ++ai)
        if (ai != bi && !reached_[G_[ai]]) { before[ai][bi] = 1; any = true; }
    }
    return true;
  }

 private:
  const GroundTaskData& t_;
  const std::vector<int>& G_;
  Clock::time_point deadline_;
  int ng_ = 0, nf_ = 0;
  std::vector<AgendaOp> ops_;
  std::vector<std::vector<int>> pre_of_, achievers_, deleters_;
  std::vector<int> npre_, no_pre_, goal_slot_, deletes_b_;
  double explore_cost_ = 0, spent_ = 0;
  std::vector<Word> mutex_;
  std::size_t mw_ = 0;
  std::vector<char> reached_, in_false_;
  std::vector<int> counter_, queue_;

  bool mutexWith(int p, int q) const {
    return !mutex_.empty() && test(&mutex_[static_cast<std::size_t>(p) * mw_], q);
  }

  // Relaxed operators (positive preconditions only: optimistic, so fewer orderings), their
  // precondition index, and the achievers and deleters of each goal.
  void buildOperators() {
    const int na = static_cast<int>(t_.actions.size());
    for (int a = 0; a < na; ++a) {
      const auto& ga = t_.actions[a];
      ops_.push_back({&ga.pre.pos, nullptr, &ga.add, &ga.del, nullptr, a});
      for (const auto& ce : ga.conditional) ops_.push_back({&ga.pre.pos, &ce.condition.pos, &ce.add, &ga.del, &ce.del, a});
    }
    const int no = static_cast<int>(ops_.size());
    pre_of_.assign(nf_, {});
    npre_.assign(no, 0);
    for (int o = 0; o < no; ++o) {
      std::vector<int> p = *ops_[o].pre;
      if (ops_[o].cpre) p.insert(p.end(), ops_[o].cpre->begin(), ops_[o].cpre->end());
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
      for (int f : p) pre_of_[f].push_back(o);
      npre_[o] = static_cast<int>(p.size());
      if (p.empty()) no_pre_.push_back(o);
    }
    goal_slot_.assign(nf_, -1);
    for (int i = 0; i < ng_; ++i) goal_slot_[G_[i]] = i;
    achievers_.assign(ng_, {});
    deleters_.assign(ng_, {});
    for (int o = 0; o < no; ++o) {
      for (int f : *ops_[o].add) if (goal_slot_[f] >= 0) achievers_[goal_slot_[f]].push_back(o);
      for (int f : *ops_[o].del) if (goal_slot_[f] >= 0) deleters_[goal_slot_[f]].push_back(o);
      if (ops_[o].cdel) for (int f : *ops_[o].cdel) if (goal_slot_[f] >= 0) deleters_[goal_slot_[f]].push_back(o);
    }
    deletes_b_.assign(no, -1);
    explore_cost_ = nf_;
    for (int o = 0; o < no; ++o) explore_cost_ += npre_[o] + static_cast<double>(ops_[o].add->size()) + 1;
  }

  // What achiever o of a goal leaves false: its deletes, the facts mutex with a fact it
  // adds, and the facts mutex with a precondition that it does not add; sorted.
  std::vector<int> leftFalse(int o) const {
    std::vector<int> d = *ops_[o].del;
    if (ops_[o].cdel) d.insert(d.end(), ops_[o].cdel->begin(), ops_[o].cdel->end());
    if (!mutex_.empty()) {
      std::vector<int> pre = *ops_[o].pre;
      if (ops_[o].cpre) pre.insert(pre.end(), ops_[o].cpre->begin(), ops_[o].cpre->end());
      const auto& ga = t_.actions[ops_[o].action];
      for (int q = 0; q < nf_; ++q) {
        bool f = false;
        for (int p : *ops_[o].add) if (mutexWith(p, q)) { f = true; break; }
        if (!f && !has(ops_[o].add, q) && !has(&ga.add, q))
          for (int p : pre) if (mutexWith(p, q)) { f = true; break; }
        if (f) d.push_back(q);
      }
    }
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    return d;
  }

  // in_false_: False(B) (facts false in every state an achiever of B has just produced)
  // and the other goals. Also marks the deleters of B.
  void markFalseSet(int bi) {
    const int B = G_[bi];
    std::fill(in_false_.begin(), in_false_.end(), 0);
    bool first = true;
    std::vector<int> fset;
    for (int o : deleters_[bi]) deletes_b_[o] = bi;
    for (int o : achievers_[bi]) {
      std::vector<int> d = leftFalse(o);
      if (first) { fset = d; first = false; }
      else {
        std::vector<int> x;
        std::set_intersection(fset.begin(), fset.end(), d.begin(), d.end(), std::back_inserter(x));
        fset.swap(x);
      }
      if (fset.empty()) break;
    }
    for (int f : fset) if (f != B) in_false_[f] = 1;
    for (int g : G_) if (g != B) in_false_[g] = 1;
  }

  // Cheap first test: a goal with an achiever that keeps B and needs only start facts is
  // reachable; the fixpoint runs only when some goal fails it.
  bool allQuicklyReachable(int bi) const {
    for (int ai = 0; ai < ng_; ++ai) {
      if (ai == bi) continue;
      bool quick = false;
      for (int o : achievers_[ai]) {
        if (deletes_b_[o] == bi) continue;
        bool ok = true;
        for (int p : *ops_[o].pre) if (in_false_[p]) { ok = false; break; }
        if (ok && ops_[o].cpre) for (int p : *ops_[o].cpre) if (in_false_[p]) { ok = false; break; }
        if (ok) { quick = true; break; }
      }
      if (!quick) return false;
    }
    return true;
  }

  // Relaxed exploration from every fact but in_false_ (and B), without the operators that
  // delete B, into reached_; stops as soon as every goal is reached.
  void exploreWithout(int bi) {
    std::fill(reached_.begin(), reached_.end(), 0);
    std::copy(npre_.begin(), npre_.end(), counter_.begin());
    queue_.clear();
    int goals_open = ng_;
    auto reach = [&](int f) {
      if (!reached_[f]) { reached_[f] = 1; queue_.push_back(f); if (goal_slot_[f] >= 0) --goals_open; }
    };
    for (int f = 0; f < nf_; ++f) if (!in_false_[f]) reach(f);
    reach(G_[bi]);
    std::vector<int> fire = no_pre_;
    std::size_t qi = 0;
    while (goals_open > 0) {
      for (int o : fire) {
        if (deletes_b_[o] == bi) continue;
        for (int f : *ops_[o].add) reach(f);
      }
      fire.clear();
      if (qi >= queue_.size()) break;
      for (; qi < queue_.size(); ++qi)
        for (int o : pre_of_[queue_[qi]])
          if (--counter_[o] == 0) fire.push_back(o);
      if (fire.empty()) break;
    }
  }
};

// The agenda entries from the ordering: transitive closure, then an entry's depth is the
// longest chain of goals strictly ordered before it (goals on a cycle are in one entry).
std::vector<std::vector<int>> layers(std::vector<std::vector<char>>& before, const std::vector<int>& G) {
  const int ng = static_cast<int>(G.size());
  std::vector<std::vector<int>> agenda;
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

}  // namespace

std::vector<std::vector<int>> goalAgenda(const GroundTaskData& task, const std::vector<int>& init,
                                         Clock::time_point deadline) {
  const int ng = static_cast<int>(task.goal.pos.size());
  if (!task.goal.neg.empty() || ng < 2 || ng > 512) return {};
  GoalOrdering ordering(task, init, deadline);
  std::vector<std::vector<char>> before;
  bool any = false;
  if (!ordering.order(before, any) || !any) return {};
  return layers(before, task.goal.pos);
}

}  // namespace octoclear::pddl

// The h^2 reachable-pairs fixpoint and the mutex matrix it implies.
#include "h2_mutexes.h"

namespace octoclear::pddl {

std::vector<Word> h2MutexPairs(const GroundTaskData& task, const std::vector<int>& init, Clock::time_point deadline) {
  const int nf = static_cast<int>(task.fact_names.size());
  const std::size_t mw = (static_cast<std::size_t>(nf) + 63) / 64;
  double work = 0;
  for (const auto& a : task.actions) {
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
    if (Clock::now() > deadline) return {};
    for (const auto& a : task.actions) {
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

}  // namespace octoclear::pddl

// Grounding by relaxed reachability: a semi-naive fixpoint binds action parameters through
// the positive atoms of each precondition's top-level conjunction; the rest of the
// precondition (quantifiers, disjunctions, static negations, equality) filters the bindings;
// finally every binding's precondition and effect conditions are instantiated, simplified
// with the static facts and the reachable set, and put into DNF.
#include <algorithm>
#include <cstring>
#include <deque>
#include <functional>
#include <map>

#include "ground_data.h"
#include "octoclear/world_model/error.h"

namespace octoclear::pddl {

std::string atomKey(const std::string& pred, const std::vector<std::string>& args) {
  std::string s = "(" + pred;
  for (const auto& a : args) s += " " + a;
  return s + ")";
}

namespace {

using Clock = std::chrono::steady_clock;

// Lifted formula in negation normal form.
struct LF {
  enum Kind { True, False, Lit, Eq, And, Or, Forall, Exists } kind = True;
  bool neg = false;
  int pred = -1;
  std::vector<int> args;  // >= 0 object, < 0 variable slot -(s+1)
  std::vector<LF> kids;
  std::vector<int> qslots;
  std::vector<std::vector<int>> qdomains;
};

// Ground formula.
struct GF {
  enum Kind { True, False, Lit, And, Or } kind = True;
  int lit = 0;  // fact*2 + neg
  std::vector<GF> kids;
};

// A flattened lifted effect literal.
struct LEff {
  std::vector<int> qslots;
  std::vector<std::vector<int>> qdomains;
  LF cond;  // True when unconditional
  bool add = true;
  int pred = -1;
  std::vector<int> args;
};

struct Schema {
  const ActionSchema* src = nullptr;
  int nparams = 0;
  int nslots = 0;
  std::vector<std::vector<int>> param_domains;
  LF pre;
  std::vector<LEff> effs;
  std::vector<std::pair<int, std::vector<int>>> join;  // positive top-level atoms
};

class Grounder {
 public:
  Grounder(const Domain& d, const Problem& p, const GroundingOptions& o, Clock::time_point deadline,
           std::size_t memory_limit_bytes)
      : d_(d), p_(p), objs_(d, p), deadline_(deadline), memory_limit_bytes_(memory_limit_bytes) {
    for (const auto& pr : d.predicates) {
      pred_index_[pr.name] = static_cast<int>(pred_names_.size());
      pred_names_.push_back(pr.name);
      pred_decl_.push_back(&pr);
    }
    fluent_.assign(pred_names_.size(), false);
    std::function<void(const Effect&)> mark = [&](const Effect& e) {
      if (e.kind == EffectKind::Add || e.kind == EffectKind::Delete) fluent_[pred_index_.at(e.atom.predicate)] = true;
      for (const auto& c : e.children) mark(c);
    };
    for (const auto& a : d.actions) mark(a.effect);
    for (const auto& v : o.varying_predicates) {
      auto it = pred_index_.find(v);
      if (it == pred_index_.end()) throw Error("grounding option varying_predicates: predicate '" + v + "' is not declared in domain '" + d.name + "'");
      fluent_[it->second] = true;
      varying_.push_back(it->second);
    }
    by_pred_.assign(pred_names_.size(), {});
    index_.assign(pred_names_.size(), {});
    for (std::size_t i = 0; i < pred_names_.size(); ++i)
      index_[i].assign(pred_decl_[i]->parameters.size(), std::vector<std::vector<int>>(objs_.objects().size()));
  }

  /// Grounds; a budget that runs out mid-way gives a result with timed_out or out_of_memory.
  GroundTaskData run() {
    try {
      return runUnbounded();
    } catch (const BudgetHit& hit) {
      GroundTaskData out;
      (hit.memory ? out.out_of_memory : out.timed_out) = true;
      return out;
    }
  }

 private:
  struct BudgetHit {
    bool memory = false;
  };
  // Called once per candidate binding: every 4096 calls compares the clock with the deadline
  // and the bytes held by bindings, atoms and ground actions with the memory budget.
  void checkBudget() {
    if ((++budget_ticks_ & 4095u) != 0) return;
    if (Clock::now() > deadline_) throw BudgetHit{false};
    if (memory_limit_bytes_ == 0) return;
    std::size_t bytes = atoms_.size() * 160;
    for (std::size_t s = 0; s < schemas_.size(); ++s) {
      const std::size_t per = 96 + 8 * static_cast<std::size_t>(schemas_[s].nparams);
      if (s < seen_bindings_.size()) bytes += seen_bindings_[s].size() * per;
      if (s < accepted_.size()) bytes += accepted_[s].size() * per;
    }
    bytes += ground_actions_ * 256;
    if (bytes > memory_limit_bytes_) throw BudgetHit{true};
  }

  GroundTaskData runUnbounded() {
    GroundTaskData out;
    for (const auto& a : d_.actions) schemas_.push_back(normalise(a));
    // Seed: initial atoms and all groundings of varying predicates.
    for (const auto& a : p_.init) addAtom(atomOf(a));
    for (int vp : varying_) {
      const auto& params = pred_decl_[vp]->parameters;
      std::vector<std::vector<int>> doms;
      for (const auto& prm : params) doms.push_back(objs_.ofTypes(prm.types));
      std::vector<int> args(params.size());
      std::function<void(std::size_t)> rec = [&](std::size_t i) {
        if (i == params.size()) { addAtom({vp, args}); return; }
        for (int o : doms[i]) { args[i] = o; rec(i + 1); }
      };
      rec(0);
    }
    seen_bindings_.assign(schemas_.size(), {});
    accepted_.assign(schemas_.size(), {});
    for (std::size_t s = 0; s < schemas_.size(); ++s)
      if (schemas_[s].join.empty()) {
        std::vector<int> bind(schemas_[s].nslots, -1);
        enumerateFree(s, bind);
      }
    std::size_t processed = 0;
    while (processed < atoms_.size()) {
      if ((processed & 255) == 0 && Clock::now() > deadline_) { out.timed_out = true; return out; }
      const int aid = static_cast<int>(processed++);
      const int pred = atoms_[aid].first;
      for (std::size_t s = 0; s < schemas_.size(); ++s) {
        const Schema& sc = schemas_[s];
        for (std::size_t j = 0; j < sc.join.size(); ++j) {
          if (sc.join[j].first != pred) continue;
          std::vector<int> bind(sc.nslots, -1);
          if (!unify(sc, sc.join[j].second, atoms_[aid].second, bind)) continue;
          std::vector<bool> done(sc.join.size(), false);
          done[j] = true;
          limit_ = aid;  // semi-naive: join only with atoms processed so far
          join(s, bind, done, 1);
        }
      }
    }
    if (Clock::now() > deadline_) { out.timed_out = true; return out; }
    // Fluent facts.
    fact_of_atom_.assign(atoms_.size(), -1);
    for (std::size_t a = 0; a < atoms_.size(); ++a) {
      const auto& [pred, args] = atoms_[a];
      std::vector<std::string> names;
      for (int o : args) names.push_back(objs_.objects()[o]);
      std::string key = atomKey(pred_names_[pred], names);
      if (fluent_[pred]) {
        fact_of_atom_[a] = static_cast<int>(out.fact_names.size());
        out.fact_index[key] = fact_of_atom_[a];
        out.fact_names.push_back(key);
      } else {
        out.static_true.insert(key);
      }
    }
    for (std::size_t i = 0; i < pred_names_.size(); ++i)
      if (!fluent_[i]) out.static_predicates.insert(pred_names_[i]);
    // Ground actions.
    for (std::size_t s = 0; s < schemas_.size(); ++s) {
      for (const auto& bind : accepted_[s]) {
        if (Clock::now() > deadline_) { out.timed_out = true; return out; }
        instantiateAction(schemas_[s], bind, out.actions);
        ground_actions_ = out.actions.size();
        checkBudget();
      }
    }
    // Initial state.
    for (const auto& a : p_.init) {
      auto at = atomOf(a);
      int id = findAtom(at);
      if (id >= 0 && fact_of_atom_[id] >= 0) out.init.push_back(fact_of_atom_[id]);
    }
    std::sort(out.init.begin(), out.init.end());
    out.init.erase(std::unique(out.init.begin(), out.init.end()), out.init.end());
    // Goal.
    std::map<std::string, int> scope;
    int nslots = 0;
    LF g = convert(p_.goal, false, scope, nslots);
    std::vector<int> bind(nslots, -1);
    GF gg = inst(g, bind, false);
    auto clauses = dnf(gg, "the goal");
    if (clauses.empty()) {
      out.goal_impossible = true;
    } else if (clauses.size() == 1) {
      split(clauses[0], out.goal);
    } else {
      const int gf = static_cast<int>(out.fact_names.size());
      out.fact_names.push_back("(__goal)");
      for (const auto& c : clauses) {
        GroundAction ga;
        ga.name = "__goal";
        split(c, ga.pre);
        ga.add.push_back(gf);
        out.actions.push_back(ga);
      }
      out.goal.pos.push_back(gf);
    }
    return out;
  }

  const Domain& d_;
  const Problem& p_;
  ObjectTable objs_;
  Clock::time_point deadline_;
  std::size_t memory_limit_bytes_ = 0;
  std::size_t budget_ticks_ = 0;
  std::size_t ground_actions_ = 0;
  std::map<std::string, int> pred_index_;
  std::vector<std::string> pred_names_;
  std::vector<const PredicateDecl*> pred_decl_;
  std::vector<bool> fluent_;
  std::vector<int> varying_;
  std::vector<Schema> schemas_;
  // Atoms (static and fluent) reached so far.
  std::vector<std::pair<int, std::vector<int>>> atoms_;
  std::vector<std::vector<int>> by_pred_;
  std::vector<std::vector<std::vector<std::vector<int>>>> index_;  // [pred][pos][obj] -> atoms
  std::vector<std::unordered_map<std::string, bool>> seen_bindings_;
  std::string binding_buf_;  // finalBinding's key into seen_bindings_, reused
  std::vector<std::vector<std::vector<int>>> accepted_;
  std::vector<int> fact_of_atom_;
  int limit_ = 0;

  // The atoms reached so far, found by (pred, args) in an open-addressing table of
  // atom ids (linear probing, at most half full); an atom's hash is kept with it. Lookups
  // take the arguments as objects (>= 0) or as slots of a binding (< 0), without building a key.
  std::vector<int> atom_slots_;             // -1: empty
  std::vector<std::uint64_t> atom_hashes_;  // per atom id
  static std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h * 0xff51afd7ed558ccdull;
  }
  static std::uint64_t finalHash(std::uint64_t h) {
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    return h ^ (h >> 33);
  }
  static int argOf(const std::vector<int>& args, std::size_t i, const std::vector<int>* bind) {
    return args[i] >= 0 || !bind ? args[i] : (*bind)[-args[i] - 1];
  }
  static std::uint64_t hashOf(int pred, const std::vector<int>& args, const std::vector<int>* bind) {
    std::uint64_t h = mix(0x243f6a8885a308d3ull, static_cast<std::uint32_t>(pred));
    for (std::size_t i = 0; i < args.size(); ++i) h = mix(h, static_cast<std::uint32_t>(argOf(args, i, bind)));
    return finalHash(h);
  }
  int lookupAtom(int pred, const std::vector<int>& args, const std::vector<int>* bind) const {
    if (atom_slots_.empty()) return -1;
    const std::uint64_t h = hashOf(pred, args, bind);
    const std::size_t mask = atom_slots_.size() - 1;
    for (std::size_t i = static_cast<std::size_t>(h) & mask;; i = (i + 1) & mask) {
      const int id = atom_slots_[i];
      if (id < 0) return -1;
      if (atom_hashes_[id] != h || atoms_[id].first != pred) continue;
      const std::vector<int>& have = atoms_[id].second;
      if (have.size() != args.size()) continue;
      bool same = true;
      for (std::size_t k = 0; k < args.size() && same; ++k) same = have[k] == argOf(args, k, bind);
      if (same) return id;
    }
  }
  void placeAtom(int id) {
    const std::size_t mask = atom_slots_.size() - 1;
    std::size_t i = static_cast<std::size_t>(atom_hashes_[id]) & mask;
    while (atom_slots_[i] >= 0) i = (i + 1) & mask;
    atom_slots_[i] = id;
  }
  int findAtom(const std::pair<int, std::vector<int>>& a) const { return lookupAtom(a.first, a.second, nullptr); }
  int findAtom(int pred, const std::vector<int>& args, const std::vector<int>& bind) const {
    return lookupAtom(pred, args, &bind);
  }
  void addAtom(const std::pair<int, std::vector<int>>& a) {
    if (findAtom(a) >= 0) return;
    const int id = static_cast<int>(atoms_.size());
    atoms_.push_back(a);
    atom_hashes_.push_back(hashOf(a.first, a.second, nullptr));
    if (2 * atoms_.size() > atom_slots_.size()) {
      atom_slots_.assign(std::max<std::size_t>(64, atom_slots_.size() * 2), -1);
      for (int k = 0; k <= id; ++k) placeAtom(k);
    } else {
      placeAtom(id);
    }
    by_pred_[a.first].push_back(id);
    for (std::size_t i = 0; i < a.second.size(); ++i) index_[a.first][i][a.second[i]].push_back(id);
  }
  std::pair<int, std::vector<int>> atomOf(const Atom& a) const {
    std::pair<int, std::vector<int>> r;
    auto it = pred_index_.find(a.predicate);
    if (it == pred_index_.end()) throw Error("predicate '" + a.predicate + "' is not declared in domain '" + d_.name + "'");
    r.first = it->second;
    if (a.args.size() != pred_decl_[r.first]->parameters.size())
      throw Error("atom " + atomKey(a.predicate, a.args) + ": predicate '" + a.predicate + "' takes " +
                  std::to_string(pred_decl_[r.first]->parameters.size()) + " argument(s)");
    for (const auto& n : a.args) {
      int o = objs_.find(n);
      if (o < 0) throw Error("atom " + atomKey(a.predicate, a.args) + ": object '" + n + "' is not declared");
      r.second.push_back(o);
    }
    return r;
  }

  // ---- normalisation ----
  int slotOf(const std::string& v, const std::map<std::string, int>& scope) const {
    auto it = scope.find(v);
    if (it == scope.end()) throw Error("internal: unbound variable " + v);
    return it->second;
  }
  std::vector<int> args(const Atom& a, const std::map<std::string, int>& scope) const {
    std::vector<int> r;
    for (const auto& x : a.args) {
      if (!x.empty() && x[0] == '?') {
        r.push_back(-(slotOf(x, scope) + 1));
      } else {
        int o = objs_.find(x);
        if (o < 0) throw Error("constant '" + x + "' is not declared");
        r.push_back(o);
      }
    }
    return r;
  }
  LF convert(const Formula& f, bool neg, std::map<std::string, int> scope, int& nslots) const {
    LF r;
    switch (f.kind) {
      case FormulaKind::True: r.kind = neg ? LF::False : LF::True; return r;
      case FormulaKind::Atom:
        r.kind = f.atom.predicate == "=" ? LF::Eq : LF::Lit;
        r.neg = neg;
        if (r.kind == LF::Lit) r.pred = pred_index_.at(f.atom.predicate);
        r.args = args(f.atom, scope);
        return r;
      case FormulaKind::Not: return convert(f.children[0], !neg, scope, nslots);
      case FormulaKind::And:
      case FormulaKind::Or:
        r.kind = ((f.kind == FormulaKind::And) != neg) ? LF::And : LF::Or;
        for (const auto& c : f.children) r.kids.push_back(convert(c, neg, scope, nslots));
        return r;
      case FormulaKind::Imply:  // a -> b == !a | b
        r.kind = neg ? LF::And : LF::Or;
        r.kids.push_back(convert(f.children[0], !neg, scope, nslots));
        r.kids.push_back(convert(f.children[1], neg, scope, nslots));
        return r;
      case FormulaKind::Exists:
      case FormulaKind::Forall: {
        r.kind = ((f.kind == FormulaKind::Forall) != neg) ? LF::Forall : LF::Exists;
        for (const auto& v : f.variables) {
          const int s = nslots++;
          scope[v.name] = s;
          r.qslots.push_back(s);
          r.qdomains.push_back(objs_.ofTypes(v.types));
        }
        r.kids.push_back(convert(f.children[0], neg, scope, nslots));
        return r;
      }
    }
    return r;
  }
  void flattenEffect(const Effect& e, std::map<std::string, int> scope, int& nslots,
                     std::vector<int> qs, std::vector<std::vector<int>> qd, std::vector<LF> conds,
                     std::vector<LEff>& out) const {
    switch (e.kind) {
      case EffectKind::And:
        for (const auto& c : e.children) flattenEffect(c, scope, nslots, qs, qd, conds, out);
        return;
      case EffectKind::Forall:
        for (const auto& v : e.variables) {
          const int s = nslots++;
          scope[v.name] = s;
          qs.push_back(s);
          qd.push_back(objs_.ofTypes(v.types));
        }
        flattenEffect(e.children[0], scope, nslots, qs, qd, conds, out);
        return;
      case EffectKind::When:
        conds.push_back(convert(e.condition, false, scope, nslots));
        flattenEffect(e.children[0], scope, nslots, qs, qd, conds, out);
        return;
      case EffectKind::Add:
      case EffectKind::Delete: {
        LEff le;
        le.qslots = qs;
        le.qdomains = qd;
        if (conds.size() == 1) {
          le.cond = conds[0];
        } else if (!conds.empty()) {
          le.cond.kind = LF::And;
          le.cond.kids = conds;
        }
        le.add = e.kind == EffectKind::Add;
        le.pred = pred_index_.at(e.atom.predicate);
        le.args = args(e.atom, scope);
        out.push_back(le);
        return;
      }
    }
  }
  static void collectJoin(const LF& f, std::vector<std::pair<int, std::vector<int>>>& out) {
    if (f.kind == LF::Lit && !f.neg) out.push_back({f.pred, f.args});
    if (f.kind == LF::And)
      for (const auto& k : f.kids) collectJoin(k, out);
  }
  Schema normalise(const ActionSchema& a) const {
    Schema s;
    s.src = &a;
    std::map<std::string, int> scope;
    int nslots = 0;
    for (const auto& p : a.parameters) {
      scope[p.name] = nslots++;
      s.param_domains.push_back(objs_.ofTypes(p.types));
    }
    s.nparams = nslots;
    s.pre = convert(a.precondition, false, scope, nslots);
    flattenEffect(a.effect, scope, nslots, {}, {}, {}, s.effs);
    collectJoin(s.pre, s.join);
    // Only atoms that mention a parameter help binding; keep ground ones too (they filter).
    s.nslots = nslots;
    return s;
  }

  // ---- joining ----
  bool unify(const Schema& sc, const std::vector<int>& pattern, const std::vector<int>& args,
             std::vector<int>& bind) const {
    for (std::size_t i = 0; i < pattern.size(); ++i) {
      const int p = pattern[i];
      if (p >= 0) {
        if (p != args[i]) return false;
      } else {
        const int s = -p - 1;
        if (bind[s] >= 0) {
          if (bind[s] != args[i]) return false;
        } else {
          if (!std::binary_search(sc.param_domains[s].begin(), sc.param_domains[s].end(), args[i])) return false;
          bind[s] = args[i];
        }
      }
    }
    return true;
  }
  void join(std::size_t s, std::vector<int>& bind, std::vector<bool>& done, std::size_t ndone) {
    const Schema& sc = schemas_[s];
    if (ndone == sc.join.size()) {
      enumerateFree(s, bind);
      return;
    }
    // Pick the remaining atom with the most bound arguments.
    int best = -1, best_bound = -1;
    for (std::size_t j = 0; j < sc.join.size(); ++j) {
      if (done[j]) continue;
      int nb = 0;
      for (int p : sc.join[j].second) nb += (p >= 0 || bind[-p - 1] >= 0) ? 1 : 0;
      if (nb == static_cast<int>(sc.join[j].second.size())) nb += 1000;
      if (nb > best_bound) { best_bound = nb; best = static_cast<int>(j); }
    }
    const auto& [pred, pattern] = sc.join[best];
    done[best] = true;
    std::vector<int> ground(pattern.size());
    bool all = true;
    int first_bound = -1;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
      const int p = pattern[i];
      ground[i] = p >= 0 ? p : bind[-p - 1];
      if (ground[i] < 0) all = false; else if (first_bound < 0) first_bound = static_cast<int>(i);
    }
    if (all) {
      const int id = lookupAtom(pred, ground, nullptr);
      if (id >= 0 && id <= limit_) join(s, bind, done, ndone + 1);
    } else {
      const std::vector<int>& cands = first_bound >= 0 ? index_[pred][first_bound][ground[first_bound]] : by_pred_[pred];
      // Candidates may grow while we recurse (new atoms are only added after the binding is
      // final, which happens inside); iterate by index over a snapshot size.
      const std::size_t n = cands.size();
      std::vector<int> fresh;
      for (std::size_t c = 0; c < n; ++c) {
        const int aid = cands[c];
        if (aid > limit_) break;  // ids increase along every list
        checkBudget();
        fresh.clear();
        for (std::size_t i = 0; i < pattern.size(); ++i)
          if (pattern[i] < 0 && bind[-pattern[i] - 1] < 0) fresh.push_back(-pattern[i] - 1);
        if (unify(sc, pattern, atoms_[aid].second, bind)) join(s, bind, done, ndone + 1);
        for (int f : fresh) bind[f] = -1;
      }
    }
    done[best] = false;
  }
  void enumerateFree(std::size_t s, std::vector<int>& bind) {
    checkBudget();
    const Schema& sc = schemas_[s];
    for (int i = 0; i < sc.nparams; ++i) {
      if (bind[i] >= 0) continue;
      for (int o : sc.param_domains[i]) {
        bind[i] = o;
        enumerateFree(s, bind);
      }
      bind[i] = -1;
      return;
    }
    finalBinding(s, bind);
  }
  void finalBinding(std::size_t s, std::vector<int>& bind) {
    const Schema& sc = schemas_[s];
    binding_buf_.assign(reinterpret_cast<const char*>(bind.data()), sizeof(int) * sc.nparams);
    auto& seen = seen_bindings_[s];
    if (seen.count(binding_buf_)) return;
    auto it = seen.emplace(binding_buf_, false).first;
    GF pre = inst(sc.pre, bind, true);
    if (pre.kind == GF::False) return;
    it->second = true;
    accepted_[s].push_back(std::vector<int>(bind.begin(), bind.begin() + sc.nparams));
    for (const auto& e : sc.effs) {
      if (!e.add) continue;
      forEach(e.qslots, e.qdomains, 0, bind, [&] {
        if (e.cond.kind != LF::True && inst(e.cond, bind, true).kind == GF::False) return;
        std::vector<int> a(e.args.size());
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = e.args[i] >= 0 ? e.args[i] : bind[-e.args[i] - 1];
        addAtom({e.pred, a});
      });
    }
  }
  template <class F>
  void forEach(const std::vector<int>& slots, const std::vector<std::vector<int>>& doms, std::size_t i,
               std::vector<int>& bind, const F& f) const {
    if (i == slots.size()) { f(); return; }
    for (int o : doms[i]) {
      bind[slots[i]] = o;
      forEach(slots, doms, i + 1, bind, f);
    }
  }

  // ---- instantiation ----
  // relaxed: fluent atoms count as "maybe" (True); otherwise facts not reached are false.
  GF inst(const LF& f, std::vector<int>& bind, bool relaxed) const {
    GF r;
    switch (f.kind) {
      case LF::True: r.kind = GF::True; return r;
      case LF::False: r.kind = GF::False; return r;
      case LF::Eq: {
        const int a = f.args[0] >= 0 ? f.args[0] : bind[-f.args[0] - 1];
        const int b = f.args[1] >= 0 ? f.args[1] : bind[-f.args[1] - 1];
        r.kind = ((a == b) != f.neg) ? GF::True : GF::False;
        return r;
      }
      case LF::Lit: {
        if (!fluent_[f.pred]) {
          const bool holds = findAtom(f.pred, f.args, bind) >= 0;
          r.kind = (holds != f.neg) ? GF::True : GF::False;
          return r;
        }
        if (relaxed) { r.kind = GF::True; return r; }
        const int id = findAtom(f.pred, f.args, bind);
        if (id < 0) { r.kind = f.neg ? GF::True : GF::False; return r; }
        r.kind = GF::Lit;
        r.lit = fact_of_atom_[id] * 2 + (f.neg ? 1 : 0);
        return r;
      }
      case LF::And:
      case LF::Or: {
        const bool is_and = f.kind == LF::And;
        r.kind = is_and ? GF::And : GF::Or;
        for (const auto& k : f.kids) {
          GF g = inst(k, bind, relaxed);
          if (!combine(r, std::move(g), is_and)) return r;
        }
        return finish(r, is_and);
      }
      case LF::Forall:
      case LF::Exists: {
        const bool is_and = f.kind == LF::Forall;
        r.kind = is_and ? GF::And : GF::Or;
        bool stop = false;
        std::function<void(std::size_t)> rec = [&](std::size_t i) {
          if (stop) return;
          if (i == f.qslots.size()) {
            GF g = inst(f.kids[0], bind, relaxed);
            if (!combine(r, std::move(g), is_and)) stop = true;
            return;
          }
          for (int o : f.qdomains[i]) {
            bind[f.qslots[i]] = o;
            rec(i + 1);
            if (stop) return;
          }
        };
        rec(0);
        if (stop) return r;
        return finish(r, is_and);
      }
    }
    return r;
  }
  // Adds g to the And/Or r; returns false when r became absorbing (False for And, True for Or).
  static bool combine(GF& r, GF g, bool is_and) {
    if (g.kind == (is_and ? GF::True : GF::False)) return true;
    if (g.kind == (is_and ? GF::False : GF::True)) {
      r.kind = g.kind;
      r.kids.clear();
      return false;
    }
    if (g.kind == r.kind) {
      for (auto& k : g.kids) r.kids.push_back(std::move(k));
    } else {
      r.kids.push_back(std::move(g));
    }
    return true;
  }
  static GF finish(GF& r, bool is_and) {
    if (r.kids.empty()) { GF t; t.kind = is_and ? GF::True : GF::False; return t; }
    if (r.kids.size() == 1) return std::move(r.kids[0]);
    return std::move(r);
  }

  using Clause = std::vector<int>;  // sorted literals
  static constexpr std::size_t kMaxClauses = 20000;
  std::vector<Clause> dnf(const GF& f, const std::string& what) const {
    std::vector<Clause> out;
    switch (f.kind) {
      case GF::True: out.push_back({}); return out;
      case GF::False: return out;
      case GF::Lit: out.push_back({f.lit}); return out;
      case GF::Or:
        for (const auto& k : f.kids) {
          auto sub = dnf(k, what);
          out.insert(out.end(), sub.begin(), sub.end());
          if (out.size() > kMaxClauses) tooBig(what);
        }
        break;
      case GF::And: {
        out.push_back({});
        for (const auto& k : f.kids) {
          auto sub = dnf(k, what);
          std::vector<Clause> next;
          for (const auto& a : out)
            for (const auto& b : sub) {
              Clause c;
              std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(c));
              c.erase(std::unique(c.begin(), c.end()), c.end());
              bool contradiction = false;
              for (std::size_t i = 1; i < c.size(); ++i)
                if ((c[i] >> 1) == (c[i - 1] >> 1)) contradiction = true;
              if (!contradiction) next.push_back(std::move(c));
              if (next.size() > kMaxClauses) tooBig(what);
            }
          out = std::move(next);
          if (out.empty()) return out;
        }
        break;
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  [[noreturn]] void tooBig(const std::string& what) const {
    throw Error("grounding: the disjunctive normal form of " + what + " has more than " +
                std::to_string(kMaxClauses) + " disjuncts; simplify the formula");
  }
  static void split(const Clause& c, GroundCondition& g) {
    for (int l : c) (l & 1 ? g.neg : g.pos).push_back(l >> 1);
  }

  void instantiateAction(const Schema& sc, const std::vector<int>& params, std::vector<GroundAction>& out) {
    std::vector<int> bind(sc.nslots, -1);
    std::copy(params.begin(), params.end(), bind.begin());
    GF pre = inst(sc.pre, bind, false);
    if (pre.kind == GF::False) return;
    std::vector<std::string> argnames;
    for (int o : params) argnames.push_back(objs_.objects()[o]);
    const std::string what = "the precondition of " + atomKey(sc.src->name, argnames);
    auto clauses = dnf(pre, what);
    if (clauses.empty()) return;
    // Effects (shared by all copies), conditions as DNF clauses.
    std::vector<int> add, del;
    std::vector<std::pair<Clause, std::pair<std::vector<int>, std::vector<int>>>> cond;
    for (const auto& e : sc.effs) {
      forEach(e.qslots, e.qdomains, 0, bind, [&] {
        std::vector<int> a(e.args.size());
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = e.args[i] >= 0 ? e.args[i] : bind[-e.args[i] - 1];
        const int aid = lookupAtom(e.pred, a, nullptr);
        if (aid < 0) return;  // a delete of a fact never reached (or an unreachable add)
        const int fact = fact_of_atom_[aid];
        GF c = inst(e.cond, bind, false);
        if (c.kind == GF::False) return;
        if (c.kind == GF::True) {
          (e.add ? add : del).push_back(fact);
          return;
        }
        for (auto& cl : dnf(c, "an effect condition of " + atomKey(sc.src->name, argnames))) {
          auto it = std::find_if(cond.begin(), cond.end(), [&](const auto& x) { return x.first == cl; });
          if (it == cond.end()) {
            cond.push_back({cl, {}});
            it = cond.end() - 1;
          }
          (e.add ? it->second.first : it->second.second).push_back(fact);
        }
      });
    }
    auto uniq = [](std::vector<int>& v) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    uniq(add);
    uniq(del);
    for (const auto& clause : clauses) {
      GroundAction ga;
      ga.name = sc.src->name;
      ga.args = argnames;
      split(clause, ga.pre);
      ga.add = add;
      ga.del = del;
      for (const auto& [cl, eff] : cond) {
        // Simplify the condition against the precondition clause.
        Clause rest;
        bool impossible = false;
        for (int l : cl) {
          if (std::binary_search(clause.begin(), clause.end(), l)) continue;
          if (std::binary_search(clause.begin(), clause.end(), l ^ 1)) { impossible = true; break; }
          rest.push_back(l);
        }
        if (impossible) continue;
        if (rest.empty()) {
          ga.add.insert(ga.add.end(), eff.first.begin(), eff.first.end());
          ga.del.insert(ga.del.end(), eff.second.begin(), eff.second.end());
          continue;
        }
        GroundEffect ge;
        split(rest, ge.condition);
        ge.add = eff.first;
        ge.del = eff.second;
        uniq(ge.add);
        uniq(ge.del);
        ga.conditional.push_back(std::move(ge));
      }
      uniq(ga.add);
      uniq(ga.del);
      // Add wins over delete; deleting a fact the precondition requires false is a no-op.
      std::vector<int> d2;
      for (int f : ga.del)
        if (!std::binary_search(ga.add.begin(), ga.add.end(), f) &&
            !std::binary_search(ga.pre.neg.begin(), ga.pre.neg.end(), f))
          d2.push_back(f);
      ga.del = d2;
      out.push_back(std::move(ga));
    }
  }
};

}  // namespace

GroundTaskData groundTask(const Domain& domain, const Problem& problem, const GroundingOptions& options,
                          std::chrono::steady_clock::time_point deadline, std::size_t memory_limit_mb) {
  const auto t0 = Clock::now();
  Grounder g(domain, problem, options, deadline, memory_limit_mb * 1024ull * 1024ull);
  GroundTaskData d = g.run();
  d.grounding_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return d;
}

}  // namespace octoclear::pddl

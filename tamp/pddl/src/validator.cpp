// Plan validation by direct evaluation of the lifted formulas on explicit states; shares no
// code with grounding or search (only the object/type table).
#include "octoclear/pddl/validator.h"

#include <functional>
#include <map>
#include <set>

#include "octoclear/pddl/writer.h"

namespace octoclear::pddl {
namespace {

using State = std::set<Atom>;
using Binding = std::map<std::string, std::string>;

class Evaluator {
 public:
  Evaluator(const Domain& d, const Problem& p) : objs_(d, p) {}
  const ObjectTable& objects() const { return objs_; }

  Atom ground(const Atom& a, const Binding& b) const {
    Atom g{a.predicate, {}};
    for (const auto& x : a.args) {
      auto it = b.find(x);
      g.args.push_back(it == b.end() ? x : it->second);
    }
    return g;
  }

  // Evaluates f; on false, `why` gets the first literal (or quantifier) found false.
  bool holds(const Formula& f, const State& s, Binding& b, std::string* why) const {
    switch (f.kind) {
      case FormulaKind::True: return true;
      case FormulaKind::Atom: {
        Atom g = ground(f.atom, b);
        bool v = g.predicate == "=" ? g.args[0] == g.args[1] : s.count(g) > 0;
        if (!v && why) *why = text(g) + " is false";
        return v;
      }
      case FormulaKind::Not: {
        const Formula& c = f.children[0];
        if (c.kind == FormulaKind::Atom) {
          Atom g = ground(c.atom, b);
          bool v = g.predicate == "=" ? g.args[0] == g.args[1] : s.count(g) > 0;
          if (v && why) *why = text(g) + " is true but must be false";
          return !v;
        }
        bool v = holds(c, s, b, nullptr);
        if (v && why) *why = "(not " + writeFormula(c) + ") is false";
        return !v;
      }
      case FormulaKind::And:
        for (const auto& c : f.children)
          if (!holds(c, s, b, why)) return false;
        return true;
      case FormulaKind::Or:
        for (const auto& c : f.children)
          if (holds(c, s, b, nullptr)) return true;
        if (why) *why = "no disjunct of " + writeFormula(f) + " holds";
        return false;
      case FormulaKind::Imply:
        if (!holds(f.children[0], s, b, nullptr)) return true;
        return holds(f.children[1], s, b, why);
      case FormulaKind::Exists:
      case FormulaKind::Forall: {
        const bool forall = f.kind == FormulaKind::Forall;
        bool result = forall;
        std::string inner;
        std::function<bool(std::size_t)> rec = [&](std::size_t i) -> bool {  // true = stop
          if (i == f.variables.size()) {
            const bool v = holds(f.children[0], s, b, forall ? &inner : nullptr);
            if (forall && !v) { result = false; return true; }
            if (!forall && v) { result = true; return true; }
            return false;
          }
          for (int o : objs_.ofTypes(f.variables[i].types)) {
            b[f.variables[i].name] = objs_.objects()[o];
            if (rec(i + 1)) return true;
          }
          return false;
        };
        Binding saved = b;
        rec(0);
        std::string where;
        if (forall && !result) {
          for (const auto& v : f.variables) where += " " + v.name + "=" + b[v.name];
        }
        b = saved;
        if (!result && why)
          *why = forall ? "forall fails for" + where + ": " + inner : "no witness for " + writeFormula(f);
        return result;
      }
    }
    return false;
  }

  void collect(const Effect& e, const State& s, Binding& b, std::vector<Atom>& add, std::vector<Atom>& del) const {
    switch (e.kind) {
      case EffectKind::And:
        for (const auto& c : e.children) collect(c, s, b, add, del);
        return;
      case EffectKind::Add: add.push_back(ground(e.atom, b)); return;
      case EffectKind::Delete: del.push_back(ground(e.atom, b)); return;
      case EffectKind::When:
        if (holds(e.condition, s, b, nullptr)) collect(e.children[0], s, b, add, del);
        return;
      case EffectKind::Forall: {
        Binding saved = b;
        std::function<void(std::size_t)> rec = [&](std::size_t i) {
          if (i == e.variables.size()) { collect(e.children[0], s, b, add, del); return; }
          for (int o : objs_.ofTypes(e.variables[i].types)) {
            b[e.variables[i].name] = objs_.objects()[o];
            rec(i + 1);
          }
        };
        rec(0);
        b = saved;
        return;
      }
    }
  }

  static std::string text(const Atom& a) {
    std::string s = "(" + a.predicate;
    for (const auto& x : a.args) s += " " + x;
    return s + ")";
  }

 private:
  ObjectTable objs_;
};

}  // namespace

ValidationResult validatePlan(const Domain& domain, const Problem& problem, const Plan& plan) {
  ValidationResult r;
  Evaluator ev(domain, problem);
  State s(problem.init.begin(), problem.init.end());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlanStep& st = plan[i];
    std::string stext = "(" + st.action;
    for (const auto& a : st.args) stext += " " + a;
    stext += ")";
    const std::string where = "step " + std::to_string(i + 1) + " " + stext + ": ";
    r.failed_step = static_cast<int>(i);
    const ActionSchema* a = domain.findAction(st.action);
    if (!a) { r.reason = where + "domain '" + domain.name + "' has no action '" + st.action + "'"; return r; }
    if (a->parameters.size() != st.args.size()) {
      r.reason = where + "action '" + a->name + "' takes " + std::to_string(a->parameters.size()) +
                 " argument(s), the step gives " + std::to_string(st.args.size());
      return r;
    }
    Binding b;
    for (std::size_t k = 0; k < st.args.size(); ++k) {
      const int o = ev.objects().find(st.args[k]);
      if (o < 0) { r.reason = where + "'" + st.args[k] + "' is not an object of the problem"; return r; }
      if (!ev.objects().hasType(o, a->parameters[k].types)) {
        r.reason = where + "'" + st.args[k] + "' is not of type '" + a->parameters[k].types[0] + "' required by " + a->parameters[k].name;
        return r;
      }
      b[a->parameters[k].name] = st.args[k];
    }
    std::string why;
    if (!ev.holds(a->precondition, s, b, &why)) { r.reason = where + "precondition not satisfied: " + why; return r; }
    std::vector<Atom> add, del;
    ev.collect(a->effect, s, b, add, del);
    for (const auto& d : del) s.erase(d);
    for (const auto& x : add) s.insert(x);
  }
  r.failed_step = -1;
  Binding b;
  std::string why;
  if (!ev.holds(problem.goal, s, b, &why)) {
    r.reason = "the goal does not hold after the last step: " + why;
    return r;
  }
  r.valid = true;
  return r;
}

}  // namespace octoclear::pddl

// PDDL writer: prints the structs back in a canonical layout that the parser reads into an
// equal task.
#include "octoclear/pddl/writer.h"

#include <sstream>

namespace octoclear::pddl {
namespace {

std::string typeText(const std::vector<std::string>& types) {
  if (types.size() == 1) return types[0];
  std::string s = "(either";
  for (const auto& t : types) s += " " + t;
  return s + ")";
}

// Writes "a b - t c - u d" keeping the order of the list (untyped names last group).
std::string typedList(const std::vector<TypedName>& list) {
  std::string s;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (i) s += " ";
    s += list[i].name;
    const bool last_of_group = i + 1 == list.size() || list[i + 1].types != list[i].types;
    if (last_of_group && !list[i].types.empty()) s += " - " + typeText(list[i].types);
    else if (last_of_group && i + 1 != list.size()) s += " - object";
  }
  return s;
}

std::string atomText(const Atom& a) {
  std::string s = "(" + a.predicate;
  for (const auto& x : a.args) s += " " + x;
  return s + ")";
}

void formula(std::ostream& os, const Formula& f) {
  switch (f.kind) {
    case FormulaKind::True: os << "()"; return;
    case FormulaKind::Atom: os << atomText(f.atom); return;
    case FormulaKind::Not: os << "(not "; formula(os, f.children[0]); os << ")"; return;
    case FormulaKind::And:
    case FormulaKind::Or:
      os << (f.kind == FormulaKind::And ? "(and" : "(or");
      for (const auto& c : f.children) { os << " "; formula(os, c); }
      os << ")";
      return;
    case FormulaKind::Imply:
      os << "(imply "; formula(os, f.children[0]); os << " "; formula(os, f.children[1]); os << ")";
      return;
    case FormulaKind::Exists:
    case FormulaKind::Forall:
      os << (f.kind == FormulaKind::Exists ? "(exists (" : "(forall (") << typedList(f.variables) << ") ";
      formula(os, f.children[0]);
      os << ")";
      return;
  }
}

void effect(std::ostream& os, const Effect& e) {
  switch (e.kind) {
    case EffectKind::And:
      os << "(and";
      for (const auto& c : e.children) { os << " "; effect(os, c); }
      os << ")";
      return;
    case EffectKind::Add: os << atomText(e.atom); return;
    case EffectKind::Delete: os << "(not " << atomText(e.atom) << ")"; return;
    case EffectKind::Forall:
      os << "(forall (" << typedList(e.variables) << ") "; effect(os, e.children[0]); os << ")";
      return;
    case EffectKind::When:
      os << "(when "; formula(os, e.condition); os << " "; effect(os, e.children[0]); os << ")";
      return;
  }
}

}  // namespace

std::string writeFormula(const Formula& f) {
  std::ostringstream os;
  formula(os, f);
  return os.str();
}

std::string writeDomain(const Domain& d) {
  std::ostringstream os;
  os << "(define (domain " << d.name << ")\n";
  if (!d.requirements.empty()) {
    os << "  (:requirements";
    for (const auto& r : d.requirements) os << " " << r;
    os << ")\n";
  }
  if (!d.types.empty()) os << "  (:types " << typedList(d.types) << ")\n";
  if (!d.constants.empty()) os << "  (:constants " << typedList(d.constants) << ")\n";
  os << "  (:predicates";
  for (const auto& p : d.predicates) {
    os << "\n    (" << p.name;
    if (!p.parameters.empty()) os << " " << typedList(p.parameters);
    os << ")";
  }
  os << ")\n";
  for (const auto& a : d.actions) {
    os << "  (:action " << a.name << "\n    :parameters (" << typedList(a.parameters) << ")\n";
    if (a.precondition.kind != FormulaKind::True) {
      os << "    :precondition ";
      formula(os, a.precondition);
      os << "\n";
    }
    os << "    :effect ";
    effect(os, a.effect);
    os << ")\n";
  }
  os << ")\n";
  return os.str();
}

std::string writeProblem(const Problem& p) {
  std::ostringstream os;
  os << "(define (problem " << p.name << ")\n  (:domain " << p.domain_name << ")\n";
  if (!p.requirements.empty()) {
    os << "  (:requirements";
    for (const auto& r : p.requirements) os << " " << r;
    os << ")\n";
  }
  os << "  (:objects " << typedList(p.objects) << ")\n  (:init";
  for (const auto& a : p.init) os << "\n    " << atomText(a);
  os << ")\n  (:goal ";
  formula(os, p.goal);
  os << "))\n";
  return os.str();
}

}  // namespace octoclear::pddl

#pragma once
/// The lifted PDDL task as parsed: a Domain (types, constants, predicates, action schemas) and
/// a Problem (objects, initial state, goal). All names are lower case. Formulas and effects
/// are kept as written (quantifiers, implications, when) so that the writer can print them
/// back; grounding (grounded_task.h) normalises them.
#include <map>
#include <string>
#include <vector>

namespace octoclear::pddl {

/// A name with its declared type(s): `?x - block`, `a b - (either t1 t2)`. An empty `types`
/// means the root type `object`.
struct TypedName {
  std::string name;                ///< lower case; variables keep their leading '?'
  std::vector<std::string> types;  ///< one type, or the members of an `either`; empty = object
  bool operator==(const TypedName& o) const { return name == o.name && types == o.types; }
};

/// An atom `(predicate arg ...)`; an argument is a variable (`?x`) or an object/constant name.
struct Atom {
  std::string predicate;           ///< lower case; "=" for equality
  std::vector<std::string> args;   ///< lower case
  bool operator==(const Atom& o) const { return predicate == o.predicate && args == o.args; }
  bool operator<(const Atom& o) const {
    return predicate != o.predicate ? predicate < o.predicate : args < o.args;
  }
};

/// The kinds of goal/precondition formula.
enum class FormulaKind { True, Atom, Not, And, Or, Imply, Exists, Forall };

/// A precondition or goal formula. `atom` is used by Atom (equality is the predicate "=");
/// `children` by Not (1), And, Or, Imply (2: antecedent, consequent), Exists and Forall (1:
/// body); `variables` by Exists and Forall.
struct Formula {
  FormulaKind kind = FormulaKind::True;
  Atom atom;
  std::vector<Formula> children;
  std::vector<TypedName> variables;
  bool operator==(const Formula& o) const {
    return kind == o.kind && atom == o.atom && children == o.children && variables == o.variables;
  }
};

/// The kinds of effect.
enum class EffectKind { And, Add, Delete, Forall, When };

/// An effect. Add/Delete use `atom`; And uses `children`; Forall uses `variables` and one
/// child; When uses `condition` and one child (the conditional effect).
struct Effect {
  EffectKind kind = EffectKind::And;
  Atom atom;
  std::vector<Effect> children;
  std::vector<TypedName> variables;
  Formula condition;
  bool operator==(const Effect& o) const {
    return kind == o.kind && atom == o.atom && children == o.children &&
           variables == o.variables && condition == o.condition;
  }
};

/// A predicate declaration `(name ?a - t ...)`.
struct PredicateDecl {
  std::string name;
  std::vector<TypedName> parameters;
  bool operator==(const PredicateDecl& o) const {
    return name == o.name && parameters == o.parameters;
  }
};

/// An action schema.
struct ActionSchema {
  std::string name;
  std::vector<TypedName> parameters;  ///< variables with their types
  Formula precondition;               ///< True when the action has none
  Effect effect;                      ///< And with no children when the action has none
  bool operator==(const ActionSchema& o) const {
    return name == o.name && parameters == o.parameters && precondition == o.precondition &&
           effect == o.effect;
  }
};

/// A parsed domain. `types` lists every declared type with its parent type(s) (`object` for
/// the roots); `constants` the domain constants with their types.
struct Domain {
  std::string name;
  std::string filename;                   ///< where it was read from (for messages); may be empty
  std::vector<std::string> requirements;  ///< as declared, lower case, with the leading ':'
  std::vector<TypedName> types;           ///< name = the type, types = its parent(s)
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<ActionSchema> actions;
  /// Same task (the filename is ignored).
  bool operator==(const Domain& o) const {
    return name == o.name && requirements == o.requirements && types == o.types &&
           constants == o.constants && predicates == o.predicates && actions == o.actions;
  }
  /// The action schema called `name` (lower case), or nullptr.
  const ActionSchema* findAction(const std::string& name) const;
  /// The predicate called `name` (lower case), or nullptr.
  const PredicateDecl* findPredicate(const std::string& name) const;
};

/// A parsed problem.
struct Problem {
  std::string name;
  std::string domain_name;
  std::string filename;                   ///< where it was read from; may be empty
  std::vector<std::string> requirements;
  std::vector<TypedName> objects;
  std::vector<Atom> init;                 ///< ground atoms true initially (closed world)
  Formula goal;
  /// Same task (the filename is ignored).
  bool operator==(const Problem& o) const {
    return name == o.name && domain_name == o.domain_name && requirements == o.requirements &&
           objects == o.objects && init == o.init && goal == o.goal;
  }
};

/// The objects of a problem together with the domain's constants, and their types: answers
/// "which objects have type T" (with subtypes) for grounding and validation.
class ObjectTable {
 public:
  /// Builds the table. Throws octoclear::Error on an undeclared type.
  ObjectTable(const Domain& domain, const Problem& problem);
  /// All objects (constants first, then problem objects), in declaration order.
  const std::vector<std::string>& objects() const { return objects_; }
  /// Index of `name` in objects(), or -1.
  int find(const std::string& name) const;
  /// Objects whose type is `type` or a subtype of it, in declaration order.
  const std::vector<int>& ofType(const std::string& type) const;
  /// Objects of any of `types` (empty = all objects), sorted, without duplicates.
  std::vector<int> ofTypes(const std::vector<std::string>& types) const;
  /// Whether object `index` has one of `types` (empty = object, always true).
  bool hasType(int index, const std::vector<std::string>& types) const;

 private:
  std::vector<std::string> objects_;
  std::vector<std::string> type_names_;
  std::vector<std::vector<int>> objects_of_type_;
  std::vector<std::vector<bool>> member_;  // [type][object]
  std::vector<int> empty_;
  std::map<std::string, int> object_index_;
  std::map<std::string, int> type_index_;
  int typeIndex(const std::string& t) const;
};

}  // namespace octoclear::pddl

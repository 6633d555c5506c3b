// PDDL reader: a tokenizer that keeps line and column, an s-expression tree, and a checker
// that turns the tree into the Domain / Problem structs with precise messages.
#include "octoclear/pddl/parser.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

namespace octoclear::pddl {
namespace {

struct Node {
  bool is_list = false;
  std::string text;  // atom text, lower case
  std::vector<Node> kids;
  int line = 0;
  int col = 0;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Deepest parenthesis nesting accepted; the reader and the checker recurse once per level.
constexpr int kMaxNesting = 500;

class Reader {
 public:
  Reader(const std::string& text, const std::string& filename) : t_(text), file_(filename) {}

  Node readTop() {
    skipSpace();
    if (pos_ >= t_.size()) fail(line_, col_, "expected '(define ...)', found the end of the file");
    Node n = readNode(0);
    skipSpace();
    if (pos_ < t_.size())
      fail(line_, col_, "expected the end of the file after the closing ')' of 'define', found '" +
                            std::string(1, t_[pos_]) + "'");
    return n;
  }

  [[noreturn]] void fail(int line, int col, const std::string& msg) const {
    throw Error(file_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + msg);
  }

 private:
  const std::string& t_;
  std::string file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int col_ = 1;

  void advance() {
    if (t_[pos_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++pos_;
  }
  void skipSpace() {
    while (pos_ < t_.size()) {
      const char c = t_[pos_];
      if (c == ';') {
        while (pos_ < t_.size() && t_[pos_] != '\n') advance();
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        advance();
      } else {
        break;
      }
    }
  }
  Node readNode(int depth) {
    Node n;
    n.line = line_;
    n.col = col_;
    const char c = t_[pos_];
    if (c == '(') {
      if (depth >= kMaxNesting)
        fail(line_, col_, "parentheses nested more than " + std::to_string(kMaxNesting) +
                              " deep; no PDDL domain or problem needs that many");
      n.is_list = true;
      advance();
      while (true) {
        skipSpace();
        if (pos_ >= t_.size())
          fail(line_, col_,
               "expected ')' to close the '(' opened at line " + std::to_string(n.line) +
                   ", column " + std::to_string(n.col) + ", found the end of the file");
        if (t_[pos_] == ')') {
          advance();
          break;
        }
        n.kids.push_back(readNode(depth + 1));
      }
      return n;
    }
    if (c == ')') fail(line_, col_, "unexpected ')' (more closing than opening parentheses)");
    // PDDL's lexical grammar (as FF and Fast Downward read it): a name is a letter followed by
    // letters, digits, '-' and '_'; a variable is '?' followed by a name; '-' alone is the typing
    // separator. So '?' ends a name ("aircraft?a" is "aircraft" then "?a"), and a '-' that starts
    // a word and is followed by a letter is the separator before a type name ("-aircraft").
    std::string word;
    while (pos_ < t_.size()) {
      const char d = t_[pos_];
      if (d == '(' || d == ')' || d == ';' || std::isspace(static_cast<unsigned char>(d))) break;
      if (d == '?' && !word.empty()) break;
      word.push_back(d);
      advance();
      if (word.size() == 1 && d == '-' && pos_ < t_.size() && std::isalpha(static_cast<unsigned char>(t_[pos_])))
        break;
    }
    n.text = lower(word);
    return n;
  }
};

const std::set<std::string>& supportedRequirements() {
  static const std::set<std::string> s{
      ":strips", ":typing", ":negative-preconditions", ":equality", ":disjunctive-preconditions",
      ":existential-preconditions", ":universal-preconditions", ":quantified-preconditions",
      ":conditional-effects", ":adl"};
  return s;
}
const std::set<std::string>& unsupportedRequirements() {
  static const std::set<std::string> s{
      ":action-costs", ":fluents", ":numeric-fluents", ":object-fluents", ":durative-actions",
      ":duration-inequalities", ":continuous-effects", ":derived-predicates",
      ":timed-initial-literals", ":preferences", ":constraints", ":expression-evaluation",
      ":time", ":open-world", ":true-negation", ":domain-axioms", ":safety-constraints",
      ":multi-agent", ":non-deterministic", ":probabilistic-effects", ":rewards", ":mdp"};
  return s;
}

class Checker {
 public:
  explicit Checker(Reader& r) : r_(r) {}

  [[noreturn]] void fail(const Node& n, const std::string& msg) const { r_.fail(n.line, n.col, msg); }

  static std::string show(const Node& n) {
    if (!n.is_list) return "'" + n.text + "'";
    if (n.kids.empty()) return "'()'";
    if (!n.kids[0].is_list) return "'(" + n.kids[0].text + " ...)'";
    return "a list";
  }
  const Node& list(const Node& n, const std::string& what) const {
    if (!n.is_list) fail(n, "expected " + what + ", found " + show(n));
    return n;
  }
  const std::string& atom(const Node& n, const std::string& what) const {
    if (n.is_list) fail(n, "expected " + what + ", found " + show(n));
    return n.text;
  }
  const std::string& name(const Node& n, const std::string& what) const {
    const std::string& s = atom(n, what);
    if (s.empty() || s[0] == '?' || s[0] == ':' || s == "-")
      fail(n, "expected " + what + ", found '" + s + "'");
    return s;
  }
  bool isHead(const Node& n, const char* head) const {
    return n.is_list && !n.kids.empty() && !n.kids[0].is_list && n.kids[0].text == head;
  }

  void requirements(const Node& sec, std::vector<std::string>& out) {
    for (std::size_t i = 1; i < sec.kids.size(); ++i) {
      const std::string& req = atom(sec.kids[i], "a requirement such as ':strips'");
      if (unsupportedRequirements().count(req))
        fail(sec.kids[i], "requirement '" + req +
                              "' is not supported by octoclear's planner (supported: :strips "
                              ":typing :negative-preconditions :equality "
                              ":disjunctive-preconditions :existential-preconditions "
                              ":universal-preconditions :quantified-preconditions "
                              ":conditional-effects :adl)");
      if (!supportedRequirements().count(req))
        fail(sec.kids[i], "unknown requirement '" + req + "'");
      out.push_back(req);
    }
  }

  // Parses `a b - t c - (either u v) d` from kids[first..].
  std::vector<TypedName> typedList(const Node& parent, std::size_t first, bool variables,
                                   const std::string& what) {
    std::vector<TypedName> out;
    std::size_t pending = 0;
    for (std::size_t i = first; i < parent.kids.size(); ++i) {
      const Node& k = parent.kids[i];
      if (!k.is_list && k.text == "-") {
        if (pending == 0) fail(k, "expected " + what + " before '-'");
        if (i + 1 >= parent.kids.size()) fail(k, "expected a type after '-'");
        const Node& t = parent.kids[++i];
        std::vector<std::string> types;
        if (t.is_list) {
          if (!isHead(t, "either") || t.kids.size() < 2)
            fail(t, "expected a type name or '(either TYPE ...)', found " + show(t));
          for (std::size_t j = 1; j < t.kids.size(); ++j)
            types.push_back(name(t.kids[j], "a type name"));
        } else {
          types.push_back(name(t, "a type name"));
        }
        for (std::size_t j = out.size() - pending; j < out.size(); ++j) out[j].types = types;
        pending = 0;
        continue;
      }
      const std::string& s = atom(k, what);
      if (variables) {
        if (s.size() < 2 || s[0] != '?') fail(k, "expected a variable such as '?x', found '" + s + "'");
      } else if (s.empty() || s[0] == '?' || s[0] == ':') {
        fail(k, "expected " + what + ", found '" + s + "'");
      }
      out.push_back({s, {}});
      ++pending;
    }
    return out;
  }

  Reader& r_;
};

struct Scope {
  std::vector<std::string> vars;
  bool has(const std::string& v) const { return std::find(vars.begin(), vars.end(), v) != vars.end(); }
};

class DomainParser : public Checker {
 public:
  using Checker::Checker;

  Domain parse(const Node& top) {
    Domain d;
    if (!isHead(top, "define")) fail(top, "expected '(define (domain NAME) ...)', found " + show(top));
    if (top.kids.size() < 2 || !isHead(top.kids[1], "domain") || top.kids[1].kids.size() != 2) {
      if (top.kids.size() >= 2 && isHead(top.kids[1], "problem"))
        fail(top.kids[1], "expected a domain, found a problem (are the domain and problem files swapped?)");
      fail(top.kids.size() < 2 ? top : top.kids[1], "expected '(domain NAME)' after 'define'");
    }
    d.name = name(top.kids[1].kids[1], "a domain name");
    std::set<std::string> seen_actions;
    bool have_types = false;
    for (std::size_t i = 2; i < top.kids.size(); ++i) {
      const Node& sec = top.kids[i];
      if (!sec.is_list || sec.kids.empty() || sec.kids[0].is_list)
        fail(sec, "expected a section such as '(:predicates ...)' or '(:action ...)', found " + show(sec));
      const std::string& h = sec.kids[0].text;
      if (h == ":requirements") {
        requirements(sec, d.requirements);
      } else if (h == ":types") {
        have_types = true;
        d.types = typedList(sec, 1, false, "a type name");
        for (auto& t : d.types)
          if (t.types.empty()) t.types = {"object"};
      } else if (h == ":constants") {
        d.constants = typedList(sec, 1, false, "a constant name");
      } else if (h == ":predicates") {
        for (std::size_t j = 1; j < sec.kids.size(); ++j) {
          const Node& p = list(sec.kids[j], "a predicate declaration '(NAME ?x ...)'");
          if (p.kids.empty()) fail(p, "expected a predicate name, found '()'");
          PredicateDecl decl;
          decl.name = name(p.kids[0], "a predicate name");
          decl.parameters = typedList(p, 1, true, "a variable");
          if (preds_.count(decl.name)) fail(p.kids[0], "predicate '" + decl.name + "' is declared twice");
          preds_[decl.name] = decl.parameters.size();
          d.predicates.push_back(decl);
        }
      } else if (h == ":action") {
        actions_.push_back(&sec);
      } else if (h == ":functions") {
        fail(sec, "'(:functions ...)' (numeric fluents / action costs) is not supported");
      } else if (h == ":derived") {
        fail(sec, "'(:derived ...)' (derived predicates) is not supported");
      } else if (h == ":durative-action") {
        fail(sec, "'(:durative-action ...)' (temporal planning) is not supported");
      } else if (h == ":constraints") {
        fail(sec, "'(:constraints ...)' is not supported");
      } else {
        fail(sec.kids[0], "expected one of :requirements :types :constants :predicates :action, "
                          "found '" + h + "'");
      }
    }
    // Implicitly declared parent types.
    std::set<std::string> declared{"object"};
    for (const auto& t : d.types) declared.insert(t.name);
    for (std::size_t i = 0; i < d.types.size(); ++i)
      for (const auto& p : d.types[i].types)
        if (!declared.count(p)) {
          d.types.push_back({p, {"object"}});
          declared.insert(p);
        }
    types_ = declared;
    (void)have_types;
    for (const auto& c : d.constants) checkTypes(top, c.types);
    for (const auto& p : d.predicates)
      for (const auto& v : p.parameters) checkTypes(top, v.types);
    for (const auto& c : d.constants) names_.insert(c.name);
    for (const Node* a : actions_) {
      ActionSchema s = action(*a);
      if (!seen_actions.insert(s.name).second) fail(*a, "action '" + s.name + "' is declared twice");
      d.actions.push_back(std::move(s));
    }
    return d;
  }

  void checkTypes(const Node& at, const std::vector<std::string>& ts) {
    for (const auto& t : ts)
      if (!types_.count(t)) fail(at, "type '" + t + "' is not declared in ':types'");
  }

  ActionSchema action(const Node& sec) {
    ActionSchema a;
    if (sec.kids.size() < 2) fail(sec, "expected an action name after ':action'");
    a.name = name(sec.kids[1], "an action name");
    Scope scope;
    bool have_pre = false, have_eff = false;
    for (std::size_t i = 2; i < sec.kids.size(); i += 2) {
      const std::string& key = atom(sec.kids[i], "':parameters', ':precondition' or ':effect'");
      if (i + 1 >= sec.kids.size()) fail(sec.kids[i], "expected a value after '" + key + "'");
      const Node& v = sec.kids[i + 1];
      if (key == ":parameters") {
        a.parameters = typedList(list(v, "a parameter list '(?x - type ...)'"), 0, true, "a variable");
        for (const auto& p : a.parameters) {
          checkTypes(v, p.types);
          scope.vars.push_back(p.name);
        }
      } else if (key == ":precondition") {
        have_pre = true;
        a.precondition = formula(v, scope, false);
      } else if (key == ":effect") {
        have_eff = true;
        a.effect = effect(v, scope);
      } else if (key == ":vars") {
        fail(sec.kids[i], "':vars' (PDDL 1.2 action variables) is not supported; use 'exists'");
      } else {
        fail(sec.kids[i], "expected ':parameters', ':precondition' or ':effect', found '" + key + "'");
      }
    }
    (void)have_pre;
    (void)have_eff;
    return a;
  }

  std::string term(const Node& n, const Scope& scope) {
    const std::string& s = atom(n, "a variable or a constant");
    if (s.empty() || s[0] == ':' || s == "-") fail(n, "expected a variable or a constant, found '" + s + "'");
    if (s[0] == '?') {
      if (!scope.has(s)) fail(n, "variable '" + s + "' is not a parameter or a quantified variable here");
    } else if (!names_.count(s)) {
      fail(n, std::string(problem_mode_ ? "object" : "constant") + " '" + s + "' is not declared" +
                  (problem_mode_ ? " in ':objects' or the domain's ':constants'" : " in ':constants'"));
    }
    return s;
  }

  Atom atomic(const Node& n, const Scope& scope) {
    Atom a;
    if (n.kids.empty()) fail(n, "expected an atom '(PREDICATE ...)', found '()'");
    a.predicate = name(n.kids[0], "a predicate name");
    if (n.kids[0].text == "=") a.predicate = "=";
    if (a.predicate == "=") {
      if (n.kids.size() != 3) fail(n, "expected '(= TERM TERM)' with two arguments");
    } else {
      auto it = preds_.find(a.predicate);
      if (it == preds_.end()) fail(n.kids[0], "predicate '" + a.predicate + "' is not declared in ':predicates'");
      if (it->second != n.kids.size() - 1)
        fail(n, "predicate '" + a.predicate + "' takes " + std::to_string(it->second) +
                    " argument(s), found " + std::to_string(n.kids.size() - 1));
    }
    for (std::size_t i = 1; i < n.kids.size(); ++i) a.args.push_back(term(n.kids[i], scope));
    return a;
  }

  std::vector<TypedName> quantVars(const Node& n, Scope& scope, const char* kw) {
    if (n.kids.size() != 3)
      fail(n, std::string("expected '(") + kw + " (?x - type ...) BODY)'");
    auto vars = typedList(list(n.kids[1], "a variable list '(?x - type ...)'"), 0, true, "a variable");
    for (const auto& v : vars) {
      checkTypes(n.kids[1], v.types);
      scope.vars.push_back(v.name);
    }
    return vars;
  }

  Formula formula(const Node& n, const Scope& outer, bool /*goal*/) {
    Formula f;
    const Node& l = list(n, "a formula '(...)'");
    if (l.kids.empty()) return f;  // () = true
    if (l.kids[0].is_list) fail(l.kids[0], "expected a predicate or a connective (and, or, not, ...), found a list");
    const std::string& h = l.kids[0].text;
    if (h == "and" || h == "or") {
      f.kind = h == "and" ? FormulaKind::And : FormulaKind::Or;
      for (std::size_t i = 1; i < l.kids.size(); ++i) f.children.push_back(formula(l.kids[i], outer, false));
    } else if (h == "not") {
      if (l.kids.size() != 2) fail(l, "expected '(not FORMULA)' with one argument");
      f.kind = FormulaKind::Not;
      f.children.push_back(formula(l.kids[1], outer, false));
    } else if (h == "imply") {
      if (l.kids.size() != 3) fail(l, "expected '(imply FORMULA FORMULA)'");
      f.kind = FormulaKind::Imply;
      f.children.push_back(formula(l.kids[1], outer, false));
      f.children.push_back(formula(l.kids[2], outer, false));
    } else if (h == "exists" || h == "forall") {
      f.kind = h == "exists" ? FormulaKind::Exists : FormulaKind::Forall;
      Scope scope = outer;
      f.variables = quantVars(l, scope, h.c_str());
      f.children.push_back(formula(l.kids[2], scope, false));
    } else if (h == "<" || h == ">" || h == "<=" || h == ">=") {
      fail(l.kids[0], "numeric comparisons are not supported");
    } else {
      f.kind = FormulaKind::Atom;
      f.atom = atomic(l, outer);
    }
    return f;
  }

  Effect effect(const Node& n, const Scope& outer) {
    Effect e;
    const Node& l = list(n, "an effect '(...)'");
    if (l.kids.empty()) return e;
    if (l.kids[0].is_list) fail(l.kids[0], "expected a predicate or 'and', 'not', 'forall', 'when', found a list");
    const std::string& h = l.kids[0].text;
    if (h == "and") {
      for (std::size_t i = 1; i < l.kids.size(); ++i) e.children.push_back(effect(l.kids[i], outer));
    } else if (h == "not") {
      if (l.kids.size() != 2) fail(l, "expected '(not ATOM)' with one argument");
      const Node& a = list(l.kids[1], "an atom '(PREDICATE ...)'");
      if (isHead(a, "=")) fail(a, "an effect cannot change equality");
      e.kind = EffectKind::Delete;
      e.atom = atomic(a, outer);
    } else if (h == "forall") {
      e.kind = EffectKind::Forall;
      Scope scope = outer;
      e.variables = quantVars(l, scope, "forall");
      e.children.push_back(effect(l.kids[2], scope));
    } else if (h == "when") {
      if (l.kids.size() != 3) fail(l, "expected '(when CONDITION EFFECT)'");
      e.kind = EffectKind::When;
      e.condition = formula(l.kids[1], outer, false);
      e.children.push_back(effect(l.kids[2], outer));
    } else if (h == "increase" || h == "decrease" || h == "assign" || h == "scale-up" || h == "scale-down") {
      fail(l.kids[0], "numeric effect '" + h + "' is not supported (:action-costs / :fluents)");
    } else if (h == "=") {
      fail(l.kids[0], "an effect cannot change equality");
    } else {
      e.kind = EffectKind::Add;
      e.atom = atomic(l, outer);
    }
    return e;
  }

  // State shared with ProblemParser.
  std::map<std::string, std::size_t> preds_;
  std::set<std::string> types_;
  std::set<std::string> names_;
  bool problem_mode_ = false;
  std::vector<const Node*> actions_;
};

}  // namespace

Domain parseDomain(const std::string& text, const std::string& filename) {
  Reader r(text, filename);
  Node top = r.readTop();
  DomainParser p(r);
  Domain d = p.parse(top);
  d.filename = filename;
  return d;
}

Problem parseProblem(const std::string& text, const std::string& filename, const Domain& domain) {
  Reader r(text, filename);
  Node top = r.readTop();
  DomainParser p(r);
  p.problem_mode_ = true;
  for (const auto& pr : domain.predicates) p.preds_[pr.name] = pr.parameters.size();
  p.types_.insert("object");
  for (const auto& t : domain.types) p.types_.insert(t.name);
  for (const auto& c : domain.constants) p.names_.insert(c.name);

  Problem pb;
  pb.filename = filename;
  if (!p.isHead(top, "define")) p.fail(top, "expected '(define (problem NAME) ...)', found " + Checker::show(top));
  if (top.kids.size() < 2 || !p.isHead(top.kids[1], "problem") || top.kids[1].kids.size() != 2) {
    if (top.kids.size() >= 2 && p.isHead(top.kids[1], "domain"))
      p.fail(top.kids[1], "expected a problem, found a domain (are the domain and problem files swapped?)");
    p.fail(top.kids.size() < 2 ? top : top.kids[1], "expected '(problem NAME)' after 'define'");
  }
  pb.name = p.name(top.kids[1].kids[1], "a problem name");
  const Node* init = nullptr;
  const Node* goal = nullptr;
  for (std::size_t i = 2; i < top.kids.size(); ++i) {
    const Node& sec = top.kids[i];
    if (!sec.is_list || sec.kids.empty() || sec.kids[0].is_list)
      p.fail(sec, "expected a section such as '(:objects ...)', '(:init ...)' or '(:goal ...)', found " +
                      Checker::show(sec));
    const std::string& h = sec.kids[0].text;
    if (h == ":domain") {
      if (sec.kids.size() != 2) p.fail(sec, "expected '(:domain NAME)'");
      pb.domain_name = p.name(sec.kids[1], "a domain name");
      if (pb.domain_name != domain.name)
        p.fail(sec.kids[1], "this problem is for domain '" + pb.domain_name + "' but the domain given is '" +
                                domain.name + "'");
    } else if (h == ":requirements") {
      p.requirements(sec, pb.requirements);
    } else if (h == ":objects") {
      auto objs = p.typedList(sec, 1, false, "an object name");
      for (const auto& o : objs) {
        p.checkTypes(sec, o.types);
        p.names_.insert(o.name);
        pb.objects.push_back(o);
      }
    } else if (h == ":init") {
      init = &sec;
    } else if (h == ":goal") {
      if (sec.kids.size() != 2) p.fail(sec, "expected '(:goal FORMULA)' with one formula");
      goal = &sec;
    } else if (h == ":metric") {
      p.fail(sec, "'(:metric ...)' is not supported (action costs / numeric fluents)");
    } else if (h == ":constraints") {
      p.fail(sec, "'(:constraints ...)' is not supported");
    } else {
      p.fail(sec.kids[0], "expected one of :domain :requirements :objects :init :goal, found '" + h + "'");
    }
  }
  if (pb.domain_name.empty()) p.fail(top, "expected a '(:domain NAME)' section");
  if (!goal) p.fail(top, "expected a '(:goal ...)' section");
  Scope none;
  if (init) {
    std::set<Atom> seen;
    for (std::size_t i = 1; i < init->kids.size(); ++i) {
      const Node& a = p.list(init->kids[i], "a ground atom '(PREDICATE OBJECT ...)'");
      if (p.isHead(a, "not")) continue;  // closed world: false anyway
      if (p.isHead(a, "=")) p.fail(a, "numeric or equality facts in ':init' are not supported");
      Atom at = p.atomic(a, none);
      if (seen.insert(at).second) pb.init.push_back(at);
    }
  }
  pb.goal = p.formula(goal->kids[1], none, true);
  return pb;
}

Domain loadDomain(const std::filesystem::path& path) {
  return parseDomain(readFile(path), path.string());
}

Problem loadProblem(const std::filesystem::path& path, const Domain& domain) {
  return parseProblem(readFile(path), path.string(), domain);
}

}  // namespace octoclear::pddl

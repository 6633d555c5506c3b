// Parser, writer and plan I/O on hand-written PDDL with known contents and precise errors.
#include <gtest/gtest.h>

#include "octoclear/pddl/pddl.h"
#include "octoclear/world_model/error.h"
#include "pddl_test_domains.h"

using namespace octoclear::pddl;
namespace tasks = octoclear::test::pddl_tasks;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const octoclear::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PddlParser, ReadsStripsTypingCaseInsensitive) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  EXPECT_EQ(d.name, "line");
  ASSERT_EQ(d.actions.size(), 1u);
  EXPECT_EQ(d.actions[0].name, "move");
  ASSERT_EQ(d.actions[0].parameters.size(), 2u);
  EXPECT_EQ(d.actions[0].parameters[1].name, "?to");
  EXPECT_EQ(d.actions[0].parameters[1].types, std::vector<std::string>{"cell"});
  EXPECT_EQ(d.actions[0].precondition.kind, FormulaKind::And);
  EXPECT_EQ(d.actions[0].precondition.children.size(), 3u);
  EXPECT_EQ(d.predicates.size(), 3u);
  Problem p = parseProblem(tasks::lineProblem(3), "p.pddl", d);
  EXPECT_EQ(p.objects.size(), 4u);
  EXPECT_EQ(p.init.size(), 7u);
  EXPECT_EQ(p.goal.kind, FormulaKind::Atom);
  EXPECT_EQ(p.goal.atom.args, std::vector<std::string>{"c3"});
}

TEST(PddlParser, ReadsAdlEitherConstants) {
  Domain d = parseDomain(tasks::kAdlDomain, "lamps.pddl");
  EXPECT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].name, "hall");
  const ActionSchema* flip = d.findAction("flip-all");
  ASSERT_NE(flip, nullptr);
  EXPECT_EQ(flip->effect.kind, EffectKind::Forall);
  EXPECT_EQ(flip->effect.children[0].kind, EffectKind::When);
  const ActionSchema* check = d.findAction("check");
  ASSERT_NE(check, nullptr);
  EXPECT_EQ(check->precondition.children[0].kind, FormulaKind::Forall);
  EXPECT_EQ(check->precondition.children[0].children[0].kind, FormulaKind::Imply);
  EXPECT_EQ(check->precondition.children[1].kind, FormulaKind::Exists);
  Domain e = parseDomain("(define (domain e) (:types a b - object c - (either a b)) "
                         "(:predicates (p ?x - (either a c))) (:action n :parameters (?x - (either a b)) :effect (p ?x)))",
                         "e.pddl");
  EXPECT_EQ(e.types[2].types, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(e.predicates[0].parameters[0].types, (std::vector<std::string>{"a", "c"}));
}

TEST(PddlParser, WriterRoundTrips) {
  for (const char* text : {tasks::kLineDomain, tasks::kAdlDomain}) {
    Domain d = parseDomain(text, "d.pddl");
    Domain d2 = parseDomain(writeDomain(d), "written.pddl");
    EXPECT_TRUE(d == d2) << writeDomain(d);
  }
  Domain d = parseDomain(tasks::kAdlDomain, "d.pddl");
  Problem p = parseProblem(tasks::kAdlProblem, "p.pddl", d);
  Problem p2 = parseProblem(writeProblem(p), "written.pddl", d);
  EXPECT_TRUE(p == p2) << writeProblem(p);
}

TEST(PddlParser, ErrorsNameFileLineColumn) {
  // Unbalanced parenthesis: reported at the '(' that is never closed.
  EXPECT_EQ(errorOf([] { parseDomain("(define (domain x)\n  (:predicates (p)\n", "x.pddl"); }),
            "x.pddl:3:1: expected ')' to close the '(' opened at line 2, column 3, found the end of the file");
  // Undeclared predicate in a precondition.
  EXPECT_EQ(errorOf([] {
              parseDomain("(define (domain x)\n (:predicates (p))\n (:action a :parameters ()\n   :precondition (q) :effect (p)))",
                          "x.pddl");
            }),
            "x.pddl:4:19: predicate 'q' is not declared in ':predicates'");
  // Wrong arity.
  EXPECT_EQ(errorOf([] {
              parseDomain("(define (domain x) (:predicates (p ?a))\n (:action a :parameters (?y) :effect (p ?y ?y)))", "x.pddl");
            }),
            "x.pddl:2:38: predicate 'p' takes 1 argument(s), found 2");
  // Unbound variable.
  EXPECT_EQ(errorOf([] {
              parseDomain("(define (domain x) (:predicates (p ?a))\n (:action a :parameters (?y) :effect (p ?z)))", "x.pddl");
            }),
            "x.pddl:2:41: variable '?z' is not a parameter or a quantified variable here");
  // Undeclared object in a problem.
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  EXPECT_EQ(errorOf([&] { parseProblem("(define (problem p) (:domain line)\n (:objects c0 - cell)\n (:init (at c9)) (:goal (at c0)))", "p.pddl", d); }),
            "p.pddl:3:13: object 'c9' is not declared in ':objects' or the domain's ':constants'");
  // Domain name mismatch.
  EXPECT_NE(errorOf([&] { parseProblem("(define (problem p) (:domain other) (:goal (and)))", "p.pddl", d); })
                .find("p.pddl:1:30: this problem is for domain 'other'"),
            std::string::npos);
  // Stray text after the end.
  EXPECT_EQ(errorOf([] { parseDomain("(define (domain x)) )", "x.pddl"); }),
            "x.pddl:1:21: expected the end of the file after the closing ')' of 'define', found ')'");
  EXPECT_EQ(errorOf([] { parseDomain("", "x.pddl"); }), "x.pddl:1:1: expected '(define ...)', found the end of the file");
}

TEST(PddlParser, UnsupportedFeaturesAreRejected) {
  EXPECT_EQ(errorOf([] { parseDomain("(define (domain x)\n (:requirements :strips :action-costs))", "x.pddl"); })
                .rfind("x.pddl:2:25: requirement ':action-costs' is not supported", 0),
            0u);
  for (const char* req : {":fluents", ":durative-actions", ":derived-predicates", ":timed-initial-literals",
                          ":preferences", ":constraints", ":numeric-fluents"}) {
    const std::string msg = errorOf([&] { parseDomain(std::string("(define (domain x) (:requirements ") + req + "))", "x.pddl"); });
    EXPECT_NE(msg.find("is not supported"), std::string::npos) << msg;
  }
  EXPECT_EQ(errorOf([] { parseDomain("(define (domain x) (:requirements :foo))", "x.pddl"); }),
            "x.pddl:1:35: unknown requirement ':foo'");
  EXPECT_EQ(errorOf([] { parseDomain("(define (domain x) (:functions (total-cost)))", "x.pddl"); }),
            "x.pddl:1:20: '(:functions ...)' (numeric fluents / action costs) is not supported");
  EXPECT_EQ(errorOf([] {
              parseDomain("(define (domain x) (:predicates (p))\n (:action a :parameters () :effect (increase (total-cost) 1)))", "x.pddl");
            }),
            "x.pddl:2:37: numeric effect 'increase' is not supported (:action-costs / :fluents)");
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  EXPECT_EQ(errorOf([&] { parseProblem("(define (problem p) (:domain line) (:goal (at c0))\n (:metric minimize (total-cost)))", "p.pddl", d); }),
            "p.pddl:2:2: '(:metric ...)' is not supported (action costs / numeric fluents)");
}

TEST(PddlPlanIo, FormatsAndParsesIpcAndFfOutput) {
  Plan plan{{"move", {"c0", "c1"}}, {"move", {"c1", "c2"}}};
  const std::string text = formatPlan(plan);
  EXPECT_EQ(text, "(move c0 c1)\n(move c1 c2)\n; cost = 2 (unit cost)\n");
  EXPECT_EQ(parsePlan(text, "plan"), plan);
  EXPECT_EQ(parsePlan("; comment\n0.000: (MOVE C0 C1) [1]\n\n  (move c1 c2)\n", "plan"), plan);
  EXPECT_EQ(errorOf([] { parsePlan("(move c0 c1)\nmove c1 c2\n", "plan.txt"); }),
            "plan.txt:2:1: expected a plan step '(ACTION ARG ...)', found 'move c1 c2'");
  EXPECT_EQ(errorOf([] { parsePlan("(move c0 c1\n", "plan.txt"); }),
            "plan.txt:1:12: expected ')' to close the step opened at column 1");
  const std::string ff =
      "ff: parsing domain file\n\nff: found legal plan as follows\n\nstep    0: MOVE C0 C1\n        1: MOVE C1 C2\n     \n"
      "time spent:    0.00 seconds\n";
  EXPECT_EQ(parseFfOutput(ff), plan);
  EXPECT_TRUE(parseFfOutput("ff: goal can be simplified to FALSE. No plan will solve it\n").empty());
}

}  // namespace

// The PDDL reader against the lexical grammar (names, variables, '-' typing, comments) and
// its limits: nesting depth, and grounding that obeys the time and memory budgets.
#include <gtest/gtest.h>

#include <string>

#include "octoclear/pddl/pddl.h"
#include "octoclear/world_model/error.h"

namespace pddl = octoclear::pddl;

namespace {
const char* kDomain = R"(
(define (domain glued)
  (:requirements :strips :typing)
  (:types room ball)
  (:predicates (at-robby?r - room) (at?b - ball?r - room) (free);no space before this comment
               (carry ?b -ball))
  (:action pick
    :parameters (?b -ball ?r - room)
    :precondition (and (at?b?r) (at-robby ?r) (free))
    :effect (and (carry?b) (not (at ?b ?r)) (not (free)))))
)";
const char* kProblem = R"(
(define (problem glued-1) (:domain glued)
  (:objects r1 - room b1 - ball)
  (:init (at-robby r1) (free) (at b1 r1))
  (:goal (carry b1)))
)";

std::string errorOf(const std::string& domain) {
  try {
    (void)pddl::parseDomain(domain, "d.pddl");
  } catch (const octoclear::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PddlReader, VariablesAndTypesGluedToNamesAreSeparateTokens) {
  const pddl::Domain d = pddl::parseDomain(kDomain, "d.pddl");
  const pddl::Problem p = pddl::parseProblem(kProblem, "p.pddl", d);
  ASSERT_NE(d.findPredicate("at"), nullptr);
  EXPECT_EQ(d.findPredicate("at")->parameters.size(), 2u);
  EXPECT_EQ(d.findPredicate("carry")->parameters.size(), 1u);
  pddl::SearchConfig c;
  c.timeout_s = 10;
  const pddl::SolveResult r = pddl::solve(d, p, c);
  ASSERT_EQ(r.status, pddl::SolveStatus::Solved);
  EXPECT_EQ(r.plan.size(), 1u);
  EXPECT_TRUE(pddl::validatePlan(d, p, r.plan).valid);
}

TEST(PddlReader, DeepNestingIsAnErrorWithLineAndColumn) {
  const std::string deep = "(define (domain d) (:predicates " + std::string(30000, '(') + std::string(30000, ')') + "))";
  const std::string m = errorOf(deep);
  EXPECT_EQ(m.rfind("d.pddl:1:", 0), 0u) << m;
  EXPECT_NE(m.find("parentheses nested more than 500 deep"), std::string::npos) << m;
  EXPECT_NE(errorOf(std::string(100000, '(')).find("nested more than"), std::string::npos);
}

TEST(PddlGrounding, ObeysTheTimeAndMemoryBudgets) {
  // One action with 6 parameters over 100 objects: 10^12 bindings, which no budget allows.
  std::string domain =
      "(define (domain big) (:requirements :strips) (:predicates (p ?x) (done))"
      " (:action a :parameters (?a ?b ?c ?d ?e ?f)"
      " :precondition (and (p ?a) (p ?b) (p ?c) (p ?d) (p ?e) (p ?f)) :effect (done)))";
  std::string objects, init;
  for (int i = 0; i < 100; ++i) {
    objects += " o" + std::to_string(i);
    init += " (p o" + std::to_string(i) + ")";
  }
  const std::string problem =
      "(define (problem bigp) (:domain big) (:objects" + objects + ") (:init" + init + ") (:goal (done)))";
  const pddl::Domain d = pddl::parseDomain(domain, "big_d.pddl");
  const pddl::Problem p = pddl::parseProblem(problem, "big_p.pddl", d);
  pddl::SearchConfig c;
  c.timeout_s = 0.5;
  c.memory_limit_mb = 1 << 20;
  EXPECT_EQ(pddl::solve(d, p, c).status, pddl::SolveStatus::Timeout);
  c.timeout_s = 120;
  c.memory_limit_mb = 16;
  const pddl::SolveResult r = pddl::solve(d, p, c);
  EXPECT_EQ(r.status, pddl::SolveStatus::OutOfMemory);
  EXPECT_NE(r.message.find("memory budget of 16 MiB"), std::string::npos) << r.message;
}

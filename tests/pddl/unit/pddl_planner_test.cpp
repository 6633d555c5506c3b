// Grounding, search and validation on hand-written tasks with known plan lengths.
#include <gtest/gtest.h>

#include "octoclear/pddl/pddl.h"
#include "octoclear/world_model/error.h"
#include "pddl_test_domains.h"

using namespace octoclear::pddl;
namespace tasks = octoclear::test::pddl_tasks;

namespace {

SearchConfig cfg(const std::string& planner) {
  SearchConfig c;
  c.planner = planner;
  c.timeout_s = 30;
  return c;
}

TEST(PddlPlanner, LineHasKnownShortestPlan) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(7), "p.pddl", d);
  for (const char* planner : {"ff", "gbfs", "astar"}) {
    SolveResult r = solve(d, p, cfg(planner));
    ASSERT_EQ(r.status, SolveStatus::Solved) << planner << ": " << r.message;
    EXPECT_EQ(r.plan.size(), 7u) << planner;
    EXPECT_TRUE(validatePlan(d, p, r.plan).valid) << planner;
    EXPECT_EQ(r.plan.front(), (PlanStep{"move", {"c0", "c1"}}));
  }
  // Static facts are compiled away: 8 fluent facts (at ci), 14 move actions.
  GroundedTask t(d, p);
  EXPECT_EQ(t.numFacts(), 8u);
  EXPECT_EQ(t.numActions(), 14u);
}

TEST(PddlPlanner, BlockedLineIsUnsolvable) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(5, 3), "p.pddl", d);
  for (const char* planner : {"ff", "astar"}) {
    SolveResult r = solve(d, p, cfg(planner));
    EXPECT_EQ(r.status, SolveStatus::Unsolvable) << planner;
    EXPECT_TRUE(r.plan.empty());
  }
}

// Relaxed-solvable but unsolvable: proving it needs the complete search.
TEST(PddlPlanner, UnsolvableBeyondRelaxationIsProven) {
  const char* dom = R"((define (domain oneway) (:requirements :strips :negative-preconditions)
    (:predicates (a) (b) (used))
    (:action get-a :parameters () :precondition (not (used)) :effect (and (a) (used)))
    (:action get-b :parameters () :precondition (not (used)) :effect (and (b) (used)))))";
  Domain d = parseDomain(dom, "oneway.pddl");
  Problem p = parseProblem("(define (problem p) (:domain oneway) (:goal (and (a) (b))))", "p.pddl", d);
  SolveResult r = solve(d, p, cfg("ff"));
  EXPECT_EQ(r.status, SolveStatus::Unsolvable) << r.message;
  EXPECT_TRUE(r.stats.ehc_failed);
  EXPECT_EQ(solve(d, p, cfg("astar")).status, SolveStatus::Unsolvable);
}

TEST(PddlPlanner, AdlQuantifiersConditionalEffectsDisjunction) {
  Domain d = parseDomain(tasks::kAdlDomain, "lamps.pddl");
  Problem p = parseProblem(tasks::kAdlProblem, "p.pddl", d);
  SolveResult a = solve(d, p, cfg("astar"));
  ASSERT_EQ(a.status, SolveStatus::Solved) << a.message;
  // flip-all kitchen, check kitchen, leave kitchen, flip-all hall, leave hall.
  EXPECT_EQ(a.plan.size(), 5u) << formatPlan(a.plan);
  EXPECT_TRUE(validatePlan(d, p, a.plan).valid);
  SolveResult f = solve(d, p, cfg("ff"));
  ASSERT_EQ(f.status, SolveStatus::Solved) << f.message;
  ValidationResult v = validatePlan(d, p, f.plan);
  EXPECT_TRUE(v.valid) << v.reason << "\n" << formatPlan(f.plan);
  // A broken lamp in the kitchen can never be switched on: check kitchen is impossible,
  // kitchen is not marked, so the goal is unreachable.
  Problem q = p;
  q.init.push_back({"broken", {"l1"}});
  EXPECT_EQ(solve(d, q, cfg("ff")).status, SolveStatus::Unsolvable);
}

TEST(PddlPlanner, DisjunctiveGoal) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(6), "p.pddl", d);
  p.goal = parseProblem("(define (problem q) (:domain line) (:objects c0 c1 c2 c3 c4 c5 c6 - cell) (:goal (or (at c6) (at c2))))",
                        "q.pddl", d).goal;
  for (const char* planner : {"ff", "astar"}) {
    SolveResult r = solve(d, p, cfg(planner));
    ASSERT_EQ(r.status, SolveStatus::Solved);
    EXPECT_TRUE(validatePlan(d, p, r.plan).valid);
    if (std::string(planner) == "astar") {
      EXPECT_EQ(r.plan.size(), 2u);
    }
  }
}

TEST(PddlValidator, SaysWhichStepFailsAndWhy) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(3, 2), "p.pddl", d);
  ValidationResult v = validatePlan(d, p, {{"move", {"c0", "c1"}}, {"move", {"c1", "c2"}}});
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 1);
  EXPECT_EQ(v.reason, "step 2 (move c1 c2): precondition not satisfied: (blocked c2) is true but must be false");
  v = validatePlan(d, p, {{"move", {"c0", "c1"}}});
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, -1);
  EXPECT_EQ(v.reason, "the goal does not hold after the last step: (at c3) is false");
  v = validatePlan(d, p, {{"jump", {"c0"}}});
  EXPECT_EQ(v.reason, "step 1 (jump c0): domain 'line' has no action 'jump'");
  v = validatePlan(d, p, {{"move", {"c0", "c9"}}});
  EXPECT_EQ(v.reason, "step 1 (move c0 c9): 'c9' is not an object of the problem");
  v = validatePlan(d, p, {{"move", {"c0"}}});
  EXPECT_EQ(v.reason, "step 1 (move c0): action 'move' takes 2 argument(s), the step gives 1");
  v = validatePlan(d, p, {{"move", {"c1", "c2"}}});
  EXPECT_EQ(v.reason, "step 1 (move c1 c2): precondition not satisfied: (at c1) is false");
}

TEST(PddlGroundedTask, ResolvesFromChangedInitialStatesWithoutRegrounding) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(6), "p.pddl", d);
  GroundedTask t(d, p);
  SolveResult r0 = t.solve(cfg("ff"));
  ASSERT_EQ(r0.status, SolveStatus::Solved);
  EXPECT_EQ(r0.plan.size(), 6u);
  // Start at c4 instead: same statics, fluent fact inside the grounding.
  std::vector<Atom> init;
  for (const auto& a : p.init)
    if (a.predicate != "at") init.push_back(a);
  init.push_back({"at", {"c4"}});
  EXPECT_TRUE(t.covers(init));
  SolveResult r1 = t.solve(init, cfg("ff"));
  ASSERT_EQ(r1.status, SolveStatus::Solved);
  EXPECT_FALSE(r1.stats.regrounded);
  EXPECT_EQ(r1.plan.size(), 2u);
  Problem p1 = p;
  p1.init = init;
  EXPECT_TRUE(validatePlan(d, p1, r1.plan).valid);
  // Block c5 (a static fact changes): regrounds and finds the goal unreachable.
  init.push_back({"blocked", {"c5"}});
  EXPECT_FALSE(t.covers(init));
  SolveResult r2 = t.solve(init, cfg("ff"));
  EXPECT_TRUE(r2.stats.regrounded);
  EXPECT_EQ(r2.status, SolveStatus::Unsolvable);
  // Unknown predicate: an error, not a silent regrounding.
  EXPECT_THROW(t.solve({{"att", {"c0"}}}, cfg("ff")), octoclear::Error);
}

TEST(PddlGroundedTask, VaryingPredicatesNeverRegroundd) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(6), "p.pddl", d);
  GroundingOptions o;
  o.varying_predicates = {"blocked"};
  GroundedTask t(d, p, o);
  std::vector<Atom> init = p.init;
  init.push_back({"blocked", {"c5"}});
  EXPECT_TRUE(t.covers(init));
  SolveResult r = t.solve(init, cfg("ff"));
  EXPECT_FALSE(r.stats.regrounded);
  EXPECT_EQ(r.status, SolveStatus::Unsolvable);
  init.pop_back();
  r = t.solve(init, cfg("ff"));
  ASSERT_EQ(r.status, SolveStatus::Solved);
  EXPECT_EQ(r.plan.size(), 6u);
  o.varying_predicates = {"nosuch"};
  EXPECT_THROW(GroundedTask(d, p, o), octoclear::Error);
}

// Four-operator blocks world (the IPC 2000 encoding).
constexpr const char* kBlocksDomain = R"((define (domain bw) (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x) :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action put-down :parameters (?x) :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
  (:action stack :parameters (?x ?y) :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
  (:action unstack :parameters (?x ?y) :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y))))))";

TEST(PddlPlanner, GoalAgendaOrdersATowerBottomUp) {
  // Tower a-b-c-d (a at the bottom) to be inverted; the goals are listed top first. Once
  // (on a b) holds, b cannot be moved without undoing it, so the agenda must build the new
  // tower bottom up: (on c d), then (on b c), then (on a b). The shortest plan has 8 steps
  // (unstack d, put it down, move c onto d, b onto c, a onto b).
  Domain d = parseDomain(kBlocksDomain, "bw.pddl");
  Problem p = parseProblem("(define (problem inv) (:domain bw) (:objects a b c d)"
                           " (:init (ontable a) (on b a) (on c b) (on d c) (clear d) (handempty))"
                           " (:goal (and (on a b) (on b c) (on c d))))", "inv.pddl", d);
  SolveResult r = solve(d, p, cfg("ff"));
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_EQ(r.stats.goal_agenda_entries, 3u);
  EXPECT_FALSE(r.stats.ehc_failed);
  EXPECT_TRUE(validatePlan(d, p, r.plan).valid);
  EXPECT_EQ(r.plan.size(), 8u);
  SolveResult opt = solve(d, p, cfg("astar"));
  ASSERT_EQ(opt.status, SolveStatus::Solved);
  EXPECT_EQ(opt.plan.size(), 8u);
  // Independent goals (two blocks each put on the table) are not split into entries.
  Problem q = parseProblem("(define (problem flat) (:domain bw) (:objects a b c)"
                           " (:init (ontable a) (on b a) (on c b) (clear c) (handempty))"
                           " (:goal (and (ontable b) (ontable c))))", "flat.pddl", d);
  SolveResult rq = solve(d, q, cfg("ff"));
  ASSERT_EQ(rq.status, SolveStatus::Solved) << rq.message;
  EXPECT_EQ(rq.stats.goal_agenda_entries, 0u);
  EXPECT_EQ(rq.plan.size(), 4u);
  EXPECT_TRUE(validatePlan(d, q, rq.plan).valid);
}

TEST(PddlPlanner, BudgetsAreStatusesAndSearchIsDeterministic) {
  // 22 switches; `finish` needs s0 on but the goal needs s0 off, and nothing turns a switch
  // off. The relaxation is solvable, so the complete search must visit all 2^21 states with
  // s0 off before it can prove the goal unreachable: it runs out of budget first.
  std::string dom = "(define (domain sw) (:requirements :strips :negative-preconditions) (:types s) "
                    "(:predicates (on ?x - s) (done)) (:constants s0 - s)"
                    "(:action finish :parameters () :precondition (on s0) :effect (done))"
                    "(:action flip :parameters (?x - s) :precondition (not (on ?x)) :effect (on ?x)))";
  Domain d = parseDomain(dom, "sw.pddl");
  std::string objs, goal;
  for (int i = 1; i < 22; ++i) objs += " s" + std::to_string(i), goal += " (on s" + std::to_string(i) + ")";
  Problem p = parseProblem("(define (problem p) (:domain sw) (:objects" + objs + " - s) (:goal (and" + goal + " (done) (not (on s0)))))", "p.pddl", d);
  SearchConfig c = cfg("gbfs");
  c.timeout_s = 0.2;
  SolveResult r = solve(d, p, c);
  EXPECT_EQ(r.status, SolveStatus::Timeout) << r.message;
  c.timeout_s = 30;
  c.memory_limit_mb = 1;
  r = solve(d, p, c);
  EXPECT_EQ(r.status, SolveStatus::OutOfMemory) << r.message;
  // Determinism: same plan twice.
  Domain ld = parseDomain(tasks::kAdlDomain, "lamps.pddl");
  Problem lp = parseProblem(tasks::kAdlProblem, "p.pddl", ld);
  EXPECT_EQ(solve(ld, lp, cfg("ff")).plan, solve(ld, lp, cfg("ff")).plan);
  EXPECT_THROW(solve(ld, lp, cfg("nosuch")), octoclear::Error);
}

}  // namespace

// Many more atoms than the grounder's first atom table holds (it grows several times while
// grounding): every cell, every move and the one shortest plan are still found.
namespace {
TEST(PddlPlanner, LongLineGroundsEveryAtomThroughTableGrowth) {
  Domain d = parseDomain(tasks::kLineDomain, "line.pddl");
  Problem p = parseProblem(tasks::lineProblem(300), "p.pddl", d);
  GroundedTask t(d, p);
  EXPECT_EQ(t.numFacts(), 301u);
  EXPECT_EQ(t.numActions(), 600u);
  SolveResult r = solve(d, p, cfg("ff"));
  ASSERT_EQ(r.status, SolveStatus::Solved) << r.message;
  EXPECT_EQ(r.plan.size(), 300u);
  EXPECT_TRUE(validatePlan(d, p, r.plan).valid);
}
}  // namespace

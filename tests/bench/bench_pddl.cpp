// Kernels of the embedded planner: grounding + search from scratch versus re-solving a
// GroundedTask from a changed initial state (what the TAMP loop does), on a grid task that
// needs no shared data. Whole-suite figures come from `octoclear pddl bench` (docs/pddl.md).
#include <benchmark/benchmark.h>

#include <string>

#include "octoclear/pddl/pddl.h"

using namespace octoclear::pddl;

namespace {

const char* kGrid = R"((define (domain grid)
  (:requirements :strips :typing :negative-preconditions)
  (:types cell)
  (:predicates (at ?c - cell) (adj ?a ?b - cell) (wall ?c - cell))
  (:action move :parameters (?a ?b - cell)
    :precondition (and (at ?a) (adj ?a ?b) (not (wall ?b)))
    :effect (and (not (at ?a)) (at ?b)))))";

std::string cell(int x, int y) { return "c" + std::to_string(x) + "-" + std::to_string(y); }

std::string gridProblem(int n) {
  std::string s = "(define (problem g) (:domain grid) (:objects";
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y) s += " " + cell(x, y);
  s += " - cell) (:init (at " + cell(0, 0) + ")";
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y) {
      if (x + 1 < n) s += " (adj " + cell(x, y) + " " + cell(x + 1, y) + ") (adj " + cell(x + 1, y) + " " + cell(x, y) + ")";
      if (y + 1 < n) s += " (adj " + cell(x, y) + " " + cell(x, y + 1) + ") (adj " + cell(x, y + 1) + " " + cell(x, y) + ")";
      if (x == n / 2 && y > 0) s += " (wall " + cell(x, y) + ")";
    }
  s += ") (:goal (at " + cell(n - 1, n - 1) + ")))";
  return s;
}

void BM_GroundAndSolve(benchmark::State& state) {
  const Domain d = parseDomain(kGrid, "grid.pddl");
  const Problem p = parseProblem(gridProblem(static_cast<int>(state.range(0))), "g.pddl", d);
  SearchConfig c;
  for (auto _ : state) {
    SolveResult r = solve(d, p, c);
    benchmark::DoNotOptimize(r.plan.size());
  }
}
BENCHMARK(BM_GroundAndSolve)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_GroundedTaskResolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Domain d = parseDomain(kGrid, "grid.pddl");
  const Problem p = parseProblem(gridProblem(n), "g.pddl", d);
  GroundingOptions o;
  o.varying_predicates = {"wall"};
  GroundedTask t(d, p, o);
  SearchConfig c;
  std::vector<Atom> init = p.init;
  int k = 0;
  for (auto _ : state) {
    // Move the start along the first column: a small change of the initial state.
    for (auto& a : init)
      if (a.predicate == "at") a.args = {cell(0, k % n)};
    ++k;
    SolveResult r = t.solve(init, c);
    benchmark::DoNotOptimize(r.plan.size());
  }
}
BENCHMARK(BM_GroundedTaskResolve)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

#pragma once
// Small hand-written PDDL tasks with known answers, shared by the pddl unit tests.
#include <string>

namespace octoclear::test::pddl_tasks {

// A line of cells c0..cN; the robot moves one cell per step; a cell may be blocked.
inline const char* kLineDomain = R"(
; a robot on a line of cells
(define (domain LINE)
  (:requirements :strips :typing :negative-preconditions)
  (:types cell)
  (:predicates (at ?c - cell) (next ?a ?b - cell) (blocked ?c - cell))
  (:action MOVE
    :parameters (?from ?to - cell)
    :precondition (and (at ?from) (next ?from ?to) (not (blocked ?to)))
    :effect (and (not (at ?from)) (at ?to))))
)";

inline std::string lineProblem(int n, int blocked = -1, int goal = -1) {
  std::string s = "(define (problem line-" + std::to_string(n) + ") (:domain line)\n (:objects";
  for (int i = 0; i <= n; ++i) s += " c" + std::to_string(i);
  s += " - cell)\n (:init (at c0)";
  for (int i = 0; i < n; ++i) {
    s += " (next c" + std::to_string(i) + " c" + std::to_string(i + 1) + ")";
    s += " (next c" + std::to_string(i + 1) + " c" + std::to_string(i) + ")";
  }
  if (blocked >= 0) s += " (blocked c" + std::to_string(blocked) + ")";
  s += ")\n (:goal (at c" + std::to_string(goal < 0 ? n : goal) + ")))\n";
  return s;
}

// ADL: a switchboard. `flip-all` turns every lamp of a room on (forall/when); `check` needs
// all lamps of a room on (forall precondition) and some helper present (exists); `leave`
// needs the room checked or marked (or).
inline const char* kAdlDomain = R"(
(define (domain lamps)
  (:requirements :adl :typing)
  (:types room lamp - thing helper)
  (:constants hall - room)
  (:predicates (in ?l - lamp ?r - room) (on ?l - lamp) (checked ?r - room) (present ?h - helper ?r - room)
               (marked ?r - room) (left ?r - room) (broken ?l - lamp))
  (:action flip-all
    :parameters (?r - room)
    :precondition (not (checked ?r))
    :effect (forall (?l - lamp) (when (and (in ?l ?r) (not (broken ?l))) (on ?l))))
  (:action check
    :parameters (?r - room)
    :precondition (and (forall (?l - lamp) (imply (in ?l ?r) (on ?l)))
                       (exists (?h - helper) (present ?h ?r)))
    :effect (checked ?r))
  (:action leave
    :parameters (?r - room)
    :precondition (or (checked ?r) (marked ?r))
    :effect (and (left ?r) (when (= ?r hall) (marked hall)))))
)";

inline const char* kAdlProblem = R"(
(define (problem lamps-1) (:domain lamps)
  (:objects kitchen - room l1 l2 l3 - lamp bob - helper)
  (:init (in l1 kitchen) (in l2 kitchen) (in l3 hall) (present bob kitchen) (marked hall))
  (:goal (and (left kitchen) (left hall) (on l3))))
)";

}  // namespace octoclear::test::pddl_tasks

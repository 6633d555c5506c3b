#pragma once
/// Reading PDDL: domains and problems with :strips, :typing (with `either`), constants,
/// :negative-preconditions, :equality, :disjunctive-preconditions, :existential-preconditions,
/// :universal-preconditions, :quantified-preconditions, :conditional-effects and :adl.
/// Names are case-insensitive (stored lower case); `;` starts a comment.
/// Every error is an octoclear::Error of the form "FILE:LINE:COL: what was expected, what was
/// found"; requirements outside the list above (:action-costs, :fluents, :durative-actions,
/// :derived-predicates, ...) are rejected as "not supported".
#include <filesystem>
#include <string>

#include "octoclear/pddl/task.h"

namespace octoclear::pddl {

/// Parses a domain from `text`; `filename` is only used in messages. Throws octoclear::Error.
Domain parseDomain(const std::string& text, const std::string& filename);

/// Parses a problem for `domain` from `text` (objects, predicates and types are checked
/// against the domain). Throws octoclear::Error.
Problem parseProblem(const std::string& text, const std::string& filename, const Domain& domain);

/// Reads and parses a domain file. Throws octoclear::Error (unreadable file or bad PDDL).
Domain loadDomain(const std::filesystem::path& path);

/// Reads and parses a problem file for `domain`. Throws octoclear::Error.
Problem loadProblem(const std::filesystem::path& path, const Domain& domain);

}  // namespace octoclear::pddl

// What the validator tests share: loading a benchmark task (or skipping with a WARN when
// the benchmark folder is absent), the hand-written plans in tests/data/plans, and a small
// ADL domain written inline so that the semantics tests run everywhere.
#pragma once

#include <catch2/catch.hpp>
#include <optional>
#include <string>

#include "parser/parser.h"
#include "tests/support/test_support.h"
#include "validate/validator.h"

namespace mars::test {

inline std::optional<pddl::ParsedTask> load_benchmark(const std::string& domain,
                                                      const std::string& problem) {
  auto root = benchmarks_dir();
  if (!root) {
    WARN("benchmarks folder not found (set MARS_BENCHMARKS_DIR): skipped " << domain << " "
                                                                           << problem);
    return std::nullopt;
  }
  return pddl::load_task((*root / domain / "domain.pddl").string(),
                         (*root / domain / (problem + ".pddl")).string());
}

inline std::string plan_path(const std::string& name) {
  return (source_dir() / "tests" / "data" / "plans" / name).string();
}
inline std::string plan_text(const std::string& name) { return read_text(plan_path(name)); }

// Replaces the first occurrence of `from` in `text` (which must contain it).
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// True when some reason line contains `needle`.
inline bool has_reason(const validate::ValidationIssue& issue, const std::string& needle) {
  for (const auto& r : issue.reasons)
    if (r.find(needle) != std::string::npos) return true;
  return false;
}

// A small ADL domain: typing with a subtype, a constant, equality, or, imply, exists,
// forall, conditional effects that read the old state, delete-then-add, action costs.
inline const char* kAdlDomain = R"(
(define (domain adl-test)
  (:requirements :adl :typing :action-costs)
  (:types robot room box - object  heavy - box)
  (:constants hall - room)
  (:predicates (at ?r - robot ?x - room) (in ?b - box ?x - room) (light ?x - room)
               (marked ?x - room) (flag) (other))
  (:functions (total-cost) - number (distance ?a ?b - room) - number)
  (:action go
    :parameters (?r - robot ?from ?to - room)
    :precondition (and (at ?r ?from) (not (= ?from ?to)) (or (light ?to) (= ?to hall)))
    :effect (and (not (at ?r ?from)) (at ?r ?to) (increase (total-cost) (distance ?from ?to))))
  (:action sweep
    :parameters (?r - robot ?x - room)
    :precondition (and (at ?r ?x) (forall (?b - box) (not (in ?b ?x)))
                       (exists (?y - room) (marked ?y)))
    :effect (and (marked ?x) (increase (total-cost) 2)))
  (:action toggle
    :parameters ()
    :effect (and (when (flag) (not (flag))) (when (not (flag)) (flag)) (when (flag) (other))))
  (:action mark-lit
    :parameters (?r - robot)
    :precondition (imply (flag) (other))
    :effect (forall (?x - room) (when (light ?x) (marked ?x))))
  (:action flip
    :parameters ()
    :effect (and (not (flag)) (flag)))
  (:action lock
    :parameters (?x - room)
    :precondition (and (not (exists (?b - box) (in ?b ?x))) (not (or (marked ?x) (flag))))
    :effect (marked ?x))
  (:action push
    :parameters (?r - robot ?b - box ?x - room)
    :precondition (and (at ?r ?x) (in ?b ?x) (exists (?h - heavy) (= ?h ?b)))
    :effect (not (in ?b ?x)))
)
)";

inline const char* kAdlProblem = R"(
(define (problem adl-test-1)
  (:domain adl-test)
  (:objects r1 - robot a b c d - room b1 - box h1 - heavy)
  (:init (at r1 a) (light a) (light b) (light c) (in b1 b) (in h1 c) (marked c)
         (= (distance a b) 3) (= (distance b a) 3) (= (distance a hall) 1) (= (distance hall c) 5)
         (= (total-cost) 0))
  (:goal (and (marked a) (at r1 hall)))
  (:metric minimize (total-cost)))
)";

struct InlineTask {
  pddl::Domain domain;
  pddl::Problem problem;
};

inline InlineTask adl_task(const char* problem = kAdlProblem) {
  return {pddl::parse_domain(kAdlDomain, "adl-domain.pddl"),
          pddl::parse_problem(problem, "adl-problem.pddl")};
}

}  // namespace mars::test

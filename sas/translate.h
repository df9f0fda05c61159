// PDDL -> SAS+: normalization, grounding by relaxed reachability, invariant synthesis,
// variables from mutex groups, operators, then Fast Downward's simplifications (unreachable
// values, variables irrelevant to the goal). A pure function of the parsed task.
#pragma once

#include <string>
#include <vector>

#include "core/limits.h"
#include "parser/ast.h"
#include "sas/task.h"

namespace mars::sas {

struct TranslateOptions {
  // Predicates kept as state variables although no operator changes them (and kept through
  // the relevance analysis), so that a reactive planner can model exogenous changes.
  std::vector<std::string> keep_static_predicates;
};

struct PhaseTime {
  std::string phase;  // "normalize", "ground", "invariants", "variables", "operators", "simplify"
  double seconds = 0;
};

struct TranslationFigures {
  std::vector<PhaseTime> phases;
  long long reachable_atoms = 0;        // fluent atoms reached by the relaxed exploration
  long long reachable_actions = 0;      // ground actions reached
  long long invariant_candidates = 0;   // lifted candidates examined
  long long invariants = 0;             // lifted invariants proven
  long long contradictory_actions = 0;  // reached, precondition contradicts itself: dropped
  long long noop_operators = 0;         // no effect can change the state: dropped
  long long operators = 0;              // in the final task
  long long variables = 0;
  long long mutex_groups = 0;
};

struct TranslationResult {
  Task task;
  TranslationFigures figures;
  // The goal is not relaxed-reachable (or contradicts a mutex, or simplifies to false):
  // `task` is then Fast Downward's trivially unsolvable task (one variable, goal unreachable).
  bool proven_unsolvable = false;
  std::string unsolvable_reason;
};

// Throws UnsupportedError for what mars does not model (numeric fluents beyond action
// costs, derived predicates), InputError for ill-formed tasks, and checks `limits`.
TranslationResult translate(const pddl::Domain& domain, const pddl::Problem& problem,
                            const TranslateOptions& options, ResourceLimits& limits);

}  // namespace mars::sas

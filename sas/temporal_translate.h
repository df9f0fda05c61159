// PDDL 2.1 durative actions -> sas::TemporalTask (sas/temporal_task.h). Each durative action
// is grounded as its start and its end snap action over one relaxed exploration (an end is
// reached once its start is, with its at-end and over-all conditions); invariant synthesis
// sees a running action as holding the atom its start took (so that `at start (not (at ?r
// ?from))` and `at end (at ?r ?to)` keep the rover at one place); then variables, operators
// and Fast Downward's simplifications as for a classical task, a durative action's snaps
// kept or dropped together and its over-all condition counted as a condition.
#pragma once

#include <string>

#include "core/limits.h"
#include "parser/ast.h"
#include "sas/temporal_task.h"
#include "sas/translate.h"

namespace mars::sas {

// Whether the domain has durative actions (then it is translated here, not by `translate`).
bool is_temporal(const pddl::Domain& domain);

struct TemporalTranslation {
  TemporalTask temporal;  // temporal.task passes sas::validate, the whole validate_temporal
  TranslationFigures figures;
  // As TranslationResult: the goal is not relaxed-reachable, and `temporal.task` is Fast
  // Downward's trivially unsolvable task (no durative actions).
  bool proven_unsolvable = false;
  std::string unsolvable_reason;
};

// Throws InputError (exit 31) for a duration that is negative or uses a function without a
// value in :init (at the duration's place in the domain), UnsupportedError (34) as
// `translate`, and checks `limits`.
TemporalTranslation translate_temporal_task(const pddl::Domain& domain,
                                            const pddl::Problem& problem,
                                            const TranslateOptions& options,
                                            ResourceLimits& limits);
// The task alone.
TemporalTask translate_temporal(const pddl::Domain& domain, const pddl::Problem& problem,
                                const TranslateOptions& options, ResourceLimits& limits);

}  // namespace mars::sas

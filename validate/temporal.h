// Validating a temporal plan (PDDL 2.1 durative actions) on the PDDL task itself, with the
// semantics of VAL (`Validate -t EPSILON`), which it must agree with on every plan:
// - each durative step starting at t with duration d is two happenings, its start at t and
//   its end at t + d; d must be the domain's duration to within epsilon;
// - happenings closer than epsilon / 10 to the first of them are one happening: its actions'
//   conditions (at start, at end, preconditions) are read in the state before it, then all
//   their deletes, then all their adds; two of its actions interfere (a mutex) when one adds
//   or deletes an atom another reads or deletes or adds the other way, as VAL's ownership
//   check says;
// - a running action's over-all condition must hold after each happening from its start's to
//   the last before its end (the open interval), the goal after the last happening;
// - the first failure stops the run: its step, reason and time go into the report.
#pragma once

#include "parser/ast.h"
#include "validate/plan_reader.h"
#include "validate/validator.h"

namespace mars::validate {

// Steps without a time get 1, 2, 3, ... (as VAL gives them); a durative step without a
// duration has none, which fails its duration. Throws UnsupportedError as validate_plan.
ValidationReport validate_temporal_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                                        const ParsedPlan& plan, double epsilon = 0.001);

}  // namespace mars::validate

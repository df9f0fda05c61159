// The plan validator: executes a plan on the PDDL task itself (sets of ground atoms, ADL
// semantics), not on the SAS+ translation, so that it catches translation and search bugs.
// On failure the report says which step failed, the action, and which conditions are false.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "parser/ast.h"
#include "validate/plan_reader.h"

namespace mars::validate {

enum class IssueKind {
  UnknownAction,   // no action of that name in the domain
  WrongArity,      // wrong number of arguments
  UnknownObject,   // an argument is neither a problem object nor a domain constant
  WrongType,       // an argument's type does not fit the parameter's
  NotApplicable,   // the precondition is false in the state before the step
  BadCost,         // a cost term without a value in :init
  GoalNotReached,  // the goal is false at the end
  CostMismatch,    // the plan file's reported cost differs from the computed cost
  // Temporal plans (validate/temporal.h):
  BadDuration,       // the step's duration is not the domain's (or none, or undefined)
  InvariantFalse,    // an over-all condition is false while its action runs
  Mutex,             // two happenings at one time interfere
  MakespanMismatch,  // plan.json's "makespan" differs from the plan's
};
// "unknown-action", "not-applicable", ... (used in the JSON report)
const char* to_string(IssueKind kind);

struct ValidationIssue {
  IssueKind kind = IssueKind::NotApplicable;
  int step = 0;         // 1-based plan step; 0 for the goal / the cost
  std::string action;   // "(navigate rover-a w2 w1)"; empty for goal / cost
  int line = 0;         // line of the step in the plan file; 0 when unknown
  std::string message;  // one line: "precondition of (navigate rover-a w2 w1) is false"
  std::vector<std::string> reasons;  // "(at rover-a w1) is false", "for ?b = c: (clear c) is false"
  std::optional<double> time;        // temporal plans: when it fails
};

struct ValidationReport {
  bool valid = false;
  std::string plan_file;
  int plan_length = 0;                  // steps in the plan
  int steps_executed = 0;               // steps applied before the first failure (all when valid)
  bool unit_cost = true;                // no `:metric`: cost = number of steps
  double cost = 0;                      // cost of the executed steps
  std::optional<double> reported_cost;  // what the plan file claims, when it says
  // Execution stops at the first step that fails; goal and cost are checked only when
  // every step was applied (so there is at most one issue of a step, then goal and cost).
  std::vector<ValidationIssue> issues;
  // A temporal plan (the domain has durative actions): its makespan (the time of its last
  // happening, as far as it was executed), the epsilon it was checked with, and plan.json's
  // "makespan" when it states one. steps_executed counts the steps whose every happening ran.
  bool temporal = false;
  double makespan = 0;
  double epsilon = 0;
  std::optional<double> reported_makespan;

  // "valid, 11 steps, cost 11" ("valid, 3 steps, makespan 16.002"), or the issues in
  // readable form (several lines).
  std::string to_text() const;
};

// "5.000", "13.002", "2.0005": times with three decimals, more when they have more.
std::string time_text(double t);

// Validates `steps` on the task; never throws for a wrong plan (that is the report), only
// mars::UnsupportedError for PDDL the validator cannot evaluate (numeric fluents other than
// total-cost). `reported_cost`, when given, is compared with the computed cost.
// To check a path from another state (a repair from an observed state), pass a copy of the
// problem whose `init` lists that state's true atoms (and its goal, e.g. the plan's kernel).
ValidationReport validate_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                               const std::vector<PlanStep>& steps,
                               std::optional<double> reported_cost = std::nullopt);

// The one-call helper for tests and tools: parses `plan_text` (IPC text or plan.json
// content, told apart by content; `file_name` is only for messages) and validates it,
// comparing the reported cost. Throws mars::InputError when the plan text is malformed.
//   auto report = validate::validate_plan_text(task.domain, task.problem, ipc_text, "p01.plan");
//   CHECK(report.valid); CHECK(report.cost == 11);  // report.to_text() says why when not
// A domain with durative actions gets the temporal validation (validate/temporal.h) with
// `epsilon` (VAL's -t); a classical one ignores the plan's times and durations, as before.
ValidationReport validate_plan_text(const pddl::Domain& domain, const pddl::Problem& problem,
                                    const std::string& plan_text, const std::string& file_name,
                                    double epsilon = 0.001);

}  // namespace mars::validate

// A PDDL task executed one step at a time, with the validator's semantics (ground atoms,
// full ADL, deletes before adds): what `mars validate` runs a whole plan on, and the true
// world a simulation keeps (the world can also be changed from outside: an exogenous
// event sets an atom, a static one included).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "parser/ast.h"
#include "validate/plan_reader.h"
#include "validate/validator.h"

namespace mars::validate {

class Execution {
 public:
  // The state starts as the problem's :init. Throws UnsupportedError as validate_plan.
  Execution(const pddl::Domain& domain, const pddl::Problem& problem);
  ~Execution();
  Execution(Execution&&) noexcept;

  // Applies `step` (plan step number `number`, 1-based, for messages) and returns nullopt,
  // or leaves the state as it was and returns why not (unknown action, arguments, a false
  // precondition with its reasons, an undefined cost).
  std::optional<ValidationIssue> apply(const PlanStep& step, int number);
  double last_cost() const;  // what the last applied step added to the cost
  bool unit_cost() const;    // no :metric: each step costs 1

  // nullopt when the goal holds, else the issue with the reasons (step 0).
  std::optional<ValidationIssue> goal_issue(const std::string& message);
  bool goal_holds() { return !goal_issue("").has_value(); }

  // An event from outside: `atom` "(pred a b)" made true or false. Throws InputError for an
  // unknown predicate or object, or a wrong arity.
  void set_atom(const std::string& atom, bool value);
  std::vector<std::string> true_atoms() const;  // "(at rover-a w1)", in interning order

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mars::validate

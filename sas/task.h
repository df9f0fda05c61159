// The SAS+ task: finite-domain variables, operators with (conditional) effects, costs,
// initial state, goal and mutex groups. It is what translation produces, what output.sas
// holds, and the only thing the planner and the reactive planner read: no PDDL behind it.
// Value names follow Fast Downward ("Atom at(rover0, waypoint1)", "NegatedAtom ...",
// "<none of those>"), so a PDDL atom can always be mapped back onto a variable.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mars::sas {

struct Fact {
  int var = 0;
  int value = 0;
  friend bool operator==(const Fact&, const Fact&) = default;
  friend auto operator<=>(const Fact&, const Fact&) = default;
};

struct Variable {
  std::string name;  // "var3"
  int axiom_layer = -1;
  std::vector<std::string> values;  // value names, one per value
  int domain_size() const { return static_cast<int>(values.size()); }
};

// One effect `var := value`, applied when all of `conditions` hold in the state the
// operator is applied in (an empty list: unconditional).
struct Effect {
  std::vector<Fact> conditions;
  int var = 0;
  int value = 0;
  friend bool operator==(const Effect&, const Effect&) = default;
};

struct Operator {
  std::string name;                 // "navigate rover0 waypoint1 waypoint2" (FD style)
  std::vector<Fact> preconditions;  // sorted by var, at most one per var
  std::vector<Effect> effects;      // sorted by (var, conditions)
  int cost = 1;
  // Not part of output.sas: the compiled-away atoms this operator's grounding relied on
  // (top-level static preconditions, and preconditions on variables that turned out
  // constant). static_true indexes Task::static_atoms (must hold), static_false indexes
  // Task::static_false_atoms (must not hold). An observation that contradicts one of them
  // disables the operator.
  std::vector<int> static_true;
  std::vector<int> static_false;
  friend bool operator==(const Operator&, const Operator&) = default;
};

struct MutexGroup {
  std::vector<Fact> facts;
  friend bool operator==(const MutexGroup&, const MutexGroup&) = default;
};

struct Task {
  bool use_metric = false;  // true when action costs are used (`:metric minimize (total-cost)`)
  std::vector<Variable> variables;
  std::vector<MutexGroup> mutex_groups;
  std::vector<int> initial_state;  // one value per variable
  std::vector<Fact> goal;          // sorted by var
  std::vector<Operator> operators;

  // Not part of output.sas (all empty when read from one); they let an observed state be
  // read the way a user gives it (docs/ts-format.md, "Observed states"):
  // - static_atoms: atoms true in the PDDL initial state that no operator changes, compiled
  //   away, as "(pred a b)": those of static predicates, then fluent atoms whose variable
  //   turned out constant;
  // - static_false_atoms: atoms false in the initial state that some operator relied on
  //   being false (a negative static precondition, or a constant negated value);
  // - static_predicates: the predicates no action changes (type predicates excluded);
  // - irrelevant_atoms: reachable fluent atoms whose variables were dropped as irrelevant
  //   to the goal (an observation may list them; they are ignored).
  std::vector<std::string> static_atoms;
  std::vector<std::string> static_false_atoms;
  std::vector<std::string> static_predicates;
  std::vector<std::string> irrelevant_atoms;

  int num_variables() const { return static_cast<int>(variables.size()); }
  int num_operators() const { return static_cast<int>(operators.size()); }
};

// Checks the invariants every stage relies on (indices in range, one value per variable
// in the initial state, sorted preconditions and goal, costs >= 0). Throws
// mars::InternalError naming the first violation.
void validate(const Task& task);

// Why `value_name` cannot be the name of a value (a reader's check: later stages turn
// "Atom p(a, b)" into the atom "(p a b)"), or "" when it can: "Atom NAME(ARGS)",
// "NegatedAtom NAME(ARGS)" whose atom reads as one, or "<none of those>".
std::string bad_value_name(const std::string& value_name);
// Why `atom` is not an atom in the canonical form "(p a b)", or "".
std::string bad_atom_text(const std::string& atom);

// "Atom at(rover0, waypoint1)" -> "(at rover0 waypoint1)"; "NegatedAtom p()" -> "(not (p))";
// "<none of those>" and other names are returned unchanged.
std::string value_name_to_pddl(const std::string& value_name);

}  // namespace mars::sas

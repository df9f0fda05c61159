// The PDDL abstract syntax tree: what the parser produces and everything downstream reads.
// Names are stored lower-cased (PDDL is case-insensitive); every node keeps the location
// of its opening token so that semantic checks and later stages can point at the source.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mars::pddl {

struct Location {
  int line = 0;    // 1-based; 0 = unknown
  int column = 0;  // 1-based
};

// `?x - (either a b)` or `obj - type`. An untyped name has the single type "object".
struct TypedName {
  std::string name;                // "?x" keeps its '?'
  std::vector<std::string> types;  // one entry, or several for (either ...)
  Location location;
};

struct Term {
  enum class Kind { Variable, Constant };
  Kind kind = Kind::Constant;
  std::string name;  // variables keep their '?'
  Location location;
};

// (pred t1 .. tn); for an equality condition `(= a b)` the predicate is "=".
struct Atom {
  std::string predicate;
  std::vector<Term> args;
  Location location;
};

struct Condition {
  enum class Kind { And, Or, Not, Imply, Exists, Forall, Atom, Equals };
  Kind kind = Kind::And;  // an empty And is "true", e.g. `(and)` or `()`
  Location location;
  pddl::Atom atom;                   // Atom, Equals (two args)
  std::vector<Condition> children;   // And, Or: any; Not, Exists, Forall: 1; Imply: 2
  std::vector<TypedName> variables;  // Exists, Forall
};

// A numeric expression: in an `increase` effect or the metric a number or a function term;
// in a duration also arithmetic over those (only durations accept Arithmetic).
struct NumericExpr {
  enum class Kind { Number, Function, Arithmetic };
  Kind kind = Kind::Number;
  double number = 0;
  pddl::Atom function;  // (road-length ?a ?b), (total-cost)
  char op = 0;          // Arithmetic: '+', '-', '*', '/'; '-' with one operand negates
  std::vector<NumericExpr> operands;  // Arithmetic: one or more
  Location location;
};

struct Effect {
  enum class Kind { And, Add, Delete, Forall, When, Increase };
  Kind kind = Kind::And;
  Location location;
  pddl::Atom atom;                   // Add, Delete
  std::vector<Effect> children;      // And: any; Forall, When: 1
  std::vector<TypedName> variables;  // Forall
  std::vector<Condition> condition;  // When: exactly 1
  pddl::Atom target;                 // Increase: (total-cost)
  NumericExpr amount;                // Increase
};

struct Requirement {
  std::string name;  // ":typing"
  Location location;
};

struct PredicateDecl {
  std::string name;
  std::vector<TypedName> parameters;
  Location location;
};

struct FunctionDecl {
  std::string name;
  std::vector<TypedName> parameters;
  std::string result_type = "number";
  Location location;
};

struct Action {
  std::string name;
  std::vector<TypedName> parameters;
  std::optional<TypedName> agent;         // MA-PDDL `:agent ?a - type`, when given
  std::optional<Condition> precondition;  // absent = true
  std::optional<Effect> effect;           // absent = no effect
  Location location;
};

// The action's parameters as a ground action lists its arguments: MA-PDDL's `:agent`
// first, then `:parameters` ("(navigate rover0 w1 w2)" for `:agent ?r` and (?from ?to)).
inline std::vector<TypedName> all_parameters(const Action& action) {
  std::vector<TypedName> out;
  if (action.agent) out.push_back(*action.agent);
  out.insert(out.end(), action.parameters.begin(), action.parameters.end());
  return out;
}

// PDDL 2.1 (level 3) `:durative-action`: the conditions and effects split by when they hold
// or happen. `(forall ...)` and `(when ...)` around timed parts are pushed inside them, so
// each part is an ordinary condition or effect (an empty And when the action has none).
struct DurativeAction {
  std::string name;
  std::vector<TypedName> parameters;
  std::optional<TypedName> agent;  // MA-PDDL `:agent`, as for Action
  NumericExpr duration;            // `(= ?duration E)`: E, over numbers and static functions
  Location duration_location;      // the `(= ?duration ...)`
  Condition at_start, over_all, at_end;
  Effect start_effect, end_effect;
  Location location;
};

inline std::vector<TypedName> all_parameters(const DurativeAction& action) {
  std::vector<TypedName> out;
  if (action.agent) out.push_back(*action.agent);
  out.insert(out.end(), action.parameters.begin(), action.parameters.end());
  return out;
}

struct Domain {
  std::string file;  // path it was read from, for messages
  std::string name;
  Location location;
  std::vector<Requirement> requirements;
  std::vector<TypedName> types;  // `name - parent`; parent "object" when none given
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<FunctionDecl> functions;
  std::vector<Action> actions;                   // instantaneous (`:action`)
  std::vector<DurativeAction> durative_actions;  // `:durative-action`, in file order
  // Fast Downward's leniencies the parser applied, "file:line:col: message" each
  // (parser/leniencies.h).
  std::vector<std::string> leniencies;
};

// (= (f c1 c2) 5) in :init
struct FunctionValue {
  pddl::Atom function;  // ground
  double value = 0;
  Location location;
};

// `(total-time)`: PDDL 2.1's built-in makespan, the metric temporal problems minimize.
inline bool is_total_time(const NumericExpr& e) {
  return e.kind == NumericExpr::Kind::Function && e.function.predicate == "total-time" &&
         e.function.args.empty();
}

struct Metric {
  bool minimize = true;
  NumericExpr expression;
  Location location;
};

struct Problem {
  std::string file;
  std::string name;
  Location location;
  std::string domain_name;
  Location domain_name_location;
  std::vector<Requirement> requirements;
  std::vector<TypedName> objects;
  std::vector<pddl::Atom> init;  // ground atoms (args are constants)
  // `(not (p a))` in :init: false anyway (closed world); kept only to be checked, as Fast
  // Downward does, against the true facts.
  std::vector<pddl::Atom> init_false;
  std::vector<FunctionValue> init_values;
  std::optional<Condition> goal;
  std::optional<Metric> metric;
  std::vector<std::string> leniencies;  // as Domain::leniencies
};

}  // namespace mars::pddl

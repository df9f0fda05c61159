// The normalized, still lifted task the grounder works on: names interned to ints, types
// as static predicates, preconditions split into conjunctive branches (disjunctions become
// several branches, existentials become parameters), universal conditions kept as formulas
// to be expanded over the objects at grounding, conditional effects with conjunctive
// conditions. Built by `normalize` from the PDDL AST.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "parser/ast.h"
#include "sas/translate.h"

namespace mars::sas::lifted {

inline constexpr int kEquality = 0;  // predicate id of `=`

struct Term {
  int id = 0;  // variable index (in the action's variable table) or object id
  bool var = false;
  friend bool operator==(const Term&, const Term&) = default;
};

struct Atom {
  int pred = 0;
  std::vector<Term> args;
};

struct Literal {
  Atom atom;
  bool negated = false;
};

// A condition in negation normal form (negations only on literals).
struct Formula {
  enum class Kind { And, Or, Lit, Forall, Exists };
  Kind kind = Kind::And;  // an empty And is true, an empty Or false
  Literal lit;
  std::vector<Formula> children;
  std::vector<int> vars;  // Forall / Exists: the quantified variables
};

// One conjunctive alternative of a condition.
struct Conjunction {
  std::vector<Literal> literals;
  std::vector<Formula> universals;  // expanded over objects when grounded
  std::vector<int> extra_vars;      // existential variables turned into parameters
};

struct Effect {
  std::vector<int> vars;  // forall variables and existentials of the condition
  Conjunction condition;  // extra_vars already moved into `vars`
  Literal literal;        // add (negated = false) or delete
};

struct CostTerm {
  bool is_function = false;
  double number = 0;
  std::string function;  // a static function, looked up in the initial values
  std::vector<Term> args;
};

// A duration `(= ?duration E)` with the action's variables: evaluated at grounding from the
// static function values of the problem.
struct DurationExpr {
  pddl::NumericExpr::Kind kind = pddl::NumericExpr::Kind::Number;
  double number = 0;
  std::string function;
  std::vector<Term> args;
  char op = 0;
  std::vector<DurationExpr> operands;
  pddl::Location location;  // in the domain file
};

// Which part of a durative action a branch is: its start or its end snap action.
enum class Snap { None, Start, End };

struct DurativeInfo {
  std::string name;      // the PDDL action name
  int num_external = 0;  // its parameters (the agent first): variables 0 .. num_external-1
  DurationExpr duration;
  std::vector<int> start_branches, end_branches;  // indices into Task::actions
};

// One branch of an action: the action with one disjunct of its precondition. A durative
// action has start branches (precondition: at start; effects: at start) and end branches
// (precondition: at end; invariant: over all; effects: at end) over one variable table.
struct ActionBranch {
  std::string name;           // the PDDL action name
  int action_index = 0;       // index in the domain's actions (or durative actions)
  int num_external = 0;       // the PDDL parameters: variables 0 .. num_external-1
  std::vector<int> var_type;  // per variable: a type predicate id
  std::vector<int> params;    // bound by grounding: the PDDL parameters, then existentials
  std::vector<Literal> precondition;
  std::vector<Formula> universals;
  std::vector<Effect> effects;
  std::vector<CostTerm> cost;  // summed
  Snap snap = Snap::None;
  int durative = -1;               // index into Task::durative for a snap branch
  std::vector<Literal> invariant;  // End: the over-all condition (one disjunct of it)
  std::vector<Formula> invariant_universals;
};

struct Task {
  std::vector<std::string> predicate_names;  // [0] = "="
  std::vector<int> predicate_arity;
  std::vector<char> is_type_predicate;
  std::vector<char> is_fluent;  // changed by some effect, or kept static on request
  std::vector<char> is_kept_static;
  std::unordered_map<std::string, int> predicate_index;
  std::vector<std::string> object_names;
  std::unordered_map<std::string, int> object_index;
  std::vector<std::vector<int>> type_objects;  // by predicate id (type predicates only)

  std::vector<Atom> init;                                   // ground; includes type atoms
  std::unordered_map<std::string, double> function_values;  // "(f a b)" -> value
  Formula goal;
  std::vector<int> goal_var_type;  // type predicate per quantified goal variable
  std::vector<ActionBranch> actions;
  bool use_metric = false;
  // normalize_temporal only: the durative actions (their branches come after the
  // instantaneous actions' in `actions`) and the file their durations are read from.
  std::vector<DurativeInfo> durative;
  std::string domain_file;
};

// Throws UnsupportedError for numeric fluents beyond total-cost. The domain's durative
// actions are left out (a classical task is all `normalize` makes).
Task normalize(const pddl::Domain& domain, const pddl::Problem& problem,
               const TranslateOptions& options);
// The same with each durative action as its start and end branches (sas/temporal_translate.h).
Task normalize_temporal(const pddl::Domain& domain, const pddl::Problem& problem,
                        const TranslateOptions& options);

}  // namespace mars::sas::lifted

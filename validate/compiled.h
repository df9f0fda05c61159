// Actions, conditions and effects compiled against a World: variables become slots of a
// binding array and constants become object ids, so that evaluating a condition needs no
// string look-up. Internal to validate/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "parser/ast.h"
#include "validate/world.h"

namespace mars::validate {

struct CTerm {
  int slot = -1;    // a variable's slot, or
  int object = -1;  // a constant's object id
  std::string name;
};

struct CAtom {
  int symbol = -1;  // predicate or function id
  std::vector<CTerm> args;
};

struct CVariable {
  int slot = 0;
  std::string name;                           // "?b"
  std::vector<std::string> types;             // declared type(s)
  const std::vector<int>* objects = nullptr;  // candidates, from World::objects_of
};

struct CCondition {
  pddl::Condition::Kind kind = pddl::Condition::Kind::And;
  CAtom atom;  // Atom; Equals uses its two args
  std::vector<CCondition> children;
  std::vector<CVariable> variables;  // Exists, Forall
};

struct CEffect {
  pddl::Effect::Kind kind = pddl::Effect::Kind::And;
  CAtom atom;  // Add, Delete
  std::vector<CEffect> children;
  std::vector<CVariable> variables;   // Forall
  std::vector<CCondition> condition;  // When: one
  // Increase of (total-cost): by a number, or by a function term from :init.
  bool amount_is_function = false;
  double amount = 0;
  CAtom amount_function;
};

struct CAction {
  std::string name;
  std::vector<CVariable> parameters;  // slots 0..n-1
  int num_slots = 0;                  // parameters plus every quantified variable
  std::optional<CCondition> precondition;
  std::optional<CEffect> effect;
};

// A duration: a number, a function term of :init, or arithmetic over them.
struct CNumeric {
  pddl::NumericExpr::Kind kind = pddl::NumericExpr::Kind::Number;
  double number = 0;
  CAtom function;
  char op = 0;
  std::vector<CNumeric> operands;
};

// A PDDL 2.1 durative action: its conditions and effects by time, and its duration.
struct CDurative {
  std::string name;
  std::vector<CVariable> parameters;  // slots 0..n-1
  int num_slots = 0;
  CCondition at_start, over_all, at_end;
  CEffect start_effect, end_effect;
  CNumeric duration;
};

// Throws mars::InputError for a variable or constant the PDDL does not declare (the parser
// normally reports these first) and mars::UnsupportedError for numeric fluents.
CAction compile_action(World& world, const pddl::Action& action, const std::string& file);
CDurative compile_durative_action(World& world, const pddl::DurativeAction& action,
                                  const std::string& file);
CCondition compile_goal(World& world, const pddl::Condition& goal, const std::string& file,
                        int& num_slots);

}  // namespace mars::validate

// Evaluating compiled conditions and effects (validate/compiled.h) on a state of ground
// atoms with PDDL semantics, and explaining in words why a condition is false. Internal.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "validate/compiled.h"
#include "validate/world.h"

namespace mars::validate {

using State = std::vector<char>;   // one flag per interned atom; ids past the end are false
using Binding = std::vector<int>;  // slot -> object id; -1 = unbound

// What an action's effect does in a state: adds and deletes (applied deletes first, then
// adds) and the cost it adds to total-cost.
struct EffectOutcome {
  std::vector<int> adds, deletes;
  double cost = 0;
  std::vector<std::string> cost_errors;  // cost terms without a value in :init
};

class Evaluator {
 public:
  explicit Evaluator(World& world) : world_(world) {}

  bool holds(const CCondition& c, const State& state, Binding& binding);
  // Appends lines saying why `c` (false in `state`) is false; nested reasons are indented.
  void explain(const CCondition& c, const State& state, Binding& binding, int depth,
               std::vector<std::string>& out);
  // `c` in PDDL syntax with bound variables replaced by their objects.
  std::string text(const CCondition& c, Binding& binding);

  // Evaluates every `when` condition in `state` (the state before the action).
  void collect(const CEffect& e, const State& state, Binding& binding, EffectOutcome& out);

  // What VAL's ownership check walks (validate/temporal.cpp): every ground atom `c` reads,
  // quantifiers expanded, equalities left out; the atoms are interned.
  void atoms_read(const CCondition& c, Binding& binding, std::vector<int>& out);
  // The effect's atoms in VAL's order at each level (adds, deletes, the `when`s whose
  // condition holds in `state`, then the foralls): `when_read(atoms)` with the atoms of a
  // condition that holds before its effects, `touch(add, atom)` for each; either returning
  // false stops the walk, and then walk_effects returns false.
  bool walk_effects(const CEffect& e, const State& state, Binding& binding,
                    const std::function<bool(const std::vector<int>&)>& when_read,
                    const std::function<bool(bool add, int atom)>& touch);
  // A duration's value, or nullopt with `undefined` set to the function term without one.
  std::optional<double> value(const CNumeric& e, const Binding& binding, std::string& undefined);
  std::string text(const CNumeric& e, const Binding& binding);

 private:
  // The ground tuple of `atom` under `binding`, in a scratch buffer valid until the next call.
  std::span<const int> ground(const CAtom& atom, const Binding& binding);
  bool atom_true(const CAtom& atom, const State& state, const Binding& binding);
  int term_value(const CTerm& t, const Binding& binding) const {
    return t.slot >= 0 ? binding[t.slot] : t.object;
  }
  std::string term_text(const CTerm& t, const Binding& binding) const;
  std::string bindings_text(const std::vector<CVariable>& vars, const Binding& binding) const;

  // " (true: (at rover-a w2))" for a false (at rover-a w1): the true atoms of the same
  // predicate with the same first argument, for arity >= 2; "" when there are none.
  std::string true_instead(std::span<const int> tuple, const State& state);

  World& world_;
  std::vector<int> scratch_;
  // (predicate, first argument) -> interned atoms, built on the first explanation that needs it.
  std::unordered_map<std::uint64_t, std::vector<int>> by_first_argument_;
  int indexed_atoms_ = 0;
};

}  // namespace mars::validate

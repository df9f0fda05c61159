// Grounding by relaxed reachability: a Datalog-style fixpoint from the initial state (each
// action and each add effect is a rule; new atoms trigger the rules they occur in, which
// are joined against the atoms known so far through per-argument indexes), then the
// reachable actions instantiated into STRIPS operators with conditional effects, static
// atoms evaluated away.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/limits.h"
#include "sas/lifted.h"

namespace mars::sas::ground {

// Ground atoms interned to ids: flat argument storage and an open-addressing hash index.
class AtomTable {
 public:
  explicit AtomTable(std::vector<int> arity) : arity_(std::move(arity)) { slots_.assign(1024, -1); }
  int find(int pred, const int* args) const;
  // Returns the id; `inserted` tells whether it is new.
  int insert(int pred, const int* args, bool& inserted);
  int size() const { return static_cast<int>(pred_.size()); }
  int pred(int id) const { return pred_[id]; }
  const int* args(int id) const { return data_.data() + offset_[id]; }
  int arity_of(int pred) const { return arity_[pred]; }
  void add_predicate(int arity) { arity_.push_back(arity); }

 private:
  std::uint64_t hash(int pred, const int* args) const;
  void grow();
  std::vector<int> arity_;
  std::vector<int> pred_;
  std::vector<std::uint32_t> offset_;
  std::vector<int> data_;
  std::vector<int> slots_;
};

// A literal on a ground atom: atom * 2 + (negated ? 1 : 0).
inline int lit_of(int atom, bool negated) { return atom * 2 + (negated ? 1 : 0); }
inline int lit_atom(int lit) { return lit >> 1; }
inline bool lit_negated(int lit) { return (lit & 1) != 0; }

struct Effect {
  std::vector<int> condition;  // literals, sorted
  int atom = 0;
  int lifted = 0;  // index of the lifted effect in its action branch
};

struct Operator {
  std::string name;  // "navigate rover0 waypoint1 waypoint2" ("... [start]" for a snap)
  int branch = 0;
  // A snap operator of a durative action: which snap, the instance (the same id for the
  // start and the end of one ground durative action), its duration and, for the end, the
  // over-all condition (literals, sorted) it must keep from its start to its end.
  lifted::Snap snap = lifted::Snap::None;
  int instance = -1;
  double duration = 0;
  std::vector<int> invariant;
  std::vector<int> binding;       // object per branch variable (-1 where not bound)
  std::vector<int> precondition;  // literals, sorted, no contradiction
  std::vector<Effect> adds, dels;
  int cost = 1;
  // The static atoms the grounding relied on (top-level preconditions): ids of true ones,
  // and "(pred a b)" texts of those required false (absent from the atom table).
  std::vector<int> static_true;
  std::vector<std::string> static_false;
};

struct Grounding {
  explicit Grounding(std::vector<int> arity) : atoms(std::move(arity)) {}
  AtomTable atoms;                // static, type, fluent and action atoms
  int num_predicates = 0;         // predicates of the lifted task (action atoms come after)
  std::vector<int> fluent_atoms;  // reachable atoms of fluent predicates, in derivation order
  std::vector<char> in_init;      // by atom id
  std::vector<Operator> operators;
  long long reachable_actions = 0;
  // Reached actions dropped because their instantiated precondition contradicts itself.
  long long contradictory_actions = 0;
  bool goal_reachable = true;
  std::vector<int> goal;  // literals, sorted
  // normalize_temporal tasks: per instance id (see Operator::instance), its durative action
  // and its name without the snap ("navigate rover0 waypoint1 waypoint2").
  std::vector<int> instance_durative;
  std::vector<std::string> instance_name;
};

Grounding ground(const lifted::Task& task, ResourceLimits& limits);

// "at(rover0, waypoint1)" as Fast Downward prints it (used for value names).
std::string atom_fd_name(const lifted::Task& task, const AtomTable& atoms, int atom);
// "(at rover0 waypoint1)"
std::string atom_pddl_name(const lifted::Task& task, const AtomTable& atoms, int atom);

}  // namespace mars::sas::ground

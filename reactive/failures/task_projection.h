// A PDDL state of a GroundModel read as a state of a SAS+ task, by the rule of observed
// states (docs/ts-format.md, reactive/observation/observation.h), so that a state an event
// produces is the state an agent observes after it: each variable takes the value whose
// atom holds, or its "none of those" / negated value when none does; atoms of variables
// the translator dropped are ignored. The task cannot hold a state with two values of a
// variable, or none where it has no such value, or a reachable atom the translator never
// reached; nor, for T', one that changes an atom the task compiled away as static and an
// operator relies on (an observation of it disables operators: T' holds no such state).
// And a state the task holds may still break one of its mutex groups.
#pragma once

#include <string>
#include <vector>

#include "reactive/failures/ground_model.h"
#include "sas/task.h"

namespace mars::reactive {

struct Projection {
  enum class Kind {
    Inside,        // a state of the task
    BrokenStatic,  // a world the domain allows, which breaks an atom compiled away as static
    Outside,       // not a state of the task
    MutexBroken,   // a state of the task that breaks one of its mutex groups
  };
  Kind kind = Kind::Inside;
  std::vector<int> values;  // Inside (and BrokenStatic, MutexBroken): one value per variable
  std::string why;          // otherwise: the reason, for messages
};

class TaskProjection {
 public:
  // `task` and `ground` must outlive the projection.
  TaskProjection(const sas::Task& task, const GroundModel& ground);

  // `state` read on the task: it is a state whose values are `base` (a state of the task)
  // changed by `changes`; only what changed is looked at.
  Projection project(const std::vector<int>& base, const AtomState& state,
                     const std::vector<AtomChange>& changes) const;
  // The values of `state` on the task's variables alone (no check of the other atoms):
  // for a state known to be one of the task's (the plan's own states).
  std::vector<int> values_of(const AtomState& state) const;
  // Writes `values` into `state`: each variable's atoms as its value says (the other atoms
  // of `state` stay as they are).
  void write(const std::vector<int>& values, AtomState& state) const;

 private:
  enum class Atom : char { Other, Value, StaticTrue, StaticFalse, Irrelevant, Unreached };
  int read_variable(int var, const AtomState& state) const;  // -1: no value fits
  std::string mutex_violation(const std::vector<int>& values, const std::vector<int>& vars) const;

  const sas::Task& task_;
  const GroundModel& ground_;
  std::vector<Atom> atom_kind_;                // by atom of the ground model
  std::vector<int> atom_var_;                  // Value: its variable
  std::vector<char> relied_on_;                // StaticTrue / StaticFalse: an operator relies on it
  std::vector<std::vector<int>> value_atoms_;  // per variable, per value: its atom or -1
  std::vector<int> default_value_;             // per variable: when none of its atoms holds, or -1
  std::vector<std::vector<int>> groups_of_var_;  // mutex groups with a fact of the variable
};

}  // namespace mars::reactive

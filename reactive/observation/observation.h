// What an observation says, mapped onto a SAS+ task by one rule (docs/ts-format.md,
// "Observed states"):
// - An observed state is the set of atoms seen true; a fluent atom not listed is false.
// - Nothing the observation says is false is assumed true. For a static predicate, an
//   observation that lists some of its atoms has listed all of them (the others are
//   false); one that lists none of them leaves them as in the problem, and the predicate
//   is reported as assumed. Atoms under "false" are false, whatever else holds.
// - Atoms of variables the translator dropped as irrelevant are accepted and ignored.
// - An atom the task cannot express (a known predicate over known objects that the
//   translator never reached), or a variable none of whose values holds, puts the state
//   outside the task: a real event, answered by replanning from a new grounding.
// - Misspelled atoms, unknown predicates or objects, two values of one variable: bad
//   input (InputError, exit 31).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "reactive/observation/observed_state.h"
#include "reactive/observation/vocabulary.h"
#include "reactive/tprime/atom_index.h"
#include "reactive/tprime/task_view.h"
#include "sas/pddl_text.h"
#include "sas/task.h"

namespace mars::reactive {

struct Observation {
  std::vector<int> state;  // one value per variable (meaningless when outside())
  // Atoms the task takes as always true (static or constant) that the observation makes
  // false, and atoms it takes as always false that it makes true: the operators that
  // relied on them cannot be used (disabled_operators).
  std::vector<int> broken_static_true;    // indices into task.static_atoms
  std::vector<int> broken_static_false;   // indices into task.static_false_atoms
  std::vector<std::string> false_static;  // every static atom observed false, as atoms
  // Static atoms observed true that were false in the problem: no operator of the task
  // uses them, so answers stay valid but may miss what they would allow.
  std::vector<std::string> new_static;
  std::vector<std::string> assumed_predicates;  // static predicates left as in the problem
  std::vector<std::string> ignored;             // atoms of irrelevant variables
  // Why the state is outside the task (empty: inside).
  std::vector<std::string> inexpressible;
  // Of those, the atoms that hold and that no variable of the task has (as normalized): an
  // agent may set them aside when nothing it does needs them.
  std::vector<std::string> unknown_atoms;
  // Every atom held true, fluent and static, for grounding the PDDL again from this state.
  std::vector<std::string> true_atoms;

  bool outside() const { return !inexpressible.empty(); }
};

// Built once per task (a repair context or a stream), then reads any number of states. Its
// tables are the task's AtomIndex (reactive/tprime/atom_index.h): the one a binary T' stores,
// or one built from the task.
class ObservationReader {
 public:
  // `pddl` may be empty (a task read from .sas): unknown atoms are then bad input. `index`:
  // the task's atoms as a binary T' stores them; null: built from the task now.
  ObservationReader(const sas::Task& task, sas::PddlText pddl,
                    std::shared_ptr<const AtomIndex> index = nullptr);
  // Over a T''s task view (reactive/tprime/task_view.h), which must outlive the reader, and
  // its atom index.
  ObservationReader(const TaskView& task, sas::PddlText pddl,
                    std::shared_ptr<const AtomIndex> index);
  ~ObservationReader();
  // Throws InputError naming `file` and the key, line or atom.
  Observation read(const ObservedAtoms& atoms, const std::string& file) const;
  // Reads the PDDL's names now rather than at the first atom no table has (a simulation
  // prepares before it runs, so a failure's deliberation does not parse the domain).
  void prepare() const { vocabulary(); }

 private:
  const Vocabulary* vocabulary() const;

  std::shared_ptr<const TaskSource> own_;  // the view of a sas::Task given
  const TaskView& task_;
  sas::PddlText pddl_;
  mutable std::unique_ptr<Vocabulary> vocabulary_;
  std::shared_ptr<const AtomIndex> index_;
};

// A state already given as one value per variable (a simulator's, a test's): inside the
// task, every static atom as in the problem.
Observation observation_of_state(std::vector<int> state);

// Operators whose grounding relied on a static atom the observation breaks.
std::vector<char> disabled_operators(const sas::Task& task, const Observation& observation);
std::vector<char> disabled_operators(const TaskView& task, const Observation& observation);

}  // namespace mars::reactive

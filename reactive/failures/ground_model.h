// A failure model grounded on one PDDL problem: every instance of its events, and of the
// domain's actions, that relaxed reachability finds (the translator's own grounding,
// sas/ground.h, over the domain with the events file's schemas added), over one table of
// ground atoms. A PDDL state is one flag per atom of that table; an instance applies to
// it with the grounder's semantics (its precondition, static atoms included; conditional
// effects evaluated in the state it applies to; deletes before adds).
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/limits.h"
#include "reactive/failures/failure_model.h"
#include "sas/pddl_text.h"

namespace mars::reactive {

using AtomState = std::vector<char>;  // one flag per atom of a GroundModel's table

struct AtomChange {
  int atom = 0;
  bool value = false;
};

class GroundModel {
 public:
  // Throws InputError when the PDDL does not parse, UnsupportedError as the translator.
  GroundModel(const FailureModel& model, const sas::PddlText& pddl, ResourceLimits& limits);
  ~GroundModel();
  GroundModel(GroundModel&&) noexcept;

  struct Instance {
    int schema = 0;             // index into model().events
    std::string action;         // "(block-path dust-storm w2 w1)"
    std::vector<int> branches;  // ground actions: one per disjunct of its precondition
  };
  const FailureModel& model() const { return model_; }
  const std::vector<Instance>& events() const { return events_; }
  int instances_of(int schema) const;  // how many instances of model().events[schema]

  int num_atoms() const;
  AtomState initial_state() const;
  int atom_id(const std::string& atom) const;  // "(at rover-a w2)"; -1 when not in the table
  const std::string& atom_name(int atom) const;
  // The state in which exactly `true_atoms` hold (atoms outside the table are ignored).
  AtomState state_of(const std::vector<std::string>& true_atoms) const;

  // Per atom: some instance of an event deletes it.
  std::vector<char> deleted_by_events() const;

  // The ground actions of a domain action "(navigate rover-a w2 w1)"; null when it has none.
  const std::vector<int>* action(const std::string& action) const;
  // The first of `branches` applicable in `state`, or -1.
  int applicable(const std::vector<int>& branches, const AtomState& state) const;
  // Applies ground action `branch` to `state`; appends each atom that changed to `changes`.
  void apply(int branch, AtomState& state, std::vector<AtomChange>& changes) const;
  // Takes `changes` back, last first.
  static void undo(AtomState& state, const std::vector<AtomChange>& changes, std::size_t from = 0);

 private:
  struct Compiled;
  FailureModel model_;
  std::unique_ptr<Compiled> compiled_;
  std::vector<Instance> events_;
};

// Refuses (InputError at the schema's file, line and column) an event of the model that
// has no instance reachable from the problem's initial state: it can never apply.
void refuse_inapplicable_events(const GroundModel& ground, const std::string& problem_file);

// The model at `path`, read and checked against the PDDL of `pddl` (read_failure_model,
// then refuse_inapplicable_events): what the commands that take --failures call.
FailureModel load_failure_model(const std::string& path, const sas::PddlText& pddl,
                                ResourceLimits& limits);

}  // namespace mars::reactive

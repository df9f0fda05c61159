// T' seeded from a failure model (ExtendOptions::failures, docs/failure-models.md): the
// plan executed on the PDDL (reactive/failures/ground_model.h), and at each step s_i the
// states its events make, read on T''s task the way an agent observes them. A state after
// which the plan still works from s_i (it has K_i) is no failure. Otherwise the plan runs
// on from it as long as its next action applies, since that is all a monitor checks: the
// failure shows where the next action no longer applies (or where the plan ends without
// the goal), and that state, at that step, is the seed; one T' cannot hold is counted, not
// seeded. One event first, then two (the second before the first shows, at the tick after
// it, or, once T' holds the recoveries, while the agent recovers) as the budget allows, most
// likely first. The first situation is seeded where
// the next action can have no effect. After the searches, T' records each seed's events
// and probability and the share of the model's failures it answers by lookup.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/failures/ground_model.h"
#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

struct ModelSeed {
  int step = 0;            // seeded at step `step`: where the failure shows
  std::vector<int> state;  // over T''s task
  int var = -1;            // the first variable it changes, and its value (for messages)
  int value = -1;
  int changed_var = -1;    // the variable it changes when it changes one only, else -1
  double probability = 0;  // per tick, at s_step
  int label = -1;          // index into ModelSeeds::labels
  bool second = false;     // made by two events
};

struct ModelSeeds {
  std::vector<std::string> labels;
  std::vector<ModelSeed> seeds;   // one event, most likely first; then two events
  std::vector<double> no_effect;  // per step i: the probability that a_{i+1} has no effect
  FailureFigures figures;         // the part known before the searches
  long long work = 0;             // event instances applied to find them
};

class ModelSeeder {
 public:
  // Grounds the model on `pddl` (or takes `ground`, the same model grounded on the same
  // PDDL before) and runs the plan on it. Throws InputError when the plan's actions do not
  // run on that PDDL.
  ModelSeeder(const sas::Task& plan_task, const planner::Plan& plan, const sas::PddlText& pddl,
              std::shared_ptr<const FailureModel> model, ResourceLimits& limits,
              std::shared_ptr<const GroundModel> ground = nullptr);
  ~ModelSeeder();

  // The static atoms (indices into plan_task.static_atoms) that an event of the model can
  // delete and an operator relies on: T' holds them as variables.
  const std::vector<int>& static_atoms() const { return static_atoms_; }
  // The seeds over T' as far as it is built (its task, options and kernels), from its plan
  // states s_0 .. s_n: one event, and (with `pairs`) two events as failure_pairs allows.
  ModelSeeds seeds(const TransitionSystem& ts, const std::vector<std::vector<int>>& plan_states,
                   bool pairs = true) const;
  // Seeds of two events after seeds(..., false), step by step from the first, until `work`
  // event instances were applied (a T' within a budget): appended to `seeds`, most likely
  // first. Returns the work spent.
  long long pair_seeds(const TransitionSystem& ts, const std::vector<std::vector<int>>& plan_states,
                       ModelSeeds& seeds, long long work) const;
  // The second round, once T' holds the first round's recoveries and costs: a second event
  // while the agent follows a stored recovery and the plan after it, seeded where it shows
  // (most likely first, within what `failure_pairs` leaves, and at most `work` event
  // instances applied; -1: no bound). Appends to `seeds`; returns how many.
  int recovery_seeds(const TransitionSystem& ts, const std::vector<std::vector<int>>& plan_states,
                     ModelSeeds& seeds, long long work = -1) const;

 private:
  std::shared_ptr<const FailureModel> model_;
  std::shared_ptr<const GroundModel> ground_;
  std::vector<AtomState> plan_states_;     // the PDDL states along the plan
  std::vector<std::vector<int>> actions_;  // per plan step: its ground actions
  std::vector<int> static_atoms_;
};

// After the searches, before the pruning: seed_event, seed_ppt and seed_labels of T'
// (-1 and 0 everywhere without a model).
void record_model_seeds(TransitionSystem& ts, const ModelSeeds* seeds);
// After the costs: ts.figures.failures, the share of the model's failures T' answers.
void finish_failure_figures(TransitionSystem& ts, const ModelSeeds& seeds);

}  // namespace mars::reactive

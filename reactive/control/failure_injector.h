// The failures a simulation injects into the world: the scenario's scripted events and
// no-effect actions, and a seeded random model, one of two:
// - a failure model (RandomFailures::model, docs/failure-models.md): each tick, each event
//   of the model happens with its probability, to one of its instances that apply to the
//   world, drawn uniformly among those whose result is a state of the task that keeps its
//   mutex groups (reactive/failures/task_projection.h); an executed action has no effect
//   with the model's probability for its schema. Every world is one the domain allows.
// - the variable-level model: an action does nothing with probability `no_effect`; each
//   tick, with probability `event_rate`, a variable that the rest of the plan reads takes
//   another value, drawn among those that keep the task's mutex groups as its actions do
//   (reactive/failures/mutex_groups.h); a variable with no such value is left alone.
// Control asks it at the start of each tick and at each action; the same seed gives the
// same failures.
#pragma once

#include <deque>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/control/scenario.h"
#include "reactive/execution/agent_plan.h"
#include "reactive/failures/ground_model.h"
#include "reactive/failures/task_projection.h"
#include "reactive/transport/protocol.h"
#include "sas/pddl_text.h"

namespace mars::reactive {

class FailureInjector {
 public:
  using SetAtom =
      std::function<void(const std::string& atom, bool value, const std::string& cause)>;

  FailureInjector(const sas::PddlText& pddl, const std::vector<std::string>& team,
                  const std::vector<ScenarioEvent>& scenario, const RandomFailures& random,
                  ResourceLimits& limits);
  ~FailureInjector();

  // A new plan of the team: the random model changes what its rest reads.
  void new_plan(const NewPlanBody& plan);
  // The events at the start of `tick`, each through `set`; `world` reads the true world's
  // atoms, `upcoming` are the actions still to run.
  void at_tick(int tick, const std::function<std::vector<std::string>()>& world,
               const std::deque<std::string>& upcoming, const SetAtom& set);
  // Whether `action`, run at `tick`, does nothing.
  bool no_effect(int tick, const std::string& action);

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  void random_event(const std::vector<std::string>& world, const std::deque<std::string>& upcoming,
                    const SetAtom& set);
  void model_events(const std::vector<std::string>& world, const SetAtom& set);

  // The failure model on the problem, and the task its events' results are read on.
  struct Model {
    GroundModel ground;
    sas::Task task;
    std::unique_ptr<TaskProjection> projection;
    std::vector<std::vector<int>> by_schema;  // instances of each event schema
  };

  const sas::PddlText& pddl_;
  const std::vector<std::string>& team_;
  const std::vector<ScenarioEvent>& scenario_;
  RandomFailures random_;
  ResourceLimits& limits_;
  std::mt19937_64 rng_;
  std::vector<int> pending_no_effect_;  // per scenario event: the executions it still spoils
  std::optional<AgentPlan> view_;       // the plan's task, for the random model
  std::unique_ptr<Model> model_;
};

}  // namespace mars::reactive

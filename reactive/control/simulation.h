// The Simulation: the world of `mars simulate`. It keeps the true world as PDDL atoms with
// the validator's semantics (an event can change a static fact or put the world outside the
// agents' task), applies each action or refuses an inapplicable one, and injects the
// failures of control/failure_injector.h (the scenario's, the seeded random model's).
#pragma once

#include <string>
#include <vector>

#include "core/limits.h"
#include "parser/parser.h"
#include "reactive/control/failure_injector.h"
#include "reactive/control/world.h"
#include "sas/pddl_text.h"
#include "validate/execution.h"

namespace mars::reactive {

class Simulation : public World {
 public:
  Simulation(const sas::PddlText& pddl, const std::vector<std::string>& team,
             const std::vector<ScenarioEvent>& scenario, const RandomFailures& random,
             ResourceLimits& limits);

  void begin_tick(int tick, const std::deque<std::string>& upcoming, const Emit& emit) override;
  std::vector<std::string> atoms() override { return world_.true_atoms(); }
  bool goal_holds() override { return world_.goal_holds(); }
  void apply(int tick, const std::vector<WorldAct>& acts, const Emit& emit) override;
  void new_plan(const NewPlanBody& plan) override { failures_.new_plan(plan); }

 private:
  pddl::ParsedTask parsed_;
  validate::Execution world_;
  FailureInjector failures_;
};

}  // namespace mars::reactive

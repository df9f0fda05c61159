// A team plan as one agent of the execution architecture holds it: the task it was made on
// (the PDDL problem as the world was when it was planned), the plan, the team, how to read
// what the sensors report, and the agent's own T' (built when asked for: the replanning
// baseline never builds one).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/limits.h"
#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/observation/observation.h"
#include "reactive/observation/observed_state.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/transition_system.h"
#include "sas/pddl_text.h"

namespace mars::reactive {

class AgentPlan {
 public:
  // The team's task of `pddl`: only the team's actions when `agents` is not empty (a
  // storm's actions are nobody's to run), and none of the agents in `without` (gone from
  // the team). nullopt with `why_not` when the goal is proven out of reach.
  static std::optional<AgentPlan> translate(const sas::PddlText& pddl,
                                            const std::vector<std::string>& agents,
                                            ResourceLimits& limits, std::string& why_not,
                                            const std::vector<std::string>& without = {});
  // Plans with the built-in planner (at most `time_limit_s`); false with `why_not`.
  bool make_plan(double time_limit_s, std::string& why_not);
  // Takes a plan given as PDDL actions; false with `why_not` naming an action the task has not.
  bool adopt_plan(const std::vector<std::string>& actions, long long cost, std::string& why_not);

  const sas::Task& task() const { return *task_; }
  const planner::Plan& plan() const { return plan_; }
  const Team& team() const { return team_; }
  const sas::PddlText& pddl() const { return pddl_; }
  int steps() const { return static_cast<int>(plan_.operators.size()); }
  std::string action(int op) const;  // "(navigate rover-a w1 w2)"
  std::optional<int> operator_of(const std::string& action) const;
  // The agent (index into team().agents) that runs `op`; 0 without a team.
  int agent_of(int op) const;

  // What the sensors read, over this task.
  Observation sense(const std::vector<std::string>& true_atoms);
  // The agent's T' on this plan (`agent` empty: one T' over every operator), built at the
  // first call; `built_s` gets the seconds it took when it is built now.
  RepairContext& context(const std::string& agent, const ExtendOptions& options,
                         double* built_s = nullptr);
  bool has_context() const { return context_ != nullptr; }

 private:
  sas::PddlText pddl_;
  // On the heap, so that the reader and the T' that refer to them stay put when an
  // AgentPlan moves.
  std::unique_ptr<sas::Task> task_;
  planner::Plan plan_;
  Team team_;
  std::unordered_map<std::string, int> op_by_action_;
  std::unique_ptr<ObservationReader> reader_;  // made at the first sense()
  std::unique_ptr<TransitionSystem> ts_;
  std::unique_ptr<RepairContext> context_;
};

ObservedAtoms atoms_as_observed(const std::vector<std::string>& true_atoms);

}  // namespace mars::reactive

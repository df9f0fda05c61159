// A team plan as one agent of the execution architecture holds it: the task it was made on
// (the PDDL problem as the world was when it was grounded), the plan from the task's initial
// state, the team, its progress (schedule and steps done), how to read what the sensors
// report, and the agent's own T' (built when asked for: the replanning baseline never
// builds one). A recovery or a delay rebases it: the same task from another initial state,
// with the actions still to run.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/limits.h"
#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/execution/plan_progress.h"
#include "reactive/observation/observation.h"
#include "reactive/observation/observed_state.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/transition_system.h"
#include "sas/pddl_text.h"

namespace mars::reactive {

// What a planning call cost: the bound of every reactive search after it.
struct PlanningCost {
  long long expanded = 0;
  double cpu_s = 0;
};

class AgentPlan {
 public:
  // The team's task of `pddl`: only the team's actions when `agents` is not empty (a
  // storm's actions are nobody's to run), and none of the agents in `without` (gone from
  // the team). nullopt with `why_not` when the goal is proven out of reach.
  static std::optional<AgentPlan> translate(const sas::PddlText& pddl,
                                            const std::vector<std::string>& agents,
                                            ResourceLimits& limits, std::string& why_not,
                                            const std::vector<std::string>& without = {});
  // Plans with the built-in planner (at most `time_limit_s`), never with an action of
  // `excluded`; false with `why_not`. `cost` gets what the call cost.
  bool make_plan(double time_limit_s, std::string& why_not,
                 const std::set<std::string>& excluded = {}, PlanningCost* cost = nullptr);
  // Takes a plan given as PDDL actions; false with `why_not` naming an action the task has
  // not, or (with `check`) the first step that cannot run from the initial state.
  bool adopt_plan(const std::vector<std::string>& actions, long long cost, std::string& why_not,
                  bool check = false);
  // The same task from `initial_state` (values of its variables) with `actions` to run;
  // nullopt with `why_not` when they cannot run from there.
  std::optional<AgentPlan> rebased(const std::vector<int>& initial_state,
                                   const std::vector<std::string>& actions,
                                   std::string& why_not) const;

  const sas::Task& task() const { return *task_; }
  const planner::Plan& plan() const { return plan_; }
  const Team& team() const { return team_; }
  const sas::PddlText& pddl() const { return pddl_; }
  int steps() const { return static_cast<int>(plan_.operators.size()); }
  std::string action(int op) const;  // "(navigate rover-a w1 w2)"
  std::string step_action(int step) const { return action(plan_.operators[step]); }
  std::optional<int> operator_of(const std::string& action) const;
  // The agent (index into team().agents) that runs `op`; 0 without a team.
  int agent_of(int op) const;
  // The index of `name` among the agents (0 without a team), or -1.
  int agent_index(const std::string& name) const;

  PlanProgress& progress() { return progress_; }
  const PlanProgress& progress() const { return progress_; }
  // The state the plan expects after the steps done (in plan order), from its initial state.
  std::vector<int> expected_state() const;
  // The atoms of `state` (values of the task's variables), with the atoms of `world` that
  // no variable holds (the static ones): a world as the sensors would read it.
  std::vector<std::string> atoms_of_state(const std::vector<int>& state,
                                          const std::vector<std::string>& world) const;
  // The actions not done yet, in plan order.
  std::vector<std::string> remaining_actions() const;

  // What the sensors read, over this task.
  Observation sense(const std::vector<std::string>& true_atoms);
  // The agent's T' on this plan (`agent` empty: one T' over every operator), built at the
  // first call.
  RepairContext& context(const std::string& agent, const ExtendOptions& options);
  bool has_context() const { return context_ != nullptr; }

 private:
  void start_progress();

  sas::PddlText pddl_;
  // Shared by the rebased copies: the reader refers to the task it was made on (the
  // variables and names are the same in every copy).
  std::shared_ptr<sas::Task> task_;
  planner::Plan plan_;
  Team team_;
  std::shared_ptr<const std::unordered_map<std::string, int>> op_by_action_;
  // The reader with the task it refers to, made at the first sense() of any copy.
  struct Reader;
  std::shared_ptr<std::shared_ptr<Reader>> reader_;
  PlanProgress progress_;
  std::unique_ptr<TransitionSystem> ts_;
  std::unique_ptr<RepairContext> context_;
};

ObservedAtoms atoms_as_observed(const std::vector<std::string>& true_atoms);

}  // namespace mars::reactive

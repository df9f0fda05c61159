// plan.json, the file `mars plan` writes and `mars extend`, `mars validate` and `mars repair`
// read. plan.json carries the task itself, so later stages never re-read PDDL. Apart from
// planner/plan.h so that code which only runs plans does not compile nlohmann-json.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "planner/plan.h"
#include "planner/temporal/temporal_plan.h"
#include "sas/task.h"
#include "sas/temporal_task.h"

namespace mars::planner {

// plan.json:
//   {"format": "mars-plan", "version": 1,
//    "plan": [{"step": 1, "operator": 17, "action": "(navigate rover-a w2 w1)", "cost": 1}],
//    "length": n, "cost": c, "unit_cost": bool,
//    "search": {...free-form statistics and configuration...},
//    "source": {"domain": path, "problem": path} (or {"sas": path}),
//    "task": <sas::task_to_json>, "team": {...} (optional, reactive/team/team_json.h)}
// A temporal plan adds "temporal": true, "makespan": M, "epsilon": e and
// "temporal_task" (sas/temporal_task_json.h), and its steps, sorted by start,
// are {"step": k, "operator": its start (or instantaneous) operator, "action": "(move r a b)",
// "start": 0.0, "duration": 5.0, "agent": "r" (with agents only)}.
struct PlanFile {
  sas::Task task;
  Plan plan;
  nlohmann::json search = nlohmann::json::object();  // statistics, configuration
  nlohmann::json source = nlohmann::json::object();
  // Written by `mars plan --agents` (reactive/team/team_json.h): the agents, the schedule, the
  // monitor parameters, and in an agent's own file which agent it is. Null when absent.
  nlohmann::json team;
  // A temporal plan: the durative actions of `task` (whose operators are their snaps), the
  // schedule, and with agents each step's agent (as the steps, or empty). `plan` then holds
  // the happenings in time order, a classical plan over the snap operators.
  std::optional<temporal::TemporalPlan> temporal_plan;
  std::vector<sas::DurativeAction> durative_actions;
  bool minimize_makespan = true;
  std::vector<std::string> step_agents;
  bool temporal() const { return temporal_plan.has_value(); }
  // `task` with the durative actions: the temporal task the plan is for.
  sas::TemporalTask temporal_task() const;
};

nlohmann::json plan_to_json(const PlanFile& file);
// Throws mars::InputError naming the file and key when the JSON does not fit (wrong
// format or version, operator out of range, plan not executable on the task...).
PlanFile plan_from_json(const nlohmann::json& json, const std::string& file);
PlanFile read_plan_file(const std::string& path);
void write_plan_file(const std::string& path, const PlanFile& file);

}  // namespace mars::planner

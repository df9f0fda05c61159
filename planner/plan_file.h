// plan.json, the file `mars plan` writes and `mars extend`, `mars validate` and `mars repair`
// read. plan.json carries the task itself, so later stages never re-read PDDL. Apart from
// planner/plan.h so that code which only runs plans does not compile nlohmann-json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "planner/plan.h"
#include "sas/task.h"

namespace mars::planner {

// plan.json:
//   {"format": "mars-plan", "version": 1,
//    "plan": [{"step": 1, "operator": 17, "action": "(navigate rover-a w2 w1)", "cost": 1}],
//    "length": n, "cost": c, "unit_cost": bool,
//    "search": {...free-form statistics and configuration...},
//    "source": {"domain": path, "problem": path} (or {"sas": path}),
//    "task": <sas::task_to_json>, "team": {...} (optional, reactive/team/team_json.h)}
struct PlanFile {
  sas::Task task;
  Plan plan;
  nlohmann::json search = nlohmann::json::object();  // statistics, configuration
  nlohmann::json source = nlohmann::json::object();
  // Written by `mars plan --agents` (reactive/team/team_json.h): the agents, the schedule, the
  // monitor parameters, and in an agent's own file which agent it is. Null when absent.
  nlohmann::json team;
};

nlohmann::json plan_to_json(const PlanFile& file);
// Throws mars::InputError naming the file and key when the JSON does not fit (wrong
// format or version, operator out of range, plan not executable on the task...).
PlanFile plan_from_json(const nlohmann::json& json, const std::string& file);
PlanFile read_plan_file(const std::string& path);
void write_plan_file(const std::string& path, const PlanFile& file);

}  // namespace mars::planner

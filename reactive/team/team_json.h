// The team as JSON: what `mars agents` prints, and the "team" section `mars plan --agents`
// writes into plan.json (README, "Teams"): the agents, the schedule, the monitor parameters,
// and in an agent's own plan file which agent it is.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reactive/agents/team.h"
#include "reactive/team/schedule.h"

namespace mars::reactive {

// `mars agents`: per agent its operators and goals, the shared variables, and the
// operators that belong to no agent.
nlohmann::json team_summary_json(const sas::Task& task, const Team& team);

// plan.json "team": {"agents", "makespan", "steps": [{"step", "action", "agent", "time"}],
// "per_agent": {name: {"steps", "schedule": [{"step", "action", "time", "waits": [{"step",
// "agent"}]}], "goals", "monitors"}}}; with `agent` set, also
// "agent": name (the file is that agent's: `mars extend` builds its T').
nlohmann::json team_plan_json(const sas::Task& task, const Team& team, const std::vector<int>& plan,
                              const Schedule& schedule, const std::string& agent = "");

// What `mars extend` and `mars assist` read back from a plan.json "team" section.
struct TeamOfPlan {
  std::vector<std::string> agents;
  std::string agent;  // the file's own agent, or empty
};
// Throws InputError naming the key when the section does not fit.
TeamOfPlan team_of_plan(const nlohmann::json& team, const std::string& file);

std::string fact_atom(const sas::Task& task, const sas::Fact& fact);

}  // namespace mars::reactive

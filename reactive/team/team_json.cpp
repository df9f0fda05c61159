#include "reactive/team/team_json.h"

#include "core/json_reader.h"
#include "planner/plan.h"

namespace mars::reactive {

using nlohmann::json;

std::string fact_atom(const sas::Task& task, const sas::Fact& fact) {
  return sas::value_name_to_pddl(task.variables[fact.var].values[fact.value]);
}

namespace {

json agent_name(const Team& team, int agent) {
  return agent < 0 ? json(nullptr) : json(team.agents[agent]);
}

json step_ref(int step) { return step < 0 ? json(nullptr) : json(step + 1); }

json shared_json(const sas::Task& task, const Team& team) {
  json out = json::array();
  for (int var : team.shared_variables()) {
    json agents = json::array();
    for (int a : team.touched_by[var]) agents.push_back(team.agents[a]);
    out.push_back({{"variable", task.variables[var].name},
                   {"atoms", variable_atoms(task, var)},
                   {"agents", agents}});
  }
  return out;
}

}  // namespace

json team_summary_json(const sas::Task& task, const Team& team) {
  json agents = json::array();
  for (int a = 0; a < static_cast<int>(team.agents.size()); ++a) {
    json own_goals = json::array(), shared_goals = json::array();
    for (std::size_t g = 0; g < task.goal.size(); ++g) {
      const auto& achievers = team.achievers[g];
      if (std::find(achievers.begin(), achievers.end(), a) == achievers.end()) continue;
      (achievers.size() == 1 ? own_goals : shared_goals).push_back(fact_atom(task, task.goal[g]));
    }
    agents.push_back({{"name", team.agents[a]},
                      {"operators", team.operators_of(a).size()},
                      {"goals", own_goals},
                      {"shared_goals", shared_goals}});
  }
  json unreached = json::array();
  for (std::size_t g = 0; g < task.goal.size(); ++g)
    if (team.achievers[g].empty() && task.initial_state[task.goal[g].var] != task.goal[g].value)
      unreached.push_back(fact_atom(task, task.goal[g]));
  const std::vector<int> unowned = team.unowned_operators();
  json examples = json::array();
  for (std::size_t k = 0; k < unowned.size() && k < 10; ++k)
    examples.push_back(planner::pddl_action(task.operators[unowned[k]].name));
  return {{"agents", agents},
          {"shared_variables", shared_json(task, team)},
          {"goals_no_agent_achieves", unreached},
          {"unowned_operators", {{"count", unowned.size()}, {"first", examples}}}};
}

json team_plan_json(const sas::Task& task, const Team& team, const std::vector<int>& plan,
                    const Schedule& schedule, const std::string& agent) {
  json steps = json::array();
  for (std::size_t i = 0; i < plan.size(); ++i)
    steps.push_back({{"step", i + 1},
                     {"action", planner::pddl_action(task.operators[plan[i]].name)},
                     {"agent", agent_name(team, team.owner[plan[i]])},
                     {"time", schedule.time[i]}});
  json per_agent = json::object();
  for (int a = 0; a < static_cast<int>(team.agents.size()); ++a) {
    json own_steps = json::array(), goals = json::array(), monitors = json::array();
    json timeline = json::array();  // its steps in order, each with what it waits for
    for (std::size_t i = 0; i < plan.size(); ++i) {
      if (team.owner[plan[i]] != a) continue;
      own_steps.push_back(i + 1);
      json waits = json::array();
      for (int j : schedule.waits[i])
        waits.push_back({{"step", j + 1}, {"agent", agent_name(team, team.owner[plan[j]])}});
      timeline.push_back({{"step", i + 1},
                          {"action", planner::pddl_action(task.operators[plan[i]].name)},
                          {"time", schedule.time[i]},
                          {"waits", waits}});
    }
    for (const CausalLink& link : schedule.links) {
      const int producer_agent =
          link.producer == kInitialState ? -1 : team.owner[plan[link.producer]];
      if (link.consumer == kGoal) {
        if (producer_agent == a) goals.push_back(fact_atom(task, link.fact));
        continue;
      }
      if (team.owner[plan[link.consumer]] != a) continue;
      const MonitorParameter m = monitor_of(schedule, link);
      monitors.push_back({{"atom", fact_atom(task, m.fact)},
                          {"variable", task.variables[m.fact.var].name},
                          {"value", m.fact.value},
                          {"from", m.from},
                          {"to", m.to},
                          {"producer", step_ref(m.producer)},
                          {"producer_agent", agent_name(team, producer_agent)},
                          {"consumer", m.consumer + 1},
                          {"shared", team.is_shared(m.fact.var)}});
    }
    per_agent[team.agents[a]] = {
        {"steps", own_steps}, {"schedule", timeline}, {"goals", goals}, {"monitors", monitors}};
  }
  json out = {{"agents", team.agents},
              {"makespan", schedule.makespan},
              {"steps", steps},
              {"per_agent", per_agent},
              {"shared_variables", shared_json(task, team)}};
  if (!agent.empty()) out["agent"] = agent;
  return out;
}

TeamOfPlan team_of_plan(const json& team, const std::string& file) {
  const JsonReader in(file);
  TeamOfPlan out;
  const json& agents = in.array(in.member(team, "agents", "team"), "team.agents");
  for (std::size_t k = 0; k < agents.size(); ++k)
    out.agents.push_back(in.string(agents[k], "team.agents[" + std::to_string(k) + "]"));
  if (const json* agent = in.find(team, "agent", "team")) {
    out.agent = in.string(*agent, "team.agent");
    if (std::find(out.agents.begin(), out.agents.end(), out.agent) == out.agents.end())
      in.fail("team.agent", "'" + out.agent + "' is not one of team.agents");
  }
  return out;
}

}  // namespace mars::reactive

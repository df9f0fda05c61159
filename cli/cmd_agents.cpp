// `mars agents DOMAIN PROBLEM --agents A,B | --agent-type TYPE`: the team a task implies —
// each agent's operators and goals, the variables two or more agents share (what they can
// ask each other for), and the operators that belong to no agent. One JSON object on stdout.
#include <fmt/format.h>

#include "cli/commands.h"
#include "core/limits.h"
#include "core/progress.h"
#include "reactive/agents/team.h"
#include "reactive/team/team_json.h"
#include "sas/load.h"

namespace mars::cli {
namespace {

struct AgentsCommand {
  std::vector<std::string> inputs;
  reactive::AgentSpec agents;
};

void run_agents(const AgentsCommand& cmd) {
  ResourceLimits limits(std::nullopt, std::nullopt);
  const sas::LoadedTask loaded = sas::load_task_inputs(cmd.inputs, {}, limits);
  const std::vector<std::string> names =
      reactive::resolve_agents(cmd.agents, sas::pddl_text_from_source(loaded.source), loaded.task);
  const reactive::Team team = reactive::make_team(loaded.task, names);
  nlohmann::json out = reactive::team_summary_json(loaded.task, team);
  const std::size_t unowned = team.unowned_operators().size();
  progress("{} agents, {} shared variables, {} of {} operators belong to no agent",
           team.agents.size(), team.shared_variables().size(), unowned,
           loaded.task.num_operators());
  fmt::print("{}\n", out.dump(1));
}

}  // namespace

void add_agent_options(CLI::App& sub, reactive::AgentSpec& spec) {
  // One word each (A,B,C; or the option again): without allow_extra_args(false) a list
  // option would also take the DOMAIN and PROBLEM that follow it.
  sub.add_option("--agents", spec.names, "The agents, objects of the problem: A,B,...")
      ->delimiter(',')
      ->allow_extra_args(false);
  sub.add_option("--agent-type", spec.types,
                 "Every object of TYPE is an agent (repeat, or T1,T2; default: the "
                 "MA-PDDL :agent types of the domain)")
      ->delimiter(',')
      ->allow_extra_args(false);
}

void setup_agents(CLI::App& app, ExitCode& /*result*/) {
  auto cmd = std::make_shared<AgentsCommand>();
  auto* sub = app.add_subcommand(
      "agents", "The team of a task: each agent's operators and goals, the shared variables");
  sub->add_option("inputs", cmd->inputs, "DOMAIN PROBLEM, or TASK.sas")->required()->expected(1, 2);
  add_agent_options(*sub, cmd->agents);
  sub->footer(
      "An operator belongs to the first agent among its arguments; a variable is shared\n"
      "when operators of two or more agents read or write it.\n"
      "Example: mars agents domains/mars/domain.pddl problems/mars/team.pddl "
      "--agent-type rover,lander\n"
      "Exit codes: 0 done; 31 bad input; 36 an agent that is no object, a type without "
      "objects.");
  sub->callback([cmd] { run_agents(*cmd); });
}

}  // namespace mars::cli

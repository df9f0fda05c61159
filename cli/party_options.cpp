#include "cli/party_options.h"

#include "cli/commands.h"

namespace mars::cli {

void add_party_options(CLI::App& sub, PartyFlags& flags) {
  add_agent_options(sub, flags.agents);
  sub.add_option("--composition", flags.composition,
                 "parties (each agent its own monitor, reactive and planning agent: default) "
                 "or one-monitor (one for all the executors)");
  sub.add_option("--strategy", flags.strategy,
                 "paper (reactive planner, other agents, then replanning: default) or replan");
  sub.add_option("--policy", flags.policy, "Helpers' policy: always, keep-goals, never");
  sub.add_option("--help-timeout", flags.help_timeout_s,
                 "Seconds an agent waits for each help answer (default 10)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--reactive-time-limit", flags.reactive_time_limit_s,
                 "Seconds a reactive planner may search for one failure (its online search, a "
                 "helper's search) before the next in the paper's order (default 1)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--plan-time-limit", flags.plan_time_limit_s,
                 "Seconds each call of a planning agent may take (the first plan, a replan; "
                 "default 30)")
      ->check(CLI::PositiveNumber);
}

reactive::AgentOptions party_options(const PartyFlags& flags, const sas::PddlText& pddl) {
  reactive::AgentOptions options;
  options.strategy = reactive::parse_strategy(flags.strategy);
  options.policy = reactive::parse_policy(flags.policy);
  options.composition = reactive::parse_composition(flags.composition);
  options.help_timeout =
      std::chrono::milliseconds(static_cast<long long>(flags.help_timeout_s * 1000));
  options.reactive_time_limit_s = flags.reactive_time_limit_s;
  options.plan_time_limit_s = flags.plan_time_limit_s;
  // Named agents, or else the domain's MA-PDDL :agent types; without either one agent
  // runs every action.
  if (!flags.agents.empty() || reactive::domain_names_agents(pddl)) {
    sas::Task no_task;  // checked against the PDDL's objects and types
    options.team = reactive::resolve_agents(flags.agents, pddl, no_task);
  }
  reactive::parties_of(options);  // a composition the team cannot have: exit 36 now
  return options;
}

}  // namespace mars::cli

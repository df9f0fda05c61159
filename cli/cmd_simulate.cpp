// `mars simulate DOMAIN PROBLEM [--agents ...] [--scenario S.json] [--seed N ...]`: the
// paper's execution architecture run against a simulated world with injected failures.
// stdout: the summary (JSON); --events FILE: every message and event, one JSON line each;
// stderr: a readable log and progress.
#include <fmt/format.h>

#include <fstream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "reactive/bus.h"
#include "reactive/simulate.h"
#include "reactive/team.h"

namespace mars::cli {
namespace {

struct SimulateCommand {
  std::string domain, problem;
  reactive::AgentSpec agents;
  std::string scenario;
  std::string strategy = "paper";
  std::string policy = "keep-goals";
  std::string composition = "parties";
  std::string events;
  int max_ticks = 1000;
  double no_effect = 0;
  double event_rate = 0;
  std::uint64_t seed = 1;
  std::string time_limit;
  std::string memory_limit;
};

// One line of the readable log on stderr; empty for the protocol's bookkeeping (ticks,
// sensing, the end of each tick).
std::string readable(const reactive::Message& m) {
  using reactive::MessageKind;
  const auto& b = m.body;
  const auto text = [&](const char* key) { return b.value(key, std::string()); };
  switch (m.kind) {
    case MessageKind::Act:
      return fmt::format("{} executes {}", m.from, text("action"));
    case MessageKind::Event:
      if (b.contains("refused")) return fmt::format("the world refuses {}", text("refused"));
      return fmt::format("event: {} becomes {}", text("atom"),
                         b.value("value", false) ? "true" : "false");
    case MessageKind::Observation:
      return text("effect") == "none" ? fmt::format("{}: {} had no effect", m.from, text("action"))
                                      : std::string();
    case MessageKind::Discrepancy:
      return fmt::format("{} monitor: {}", m.from, text("what"));
    case MessageKind::Recovery:
      return fmt::format("{} repairs ({}): {} actions, back at step {}", m.from, text("by"),
                         b.value("actions", nlohmann::json::array()).size(),
                         b.value("resume_step", -1));
    case MessageKind::HelpRequest:
      return fmt::format("{} asks {} for {}", m.from, m.to,
                         b.value("fluents", nlohmann::json()).dump());
    case MessageKind::HelpAnswer:
      return fmt::format("{} answers {}", m.from, text("answer"));
    case MessageKind::ReplanRequest:
      return m.from == reactive::kControlName
                 ? fmt::format("control asks {} for the first plan", m.to)
                 : fmt::format("{} asks its planning agent to replan", m.from);
    case MessageKind::NewPlan:
      return fmt::format("{}: new plan, {} actions, cost {}", m.from,
                         b.value("plan", nlohmann::json::array()).size(), b.value("cost", 0LL));
    case MessageKind::Stop:
      return fmt::format("the run stops: {}", text("status"));
    default:
      return {};
  }
}

ExitCode run_simulate(const SimulateCommand& cmd) {
  reactive::SimulateOptions options;
  options.parties.strategy = reactive::parse_strategy(cmd.strategy);
  options.parties.policy = reactive::parse_policy(cmd.policy);
  options.parties.composition = reactive::parse_composition(cmd.composition);
  options.max_ticks = cmd.max_ticks;
  options.random = {cmd.no_effect, cmd.event_rate, cmd.seed};
  if (cmd.no_effect < 0 || cmd.no_effect > 1 || cmd.event_rate < 0 || cmd.event_rate > 1)
    throw UsageError("--no-effect and --event-rate are probabilities between 0 and 1");
  OutputSet outputs;  // decided before the work
  if (!cmd.events.empty()) outputs.add(cmd.events);

  sas::PddlText pddl{cmd.domain, cmd.problem, read_file(cmd.domain), read_file(cmd.problem)};
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  if (!cmd.scenario.empty())
    options.scenario =
        reactive::read_scenario(cmd.scenario, parsed.domain, parsed.problem, cmd.max_ticks);
  if (!cmd.agents.empty()) {
    // Resolved against the PDDL before the run (a name that is no object: exit 36).
    sas::Task no_task;
    options.parties.team = reactive::resolve_agents(cmd.agents, pddl, no_task);
  }
  ResourceLimits limits = limits_from_options(cmd.time_limit, cmd.memory_limit);

  std::string events;
  reactive::InProcessBus transport([&](const reactive::Message& m) {
    events += m.to_json().dump() + "\n";
    const std::string line = readable(m);
    if (!line.empty()) progress("tick {}: {}", m.tick, line);
  });
  const reactive::SimulateResult result = reactive::simulate(pddl, options, transport, limits);
  if (!cmd.events.empty()) outputs.stage(cmd.events, events);
  outputs.commit();
  nlohmann::json summary = result.summary();
  summary["strategy"] = cmd.strategy;
  fmt::print("{}\n", summary.dump(2));
  if (result.goal_reached) return ExitCode::Success;
  if (result.limit_hit) return result.memory_hit ? ExitCode::OutOfMemory : ExitCode::OutOfTime;
  return ExitCode::Incomplete;
}

}  // namespace

void setup_simulate(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<SimulateCommand>();
  auto* sub = app.add_subcommand(
      "simulate", "Run plan, execution, monitoring and repair against a simulated world");
  sub->add_option("domain", cmd->domain, "PDDL domain")->required();
  sub->add_option("problem", cmd->problem, "PDDL problem")->required();
  add_agent_options(*sub, cmd->agents);
  sub->add_option("--scenario", cmd->scenario, "Scripted failures (JSON, see --help footer)");
  sub->add_option("--no-effect", cmd->no_effect, "Probability that an action does nothing");
  sub->add_option("--event-rate", cmd->event_rate,
                  "Probability per tick that a variable the plan reads changes");
  sub->add_option("--seed", cmd->seed, "Seed of the random failures (default 1)");
  sub->add_option("--strategy", cmd->strategy,
                  "paper (reactive planner, other agents, then replanning: default) or replan");
  sub->add_option("--policy", cmd->policy, "Helpers' policy: always, keep-goals, never");
  sub->add_option("--composition", cmd->composition,
                  "parties (each agent its own monitor, reactive and planning agent: default) "
                  "or one-monitor (one for all the executors)");
  sub->add_option("--max-ticks", cmd->max_ticks, "Stop after this many ticks (default 1000)")
      ->check(at_least(1));
  sub->add_option("--events", cmd->events, "Write every message and event here (JSON lines)");
  sub->add_option("--time-limit", cmd->time_limit, "e.g. 60, 5m (default: none)");
  sub->add_option("--memory-limit", cmd->memory_limit,
                  "e.g. 2G, 512M (default: none); stops the run cleanly like the time limit");
  sub->footer(
      "Scenario: {\"events\": [{\"tick\": 0, \"no_effect\": \"(navigate rover-a w2 w1)\"},\n"
      "  {\"tick\": 1, \"set\": \"(path w2 w1)\", \"value\": false}, {\"tick\": 2, \"remove\": "
      "\"(rock-at w1)\"}]}\n"
      "Example: mars simulate domains/mars/domain.pddl problems/mars/team.pddl \\\n"
      "  --agents rover-a,rover-b,lander-l --scenario problems/mars/team-scenario.json\n"
      "Exit codes: 0 the goal holds; 12 it does not (no way left, or --max-ticks); 22 / 23 the\n"
      "memory / time limit stopped it; 31 bad input (a scenario's key named); 36 bad usage.");
  sub->callback([cmd, &result] { result = run_simulate(*cmd); });
}

}  // namespace mars::cli

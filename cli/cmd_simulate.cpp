// `mars simulate DOMAIN PROBLEM [--agents ...] [--scenario S.json] [--seed N ...]`: the
// paper's execution architecture run against a simulated world with injected failures.
// stdout: the summary (JSON); --events FILE: every message and event, one JSON line each;
// --report FILE: the run as a picture (HTML); stderr: a readable log and progress.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/agent_processes.h"
#include "cli/commands.h"
#include "cli/party_options.h"
#include "cli/run_log.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "reactive/agents/team.h"
#include "reactive/control/simulate.h"
#include "reactive/failures/ground_model.h"
#include "reactive/transport/bus.h"
#ifdef MARS_HAVE_MQTT
#include "cli/broker_options.h"
#include "net/mqtt_transport.h"
#endif

namespace mars::cli {
namespace {

struct SimulateCommand {
  std::string domain, problem;
  PartyFlags parties;
  BrokerFlags broker;
  bool spawn = false;
  double wait_agents_s = 30;
  double reply_timeout_s = 180;
  double return_wait_s = 30;
  double tick_seconds = 0;
  std::string scenario;
  std::string events;
  std::string report;
  int max_ticks = 1000;
  double no_effect = 0;
  double event_rate = 0;
  std::uint64_t seed = 1;
  std::string failures;              // a failure model
  bool failures_world_only = false;  // the agents' T' seeded as without a model
  std::string time_limit;
  std::string memory_limit;
};

#ifdef MARS_HAVE_MQTT
// The `mars agent` command line of one party, agreeing with this run on everything.
std::vector<std::string> agent_command(const SimulateCommand& cmd,
                                       const reactive::AgentOptions& options,
                                       const reactive::Party& party) {
  std::vector<std::string> args;
  if (verbosity() == Verbosity::Quiet) args.push_back("-q");
  args.push_back("agent");
  for (const std::string& a : broker_arguments(cmd.broker)) args.push_back(a);
  args.insert(args.end(),
              {"--name", party.name, "--role", reactive::role_name(party.role), "--composition",
               cmd.parties.composition, "--strategy", cmd.parties.strategy, "--policy",
               cmd.parties.policy, "--help-timeout", fmt::format("{}", cmd.parties.help_timeout_s),
               "--reactive-time-limit", fmt::format("{}", cmd.parties.reactive_time_limit_s),
               "--plan-time-limit", fmt::format("{}", cmd.parties.plan_time_limit_s),
               "--tprime-budget", fmt::format("{}", cmd.parties.tprime_budget)});
  if (!options.team.empty())  // one word: a list option would take the files that follow
    args.push_back(fmt::format("--agents={}", fmt::join(options.team, ",")));
  args.insert(args.end(), {cmd.domain, cmd.problem});
  return args;
}

reactive::SimulateResult run_over_broker(const SimulateCommand& cmd, const sas::PddlText& pddl,
                                         const reactive::SimulateOptions& options,
                                         ResourceLimits& limits, EventLog& log,
                                         nlohmann::json& messages) {
  net::MqttOptions mqtt =
      mqtt_options(cmd.broker, reactive::kControlName, talking_parties(options.parties));
  mqtt.observe_all = true;  // the events file is every message of the team
  mqtt.log = [&log](const reactive::Message& m) { log.add(m); };
  net::MqttTransport transport(mqtt);
  AgentProcesses children;
  const std::vector<reactive::Party> parties = reactive::parties_of(options.parties);
  if (cmd.spawn)
    for (const reactive::Party& party : parties)
      children.start(party.name, agent_command(cmd, options.parties, party));
  std::vector<std::string> names;
  for (const reactive::Party& party : parties) names.push_back(party.name);
  // Every party present, or the reason why not: a spawned agent that exited says so at once.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long long>(cmd.wait_agents_s * 1000));
  bool all_there = false;
  while (!all_there && std::chrono::steady_clock::now() < deadline) {
    all_there = transport.wait_for_presence(names, std::chrono::milliseconds(200));
    if (const auto gone = children.exited())
      throw UnavailableError(
          fmt::format("agent {} exited before the run (its error is above)", *gone));
  }
  if (!all_there) {
    std::vector<std::string> missing;
    for (const std::string& n : names)
      if (!transport.present(n)) missing.push_back(n);
    throw UnavailableError(fmt::format(
        "{}: team '{}': no agent {} within {} s (start them with `mars agent`, or --spawn)",
        cmd.broker.url, cmd.broker.team, fmt::join(missing, ", "), cmd.wait_agents_s));
  }
  reactive::SimulateResult result = reactive::run_control(pddl, options, transport, limits);
  for (const std::string& name : children.stop(std::chrono::milliseconds(5000)))
    warning("agent {} did not stop cleanly", name);
  messages = counts_json(transport.counts());
  return result;
}
#endif

ExitCode run_simulate(const SimulateCommand& cmd) {
  if (cmd.no_effect < 0 || cmd.no_effect > 1 || cmd.event_rate < 0 || cmd.event_rate > 1)
    throw UsageError("--no-effect and --event-rate are probabilities between 0 and 1");
  if (cmd.spawn && cmd.broker.url.empty()) throw UsageError("--spawn needs --broker");
  if (!cmd.failures.empty() && (cmd.no_effect > 0 || cmd.event_rate > 0))
    throw UsageError(
        "--failures is a failure model of its own: it replaces --no-effect and --event-rate "
        "(the variable-level random model); give one or the other");
#ifndef MARS_HAVE_MQTT
  if (!cmd.broker.url.empty())
    throw Error(ExitCode::Unsupported,
                "--broker: this mars was built without MQTT (install libmosquitto-dev and "
                "build again); in process is the default");
#endif
  OutputSet outputs;  // decided before the work
  if (!cmd.events.empty()) outputs.add(cmd.events);
  if (!cmd.report.empty()) outputs.add(cmd.report);

  sas::PddlText pddl{cmd.domain, cmd.problem, read_file(cmd.domain), read_file(cmd.problem)};
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  reactive::SimulateOptions options;
  options.parties = party_options(cmd.parties, pddl);
  options.max_ticks = cmd.max_ticks;
  options.random = {cmd.no_effect, cmd.event_rate, cmd.seed};
  options.tick_seconds = cmd.tick_seconds;
  options.reply_timeout =
      std::chrono::milliseconds(static_cast<long long>(cmd.reply_timeout_s * 1000));
  options.return_wait = std::chrono::milliseconds(static_cast<long long>(cmd.return_wait_s * 1000));
  if (!cmd.scenario.empty())
    options.scenario =
        reactive::read_scenario(cmd.scenario, parsed.domain, parsed.problem, cmd.max_ticks);
  ResourceLimits limits = limits_from_options(cmd.time_limit, cmd.memory_limit);
  if (!cmd.failures.empty()) {
    options.random.model = std::make_shared<const reactive::FailureModel>(
        reactive::load_failure_model(cmd.failures, pddl, limits));
    // Each agent's T' from it too, unless it is to be measured against today's seeding.
    if (!cmd.failures_world_only) options.parties.extend.failures = options.random.model;
  } else if (cmd.failures_world_only) {
    throw UsageError("--failures-world-only needs --failures");
  }

  EventLog log(outputs, cmd.events, !cmd.report.empty());
  if (!cmd.events.empty()) outputs.stage(cmd.events, "");  // a run without messages: empty
  reactive::SimulateResult result;
  nlohmann::json messages;  // over a broker: what went through Control's transport
  if (cmd.broker.url.empty()) {
    reactive::InProcessBus bus([&log](const reactive::Message& m) { log.add(m); });
    result = reactive::simulate(pddl, options, bus, limits);
  } else {
#ifdef MARS_HAVE_MQTT
    result = run_over_broker(cmd, pddl, options, limits, log, messages);
#endif
  }
  nlohmann::json summary = result.summary();
  summary["strategy"] = cmd.parties.strategy;
  summary["composition"] = cmd.parties.composition;
  const std::string transport = cmd.broker.url.empty() ? "in-process" : cmd.broker.url;
  summary["transport"] = transport;
  if (!messages.is_null()) summary["broker_messages"] = messages;
  if (!cmd.report.empty())
    outputs.stage(cmd.report, run_report("mars simulate", cmd.domain, cmd.problem, transport, "",
                                         options.parties, result, log));
  outputs.commit();
  fmt::print("{}\n", summary.dump(2));
  if (result.goal_reached) return ExitCode::Success;
  if (result.limit_hit) return result.memory_hit ? ExitCode::OutOfMemory : ExitCode::OutOfTime;
  if (result.unavailable) return ExitCode::Unavailable;
  return ExitCode::Incomplete;
}

}  // namespace

void setup_simulate(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<SimulateCommand>();
  auto* sub = app.add_subcommand(
      "simulate", "Run plan, execution, monitoring and repair against a simulated world");
  sub->add_option("domain", cmd->domain, "PDDL domain")->required();
  sub->add_option("problem", cmd->problem, "PDDL problem")->required();
  add_party_options(*sub, cmd->parties);
  sub->add_option("--scenario", cmd->scenario, "Scripted failures (JSON, see --help footer)");
  sub->add_option("--failures", cmd->failures,
                  "A failure model (docs/failure-models.md): the random failures are its "
                  "events (each tick, each with its probability, to one instance whose result "
                  "is a state of the task that keeps its mutex groups) and its no-effect "
                  "draws, so every world is one the domain allows; the agents' T' are seeded "
                  "from it too (in process; `mars agent` processes over a broker build the "
                  "default T')");
  sub->add_flag("--failures-world-only", cmd->failures_world_only,
                "With --failures: the model makes the world's failures only; the agents' T' are "
                "seeded as without a model (to measure the model's seeding against it)");
  sub->add_option("--no-effect", cmd->no_effect,
                  "The variable-level random model (without --failures): probability that an "
                  "action does nothing");
  sub->add_option("--event-rate", cmd->event_rate,
                  "The variable-level random model: probability per tick that a variable the "
                  "rest of the plan reads takes another value, drawn only among the values that "
                  "keep the task's mutex groups as its actions do (no group with two atoms "
                  "true; a group that held one atom still holds one); not a model of what the "
                  "domain's failures are");
  sub->add_option("--seed", cmd->seed, "Seed of the random failures (default 1)");
  sub->add_option("--max-ticks", cmd->max_ticks, "Stop after this many ticks (default 1000)")
      ->check(at_least(1));
  sub->add_option("--events", cmd->events, "Write every message and event here (JSON lines)");
  sub->add_option("--report", cmd->report,
                  "Write the run as a picture here: one self-contained HTML file");
  sub->add_option("--broker", cmd->broker.url,
                  "mqtt://HOST:PORT or mqtts://: the agents are `mars agent` processes on it");
  add_broker_options(*sub, cmd->broker);
  sub->add_flag("--spawn", cmd->spawn, "Start the agents as child processes (with --broker)");
  sub->add_option("--wait-agents", cmd->wait_agents_s,
                  "Seconds to wait for every agent to be present (default 30)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--reply-timeout", cmd->reply_timeout_s,
                  "Seconds Control waits for the agent whose turn it is (default 180)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--return-wait", cmd->return_wait_s,
                  "With --broker: seconds to wait for a gone agent to come back when there is no "
                  "plan without it (default 30; a `mars agent` started again joins in about 5)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--tick-seconds", cmd->tick_seconds,
                  "Each tick lasts at least this long (default 0: as fast as it goes)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--time-limit", cmd->time_limit, "e.g. 60, 5m (default: none)");
  sub->add_option("--memory-limit", cmd->memory_limit,
                  "e.g. 2G, 512M (default: none); stops the run cleanly like the time limit");
  sub->footer(
      "Scenario: {\"events\": [{\"tick\": 0, \"no_effect\": \"(navigate rover-a w2 w1)\"},\n"
      "  {\"tick\": 1, \"set\": \"(path w2 w1)\", \"value\": false}, {\"tick\": 2, \"remove\": "
      "\"(rock-at w1)\"}]}\n"
      "Example: mars simulate domains/mars/domain.pddl problems/mars/team.pddl \\\n"
      "  --agents rover-a,rover-b,lander-l --scenario problems/mars/team-scenario.json\n"
      "         mars simulate domains/mars/domain.pddl problems/mars/paper.pddl \\\n"
      "  --failures domains/mars/failures.json --seed 3\n"
      "Messages, topics and the protocol: docs/messages.md.\n"
      "Exit codes: 0 the goal holds; 12 it does not (no way left, or --max-ticks); 22 / 23 the\n"
      "memory / time limit stopped it; 31 bad input (a scenario's key named); 34 --broker in a\n"
      "mars built without MQTT; 35 the broker or an agent could not be reached; 36 bad usage;\n"
      "37 the broker refused Control's credentials, or a Control of this team is alive.");
  sub->callback([cmd, &result] { result = run_simulate(*cmd); });
}

}  // namespace mars::cli

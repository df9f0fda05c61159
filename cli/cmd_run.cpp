// `mars run DOMAIN PROBLEM --executor-cmd CMD | --executor-broker URL`: the execution loop
// of `mars simulate` with no simulated world: each action goes to an executor outside mars
// (a robot, a test rig) and the world is what the executors and the sensors report
// (reactive/control/external_world.h, docs/messages.md "Executors outside mars").
// Monitoring, repair, help and replanning are those of the simulation; the parties run in
// this process. stdout: the summary (JSON) with the world mars believes at the end;
// --events, --report as for simulate.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/party_options.h"
#include "cli/run_log.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "reactive/control/child_executor.h"
#include "reactive/control/external_world.h"
#include "reactive/control/simulate.h"
#include "reactive/transport/bus.h"
#ifdef MARS_HAVE_MQTT
#include "net/mqtt_executors.h"
#endif

namespace mars::cli {
namespace {

struct RunCommand {
  std::string domain, problem;
  PartyFlags parties;
  std::string executor_cmd;
  std::vector<std::string> sensor_cmds;
  std::string executor_broker;
  std::string team = "mars";
  double deadline_s = 10;
  double wait_executors_s = 30;
  int max_missed = 3;
  std::string events;
  std::string report;
  int max_ticks = 1000;
  double reply_timeout_s = 180;
  std::string time_limit;
  std::string memory_limit;
};

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

// One executor per agent when the command names `{agent}`, else one for the whole team;
// then the sensors, which run no actions.
std::vector<reactive::ExecutorEndpoint> child_executors(const RunCommand& cmd,
                                                        const std::vector<std::string>& agents) {
  std::vector<reactive::ExecutorEndpoint> out;
  if (cmd.executor_cmd.find("{agent}") != std::string::npos) {
    for (const std::string& agent : agents)
      out.push_back({std::make_unique<reactive::ChildExecutor>(
                         reactive::command_for_agent(cmd.executor_cmd, agent)),
                     {agent}});
  } else {
    out.push_back({std::make_unique<reactive::ChildExecutor>(cmd.executor_cmd), agents});
  }
  for (const std::string& sensor : cmd.sensor_cmds)
    out.push_back({std::make_unique<reactive::ChildExecutor>(sensor), {}});
  return out;
}

ExitCode run_run(const RunCommand& cmd) {
  if (cmd.executor_cmd.empty() == cmd.executor_broker.empty())
    throw UsageError("give the executors: --executor-cmd CMD or --executor-broker URL (one)");
  if (!cmd.sensor_cmds.empty() && cmd.executor_cmd.empty())
    throw UsageError("--sensor-cmd goes with --executor-cmd");
#ifndef MARS_HAVE_MQTT
  if (!cmd.executor_broker.empty())
    throw Error(ExitCode::Unsupported,
                "--executor-broker: this mars was built without MQTT (install libmosquitto-dev "
                "and build again); --executor-cmd works without it");
#endif
  OutputSet outputs;  // decided before the work
  if (!cmd.events.empty()) outputs.add(cmd.events);
  if (!cmd.report.empty()) outputs.add(cmd.report);

  sas::PddlText pddl{cmd.domain, cmd.problem, read_file(cmd.domain), read_file(cmd.problem)};
  reactive::SimulateOptions options;
  options.parties = party_options(cmd.parties, pddl);
  options.max_ticks = cmd.max_ticks;
  options.reply_timeout = millis(cmd.reply_timeout_s);
  ResourceLimits limits = limits_from_options(cmd.time_limit, cmd.memory_limit);
  const std::vector<std::string> agents =
      options.parties.team.empty() ? std::vector<std::string>{"agent"} : options.parties.team;

  reactive::ExecutorOptions executor_options;
  executor_options.deadline = millis(cmd.deadline_s);
  executor_options.wait_ready = millis(cmd.wait_executors_s);
  executor_options.max_missed = cmd.max_missed;
#ifdef MARS_HAVE_MQTT
  std::unique_ptr<net::MqttExecutors> broker;  // outlives the links it serves
#endif
  std::vector<reactive::ExecutorEndpoint> executors;
  if (!cmd.executor_cmd.empty()) {
    executors = child_executors(cmd, agents);
  } else {
#ifdef MARS_HAVE_MQTT
    broker = std::make_unique<net::MqttExecutors>(cmd.executor_broker, cmd.team,
                                                  millis(std::min(cmd.wait_executors_s, 10.0)));
    for (const std::string& agent : agents) executors.push_back({broker->link(agent), {agent}});
#endif
  }
  reactive::ExternalWorld world(pddl, agents, std::move(executors), executor_options, limits);
  world.connect();  // every executor ready, or exit 35 before anything runs

  EventLog log;
  reactive::InProcessBus bus([&log](const reactive::Message& m) { log.add(m); });
  const reactive::SimulateResult result =
      reactive::run_in_process(pddl, options, bus, limits, world);

  nlohmann::json summary = result.summary();
  summary["strategy"] = cmd.parties.strategy;
  summary["composition"] = cmd.parties.composition;
  const std::string executors_at = cmd.executor_cmd.empty() ? cmd.executor_broker : "stdio";
  summary["transport"] = "in-process";
  summary["executors"] = executors_at;
  summary["world"] = world.atoms();  // what mars believes at the end, from the executors
  if (!cmd.events.empty()) outputs.stage(cmd.events, log.text());
  if (!cmd.report.empty())
    outputs.stage(cmd.report, run_report("mars run", cmd.domain, cmd.problem, "in-process",
                                         executors_at, options.parties, result, log));
  outputs.commit();
  fmt::print("{}\n", summary.dump(2));
  if (result.goal_reached) return ExitCode::Success;
  if (result.limit_hit) return result.memory_hit ? ExitCode::OutOfMemory : ExitCode::OutOfTime;
  if (result.unavailable || !result.lost.empty()) return ExitCode::Unavailable;
  return ExitCode::Incomplete;
}

}  // namespace

void setup_run(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<RunCommand>();
  auto* sub = app.add_subcommand(
      "run", "Run plan, execution, monitoring and repair with executors outside mars (robots)");
  sub->add_option("domain", cmd->domain, "PDDL domain")->required();
  sub->add_option("problem", cmd->problem, "PDDL problem")->required();
  add_party_options(*sub, cmd->parties);
  sub->add_option("--executor-cmd", cmd->executor_cmd,
                  "Start the executors: one per agent when CMD has {agent} (replaced by its "
                  "name), else one for the team; JSON lines on its stdin and stdout");
  sub->add_option("--sensor-cmd", cmd->sensor_cmds,
                  "Start a sensor (runs no action, answers what it senses); repeatable");
  sub->add_option("--executor-broker", cmd->executor_broker,
                  "mqtt://HOST:PORT: each agent's executor is on this broker's topics");
  sub->add_option("--team", cmd->team, "The team's topic name on the broker (default mars)");
  sub->add_option("--deadline", cmd->deadline_s,
                  "Seconds an executor has to answer a dispatch or a sense request (default 10)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--wait-executors", cmd->wait_executors_s,
                  "Seconds to wait for every executor to be ready (default 30)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-missed", cmd->max_missed,
                  "Answers an executor may miss in a row (late, malformed) before it is taken "
                  "as gone (default 3)")
      ->check(at_least(1));
  sub->add_option("--max-ticks", cmd->max_ticks, "Stop after this many ticks (default 1000)")
      ->check(at_least(1));
  sub->add_option("--events", cmd->events, "Write every message and event here (JSON lines)");
  sub->add_option("--report", cmd->report,
                  "Write the run as a picture here: one self-contained HTML file");
  sub->add_option("--reply-timeout", cmd->reply_timeout_s,
                  "Seconds Control waits for the agent whose turn it is (default 180)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--time-limit", cmd->time_limit, "e.g. 60, 5m (default: none)");
  sub->add_option("--memory-limit", cmd->memory_limit, "e.g. 2G, 512M (default: none)");
  sub->footer(
      "Example: mars run domains/mars/domain.pddl problems/mars/team.pddl \\\n"
      "  --agents rover-a,rover-b,lander-l --report run.html \\\n"
      "  --executor-cmd \"python3 examples/executor/mars_executor.py --scenario "
      "problems/mars/team-scenario.json\"\n"
      "The executor protocol, its MQTT topics and what each failure of an executor does:\n"
      "docs/messages.md. A reference executor: examples/executor/.\n"
      "Exit codes: 0 the goal holds in the world the executors report; 12 it does not (no way\n"
      "left, or --max-ticks); 22 / 23 the memory / time limit stopped it; 31 bad input; 34 an\n"
      "executor of another protocol version, or --executor-broker in a mars built without\n"
      "MQTT; 35 an executor was not ready at the start, or was lost and the goal was not\n"
      "reached without it (or the broker could not be reached); 36 bad usage.");
  sub->callback([cmd, &result] { result = run_run(*cmd); });
}

}  // namespace mars::cli

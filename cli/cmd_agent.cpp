// `mars agent --broker mqtt://HOST:PORT --team T --name NAME DOMAIN PROBLEM | PLAN.json`:
// one party of a team (an execution agent with its planning agent, a monitor, or an
// executor) as a long-running process. It serves the messages of docs/messages.md on the
// team's topics until Control stops the run, or until SIGTERM / SIGINT.
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/message_text.h"
#include "cli/party_options.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "planner/plan_file.h"
#include "reactive/execution/agent_node.h"
#include "reactive/team/team_json.h"
#ifdef MARS_HAVE_MQTT
#include "cli/broker_options.h"
#include "net/mqtt_transport.h"
#endif

namespace mars::cli {
namespace {

struct AgentCommand {
  std::vector<std::string> inputs;  // DOMAIN PROBLEM, or PLAN.json
  PartyFlags parties;
  BrokerFlags broker;
  std::string name;
  std::string role = "agent";
  std::string time_limit;
  std::string memory_limit;
};

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested = true; }

#ifdef MARS_HAVE_MQTT
// The PDDL, the team and the first plan of `mars plan --agents ...` output.
void read_plan_input(const std::string& path, sas::PddlText& pddl,
                     reactive::AgentOptions& options) {
  const planner::PlanFile file = planner::read_plan_file(path);
  pddl = sas::pddl_text_from_source(file.source);
  if (!pddl.present())
    throw InputError::in_file(path,
                              "carries no PDDL (domain_text, problem_text): plan it with "
                              "`mars plan DOMAIN PROBLEM --agents ...`");
  if (!file.team.is_null() && options.team.empty())
    options.team = reactive::team_of_plan(file.team, path).agents;
  for (int op : file.plan.operators)
    options.first_plan.push_back(planner::pddl_action(file.task.operators[op].name));
  options.first_plan_cost = file.plan.cost;
}
#endif

ExitCode run_agent(const AgentCommand& cmd) {
#ifndef MARS_HAVE_MQTT
  (void)cmd;
  throw Error(ExitCode::Unsupported,
              "this mars was built without MQTT (libmosquitto): `mars agent` needs a broker. "
              "Install libmosquitto-dev and build again; `mars simulate` runs a team in one "
              "process without it");
#else
  if (cmd.broker.url.empty()) throw UsageError("--broker mqtt://HOST:PORT is required");
  if (cmd.inputs.size() != 1 && cmd.inputs.size() != 2)
    throw UsageError("give DOMAIN PROBLEM, or the PLAN.json of `mars plan --agents ...`");
  sas::PddlText pddl;
  reactive::AgentOptions options;
  if (cmd.inputs.size() == 2) {
    pddl = {cmd.inputs[0], cmd.inputs[1], read_file(cmd.inputs[0]), read_file(cmd.inputs[1])};
    options = party_options(cmd.parties, pddl);
  } else {
    read_plan_input(cmd.inputs[0], pddl, options);
    const std::vector<std::string> team = options.team;
    reactive::AgentOptions flags = party_options(cmd.parties, pddl);
    flags.first_plan = std::move(options.first_plan);
    flags.first_plan_cost = options.first_plan_cost;
    if (flags.team.empty()) flags.team = team;
    options = std::move(flags);
  }
  const reactive::Role role = reactive::parse_role(cmd.role);
  bool known = false;
  for (const reactive::Party& p : reactive::parties_of(options))
    known = known || (p.name == cmd.name && p.role == role);
  if (!known)
    throw UsageError(fmt::format("'{}' as {} is not a party of this team ({} composition)",
                                 cmd.name, cmd.role, cmd.parties.composition));
  ResourceLimits limits = limits_from_options(cmd.time_limit, cmd.memory_limit);

  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  net::MqttTransport transport(mqtt_options(cmd.broker, cmd.name, talking_parties(options)));
  progress("{}: {} on {} team {} (session {})", cmd.name, cmd.role, cmd.broker.url, cmd.broker.team,
           transport.session());
  reactive::AgentNode node({cmd.name, role}, pddl, options, transport, limits);
  node.serve([&] { return !stop_requested.load() && !transport.displaced(); },
             std::chrono::milliseconds(200));
  // One line a supervisor (or bench/fleet_day.py) can read: what went through this party.
  progress("{}: messages: {}", cmd.name, counts_text(transport.counts()));
  if (transport.displaced())
    throw RefusedError(
        fmt::format("{}: another party named {} joined team {} after this one; "
                    "this one stops",
                    cmd.name, cmd.name, cmd.broker.team));
  if (node.control_lost()) return ExitCode::Unavailable;
  progress("{}: {}", cmd.name, node.stopped() ? "the run is over" : "stopped by a signal");
  return ExitCode::Success;
#endif
}

}  // namespace

void setup_agent(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<AgentCommand>();
  auto* sub = app.add_subcommand("agent",
                                 "Run one agent of a team as its own process, over an MQTT broker");
  sub->add_option("inputs", cmd->inputs, "DOMAIN PROBLEM, or the PLAN.json of `mars plan --agents`")
      ->required();
  sub->add_option("--broker", cmd->broker.url, "mqtt://HOST:PORT or mqtts://HOST:PORT")->required();
  add_broker_options(*sub, cmd->broker);
  sub->add_option("--name", cmd->name, "This party's name: an agent, or monitor")->required();
  sub->add_option("--role", cmd->role,
                  "agent (default), monitor or executor (with --composition one-monitor)");
  add_party_options(*sub, cmd->parties);
  sub->add_option("--time-limit", cmd->time_limit, "e.g. 60, 5m (default: none)");
  sub->add_option("--memory-limit", cmd->memory_limit, "e.g. 2G, 512M (default: none)");
  sub->footer(
      "Example: mars agent --broker mqtt://localhost:1883 --team demo --name rover-a \\\n"
      "  --agents rover-a,rover-b,lander-l domains/mars/domain.pddl problems/mars/team.pddl\n"
      "then: mars simulate ... --broker mqtt://localhost:1883 --team demo (same team flags).\n"
      "Stops when Control ends the run, or on SIGTERM / SIGINT. Messages and topics:\n"
      "docs/messages.md. Exit codes: 0 stopped; 31 bad input; 34 built without MQTT; 35 the\n"
      "broker could not be reached, or Control went away without stopping the run; 36 bad\n"
      "usage; 37 the broker refused the credentials, or another party of this name and team\n"
      "is alive (or joined later).");
  sub->callback([cmd, &result] { result = run_agent(*cmd); });
}

}  // namespace mars::cli

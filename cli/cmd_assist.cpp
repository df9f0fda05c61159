// `mars assist --helper TS ... --state S --request ANSWER.json`: execution-execution
// coordination. The agent whose `mars repair` answered needs-help asks the other agents of
// its team; each answers from its own T' (can help, with its path and its way back onto
// the team's plan; cannot; will not), the cheapest helper is chosen, and the team's
// continuation is printed. With no helper: needs-replan (exit 12), or with --replan the
// team's new plan from the observed state, projected on each agent.
#include <fmt/format.h>

#include <memory>

#include "cli/commands.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"
#include "core/json_reader.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/observation/observed_state.h"
#include "reactive/repair/reground.h"
#include "reactive/team/assist.h"
#include "reactive/tprime/ts_file.h"

namespace mars::cli {
namespace {

struct AssistCommand {
  std::vector<std::string> helpers;
  std::string state_json;
  std::string state_pddl;
  std::string request_file;
  std::string from;
  std::vector<std::string> fluents;
  std::string policy = "keep-goals";
  long long online_budget = 20000;
  bool replan = false;
  std::string time_limit;
  std::string memory_limit;
  std::string write_problem;
};

// The request: a `mars repair` answer (its "agent" and the fluents of its "help"), or the
// command line's --from and --fluent (which win over the file's).
reactive::AssistRequest read_request(const AssistCommand& cmd) {
  reactive::AssistRequest request;
  if (!cmd.request_file.empty()) {
    request = read_json_text(
        read_file(cmd.request_file), cmd.request_file, [&](const nlohmann::json& answer) {
          reactive::AssistRequest r;
          const JsonReader in(cmd.request_file);
          const nlohmann::json& root = in.object(answer, "");
          if (const auto* agent = in.find(root, "agent", "")) r.from = in.string(*agent, "agent");
          const nlohmann::json* help = in.find(root, "help", "");
          const nlohmann::json* status = in.find(root, "status", "");
          // no-helper: nobody's actions reach what the agent needs; the team replans.
          if (help == nullptr && status && in.string(*status, "status") == "no-helper") {
            r.nobody_can_help = true;
            return r;
          }
          if (help == nullptr)
            in.fail("help",
                    "the answer asks for no help (is it a needs-help or no-helper "
                    "answer of `mars repair`?)");
          const nlohmann::json& list = in.array(*help, "help");
          for (std::size_t k = 0; k < list.size(); ++k) {
            const std::string key = json_index("help", k);
            r.fluents.push_back(
                in.string(in.member(list[k], "fluent", key), json_key(key, "fluent")));
          }
          return r;
        });
  }
  if (!cmd.request_file.empty()) request.source = cmd.request_file;
  if (!cmd.from.empty()) request.from = cmd.from;
  if (!cmd.fluents.empty()) request.fluents = cmd.fluents;
  if (request.from.empty())
    throw UsageError("name the agent asking: --from AGENT (or a --request answer with \"agent\")");
  if (request.fluents.empty() && !request.nobody_can_help)
    throw UsageError("name the fluents: --fluent ATOM or --request");
  return request;
}

nlohmann::json helper_json(const reactive::TransitionSystem& ts, const reactive::HelperAnswer& h) {
  auto actions = [&](const std::vector<int>& ops) {
    nlohmann::json out = nlohmann::json::array();
    for (int op : ops) out.push_back(planner::pddl_action(ts.task.operators[op].name));
    return out;
  };
  nlohmann::json out = {{"agent", h.agent},
                        {"answer", reactive::verdict_name(h.verdict)},
                        {"expanded", h.expanded},
                        {"time_us", h.seconds * 1e6},
                        {"cpu_us", h.cpu_seconds * 1e6}};
  if (!h.path.empty() || h.verdict == reactive::HelpVerdict::CanHelp) {
    out["path"] = actions(h.path);
    out["path_cost"] = h.path_cost;
  }
  if (h.back) {
    out["back"] = {{"status", reactive::status_name(h.back->status)},
                   {"recovery", actions(h.back->recovery)},
                   {"recovery_cost", h.back->recovery_cost},
                   {"resume_step", h.back->resume_step >= 0 ? nlohmann::json(h.back->resume_step)
                                                            : nlohmann::json()}};
  }
  if (h.total_cost >= 0) out["total_cost"] = h.total_cost;
  if (!h.reason.empty()) out["reason"] = h.reason;
  return out;
}

ExitCode run_assist(const AssistCommand& cmd) {
  if (cmd.state_json.empty() == cmd.state_pddl.empty())
    throw UsageError("give the observed state with exactly one of --state or --state-pddl");
  reactive::AssistOptions options;
  options.policy = reactive::parse_policy(cmd.policy);
  options.online_budget = cmd.online_budget;
  options.replan = cmd.replan;
  if (!cmd.time_limit.empty()) options.time_limit_s = parse_duration_seconds(cmd.time_limit);
  const reactive::AssistRequest request = read_request(cmd);  // usage errors first
  OutputSet outputs;
  if (!cmd.write_problem.empty()) outputs.add(cmd.write_problem);
  ResourceLimits limits = limits_from_options(cmd.time_limit, cmd.memory_limit);

  Timer timer;
  std::vector<std::unique_ptr<reactive::TransitionSystem>> systems;
  std::vector<std::unique_ptr<reactive::RepairContext>> contexts;
  for (const std::string& path : cmd.helpers) {
    systems.push_back(std::make_unique<reactive::TransitionSystem>(reactive::read_ts_file(path)));
    contexts.push_back(std::make_unique<reactive::RepairContext>(*systems.back()));
  }
  const double load_s = timer.seconds();
  timer.reset();
  const std::string state_file = cmd.state_json.empty() ? cmd.state_pddl : cmd.state_json;
  const reactive::ObservedAtoms atoms = cmd.state_json.empty()
                                            ? reactive::read_state_pddl_file(cmd.state_pddl)
                                            : reactive::read_state_json_file(cmd.state_json);
  std::vector<reactive::HelperInput> helpers;
  for (std::size_t k = 0; k < contexts.size(); ++k)
    helpers.push_back(
        {contexts[k].get(), contexts[k]->observations().read(atoms, state_file), cmd.helpers[k]});
  const reactive::AssistAnswer answer = reactive::assist(request, helpers, options, limits);
  const double query_s = timer.seconds();

  nlohmann::json out = {{"status", reactive::assist_status_name(answer.status)},
                        {"request", {{"from", request.from}, {"fluents", request.fluents}}},
                        {"policy", reactive::policy_name(options.policy)}};
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < answer.helpers.size(); ++k)
    list.push_back(helper_json(*systems[k], answer.helpers[k]));
  out["helpers"] = list;
  out["chosen"] =
      answer.chosen >= 0 ? nlohmann::json(answer.helpers[answer.chosen].agent) : nlohmann::json();
  out["continuation"] = answer.continuation;
  out["continuation_complete"] = answer.complete;
  if (answer.status == reactive::AssistStatus::Replanned) {
    const std::vector<std::string>& team = systems[0]->options.team;
    nlohmann::json per_agent = nlohmann::json::object();
    for (const std::string& agent : team) per_agent[agent] = nlohmann::json::array();
    for (const std::string& action : answer.replan_actions) {
      const int owner = reactive::operator_owner(action.substr(1, action.size() - 2), team);
      if (owner >= 0) per_agent[team[owner]].push_back(action);
    }
    out["replan"] = {{"plan", answer.replan_actions}, {"per_agent", per_agent}};
  }
  if (!answer.reason.empty()) out["reason"] = answer.reason;
  if (!cmd.write_problem.empty()) {
    const reactive::TransitionSystem& ts = *systems[0];
    if (!ts.pddl.present())
      throw UsageError("--write-problem needs the PDDL text, and this T' came from a .sas task");
    outputs.stage(cmd.write_problem,
                  reactive::problem_from_state(ts.pddl, helpers[0].observation.true_atoms));
  }
  outputs.commit();
  out["timings"] = {{"load_s", load_s}, {"query_s", query_s}};
  fmt::print("{}\n", out.dump(2));
  if (answer.status != reactive::AssistStatus::NeedsReplan) return ExitCode::Success;
  // Nobody helped because a limit stopped the searches: say which (as mars repair does).
  switch (limits.check_now()) {
    case LimitHit::Time:
      return ExitCode::OutOfTime;
    case LimitHit::Memory:
      return ExitCode::OutOfMemory;
    default:
      return ExitCode::Incomplete;
  }
}

}  // namespace

void setup_assist(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<AssistCommand>();
  auto* sub = app.add_subcommand(
      "assist", "Ask the other agents of a team for the fluents a failed agent needs (JSON)");
  sub->add_option("--helper", cmd->helpers,
                  "A helper's T' (`mars extend DIR/AGENT.json`); repeat for each helper")
      ->required();
  sub->add_option("--state", cmd->state_json, "The observed state (JSON, as for mars repair)");
  sub->add_option("--state-pddl", cmd->state_pddl, "The observed state as a PDDL problem's :init");
  sub->add_option("--request", cmd->request_file,
                  "A needs-help answer of `mars repair` (its \"agent\" and \"help\" fluents)");
  sub->add_option("--from", cmd->from, "The agent asking");
  sub->add_option("--fluent", cmd->fluents, "A fluent to achieve, \"(pred a b)\" (repeat)");
  sub->add_option("--policy", cmd->policy,
                  "When a helper will help: always, keep-goals (only if it gets back onto "
                  "the team's plan: default), never");
  sub->add_option("--online-budget", cmd->online_budget,
                  "Expansions of each helper's search (default 20000)")
      ->check(at_least(1));
  sub->add_flag("--replan", cmd->replan,
                "With no helper: the team replans from the observed state with every "
                "agent's actions");
  sub->add_option("--time-limit", cmd->time_limit, "e.g. 10, 10s, 1m (default: none)");
  sub->add_option("--memory-limit", cmd->memory_limit, "e.g. 2G, 512M (default: none)");
  sub->add_option("--write-problem", cmd->write_problem,
                  "Also write the observed state as a PDDL problem (for mars validate)");
  sub->footer(
      "Example: mars assist --helper team/rover-b.mars --state s.json --request need.json\n"
      "Exit codes: 0 helped or replanned; 12 nobody helps (needs-replan); 22 / 23 the memory /\n"
      "time limit stopped the searches; 31 bad input (a\n"
      "fluent the team does not share, T's of different tasks); 36 an agent outside the team.");
  sub->callback([cmd, &result] { result = run_assist(*cmd); });
}

}  // namespace mars::cli

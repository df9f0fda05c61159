// `mars assist --helper TS ... --state S --request ANSWER.json`: execution-execution
// coordination. The agent whose `mars repair` answered needs-help asks the other agents of
// its team; each answers from its own T' (can help, with its path and its way back onto
// the team's plan; cannot; will not), the cheapest helper is chosen, and the team's
// continuation is printed. With no helper: needs-replan (exit 12), or with --replan the
// team's new plan from the observed state, projected on each agent. With `--stream` the
// helpers' T's are loaded once, and each line of stdin (an observed state with its request)
// gets its answer on one line of stdout: how a team's monitor calls mars.
#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/done_steps.h"
#include "cli/json_lines.h"
#include "cli/kept_until_exit.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"
#include "core/json_reader.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/execution/replanning.h"
#include "reactive/observation/observed_state.h"
#include "reactive/observation/reground.h"
#include "reactive/team/assist.h"
#include "reactive/tprime/ts_file.h"

namespace mars::cli {
namespace {

struct AssistCommand {
  std::vector<std::string> helpers;
  std::string state_json;
  std::string state_pddl;
  bool stream = false;
  std::string request_file;
  std::string from;
  std::vector<std::string> fluents;
  std::string policy = "keep-goals";
  long long online_budget = 20000;
  bool replan = false;
  std::string time_limit;
  std::string memory_limit;
  std::string write_problem;
  std::vector<int> done;  // plan steps done (1-based), when not the first ones
};

// The request of a needs-help answer of `mars repair`: its "agent" and the fluents of its
// "help" (`prefix`: where the answer lies, for messages). Throws JsonKeyError.
reactive::AssistRequest request_of_answer(const nlohmann::json& answer, const JsonReader& in,
                                          const std::string& prefix) {
  reactive::AssistRequest r;
  const nlohmann::json& root = in.object(answer, prefix);
  if (const auto* agent = in.find(root, "agent", prefix))
    r.from = in.string(*agent, json_key(prefix, "agent"));
  const std::string help_key = json_key(prefix, "help");
  const nlohmann::json* help = in.find(root, "help", prefix);
  const nlohmann::json* status = in.find(root, "status", prefix);
  // no-helper: nobody's actions reach what the agent needs; the team replans.
  if (help == nullptr && status && in.string(*status, json_key(prefix, "status")) == "no-helper") {
    r.nobody_can_help = true;
    return r;
  }
  if (help == nullptr)
    in.fail(help_key,
            "the answer asks for no help (is it a needs-help or no-helper answer of `mars "
            "repair`?)");
  const nlohmann::json& list = in.array(*help, help_key);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string key = json_index(help_key, k);
    r.fluents.push_back(in.string(in.member(list[k], "fluent", key), json_key(key, "fluent")));
  }
  return r;
}

// The request: a `mars repair` answer (--request), with the command line's --from and
// --fluent winning over it. Under --stream these are the lines' defaults.
reactive::AssistRequest read_request(const AssistCommand& cmd) {
  reactive::AssistRequest request;
  if (!cmd.request_file.empty()) {
    request = read_json_text(read_file(cmd.request_file), cmd.request_file,
                             [&](const nlohmann::json& answer) {
                               return request_of_answer(answer, JsonReader(cmd.request_file), "");
                             });
    request.source = cmd.request_file;
  }
  if (!cmd.from.empty()) request.from = cmd.from;
  if (!cmd.fluents.empty()) request.fluents = cmd.fluents;
  return request;
}

void require_complete(const reactive::AssistRequest& request) {
  if (request.from.empty())
    throw UsageError("name the agent asking: --from AGENT (or a --request answer with \"agent\")");
  if (request.fluents.empty() && !request.nobody_can_help)
    throw UsageError("name the fluents: --fluent ATOM or --request");
}

nlohmann::json helper_json(const reactive::TransitionSystem& ts, const reactive::HelperAnswer& h) {
  auto actions = [&](const std::vector<int>& ops) {
    nlohmann::json out = nlohmann::json::array();
    for (int op : ops) out.push_back(reactive::pddl_action(ts.view(), op));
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

// The helpers' T's, each loaded once with its repair context.
struct Helpers {
  std::vector<std::unique_ptr<reactive::TransitionSystem>> systems;
  std::vector<std::unique_ptr<reactive::RepairContext>> contexts;
  std::vector<std::string> files;
};

Helpers load_helpers(const std::vector<std::string>& files) {
  Helpers h;
  h.files = files;
  for (const std::string& path : files) {
    h.systems.push_back(std::make_unique<reactive::TransitionSystem>(reactive::read_ts_file(path)));
    h.contexts.push_back(std::make_unique<reactive::RepairContext>(*h.systems.back()));
  }
  return h;
}

struct Answered {
  nlohmann::json out;
  reactive::AssistAnswer answer;
  std::vector<reactive::HelperInput> helpers;
};

// One request answered from the helpers' observations of `atoms`.
Answered answer_request(const Helpers& h, const reactive::AssistRequest& request,
                        const reactive::AssistOptions& options, bool replan,
                        const reactive::ObservedAtoms& atoms, const std::string& state_file,
                        ResourceLimits& limits) {
  Answered a;
  // Helpers on one task (a team's T's: the same digest) read the state alike: read it once.
  for (std::size_t k = 0; k < h.contexts.size(); ++k) {
    const reactive::TaskSource& task = *h.systems[k]->task_source;
    const bool same = k > 0 && task.digest() == h.systems[0]->task_source->digest() &&
                      h.systems[k]->view().num_variables() == h.systems[0]->view().num_variables();
    a.helpers.push_back(
        {h.contexts[k].get(),
         same ? a.helpers[0].observation : h.contexts[k]->observations().read(atoms, state_file),
         h.files[k]});
  }
  a.answer = replan ? reactive::assist_then_replan(request, a.helpers, options, limits)
                    : reactive::assist(request, a.helpers, options, limits);
  const reactive::AssistAnswer& answer = a.answer;
  nlohmann::json& out = a.out;
  out = {{"status", reactive::assist_status_name(answer.status)},
         {"request", {{"from", request.from}, {"fluents", request.fluents}}},
         {"policy", reactive::policy_name(options.policy)}};
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < answer.helpers.size(); ++k)
    list.push_back(helper_json(*h.systems[k], answer.helpers[k]));
  out["helpers"] = list;
  out["chosen"] =
      answer.chosen >= 0 ? nlohmann::json(answer.helpers[answer.chosen].agent) : nlohmann::json();
  out["continuation"] = answer.continuation;
  out["continuation_complete"] = answer.complete;
  if (answer.status == reactive::AssistStatus::Replanned) {
    const std::vector<std::string>& team = h.systems[0]->options.team;
    nlohmann::json per_agent = nlohmann::json::object();
    for (const std::string& agent : team) per_agent[agent] = nlohmann::json::array();
    for (const std::string& action : answer.replan_actions) {
      const int owner = reactive::operator_owner(action.substr(1, action.size() - 2), team);
      if (owner >= 0) per_agent[team[owner]].push_back(action);
    }
    out["replan"] = {{"plan", answer.replan_actions}, {"per_agent", per_agent}};
  }
  if (!answer.reason.empty()) out["reason"] = answer.reason;
  return a;
}

reactive::AssistOptions assist_options(const AssistCommand& cmd) {
  reactive::AssistOptions options;
  options.policy = reactive::parse_policy(cmd.policy);
  options.online_budget = cmd.online_budget;
  if (!cmd.time_limit.empty()) options.time_limit_s = parse_duration_seconds(cmd.time_limit);
  return options;
}

// One line of the stream: the JSON of --state, with the request ("request": a needs-help
// answer of `mars repair`, and/or "from" and "fluents") and optionally "policy"; what a line
// leaves out is the command line's.
nlohmann::json answer_line(const Helpers& h, const AssistCommand& cmd,
                           const reactive::AssistRequest& defaults, const std::string& line,
                           const std::string& where) {
  nlohmann::json state = parse_json_text(line, where);
  reactive::AssistRequest request = defaults;
  request.source = where;
  reactive::AssistOptions options = assist_options(cmd);
  if (state.is_object()) {
    try {
      const JsonReader in(where);
      if (auto it = state.find("request"); it != state.end()) {
        const reactive::AssistRequest asked = request_of_answer(*it, in, "request");
        if (!asked.from.empty()) request.from = asked.from;
        request.fluents = asked.fluents;
        request.nobody_can_help = asked.nobody_can_help;
        state.erase(it);
      }
      if (auto it = state.find("from"); it != state.end()) {
        request.from = in.string(*it, "from");
        state.erase(it);
      }
      if (auto it = state.find("fluents"); it != state.end()) {
        const nlohmann::json& list = in.array(*it, "fluents");
        request.fluents.clear();
        for (std::size_t k = 0; k < list.size(); ++k)
          request.fluents.push_back(in.string(list[k], json_index("fluents", k)));
        state.erase(it);
      }
      if (auto it = state.find("done"); it != state.end()) {
        request.done = done_flags_of_key(*it, h.systems[0]->plan_length(), where);
        state.erase(it);
      }
      if (auto it = state.find("policy"); it != state.end()) {
        options.policy = reactive::parse_policy(in.string(*it, "policy"));
        state.erase(it);
      }
    } catch (const JsonKeyError& e) {
      throw locate_json_error(e, line);
    } catch (const UsageError& e) {
      throw InputError::in_file(where, std::string("key 'policy': ") + e.what());
    }
  }
  if (request.from.empty() || request.fluents.empty())
    throw InputError::in_file(where,
                              "no request: give \"request\" (a needs-help answer of `mars "
                              "repair`) or \"from\" and \"fluents\" (or --request, --from, "
                              "--fluent)");
  Timer timer;
  ResourceLimits limits(options.time_limit_s, std::nullopt);
  Answered a = answer_request(h, request, options, cmd.replan,
                              reactive::atoms_from_state_json(state, where), where, limits);
  a.out["timings"] = {{"query_s", timer.seconds()}};
  return a.out;
}

// Until end of input: each line answered on its own line, flushed; a bad line gets an error
// answer and the stream goes on. `defaults`: the command line's request. Exit 0 once the
// input ends.
ExitCode run_stream(const Helpers& h, const AssistCommand& cmd,
                    const reactive::AssistRequest& defaults) {
  return serve_json_lines("assist", "requests",
                          [&](const std::string& line, const std::string& where) {
                            return answer_line(h, cmd, defaults, line, where);
                          });
}

ExitCode run_assist(const AssistCommand& cmd) {
  const int inputs =
      (cmd.state_json.empty() ? 0 : 1) + (cmd.state_pddl.empty() ? 0 : 1) + (cmd.stream ? 1 : 0);
  if (inputs != 1)
    throw UsageError(
        "give the observed state with exactly one of --state, --state-pddl or --stream");
  if (cmd.stream && !cmd.write_problem.empty())
    throw UsageError("--write-problem takes one state, not a --stream");
  const reactive::AssistOptions options = assist_options(cmd);
  reactive::AssistRequest request = read_request(cmd);  // usage errors first
  if (!cmd.stream) require_complete(request);
  OutputSet outputs;
  if (!cmd.write_problem.empty()) outputs.add(cmd.write_problem);
  ResourceLimits limits = limits_from_options(cmd.time_limit, cmd.memory_limit);

  Timer timer;
  const Helpers& h = make_kept_until_exit<Helpers>(load_helpers(cmd.helpers));
  const double load_s = timer.seconds();
  if (!cmd.done.empty()) request.done = done_flags(cmd.done, h.systems[0]->plan_length(), "--done");
  if (cmd.stream) {
    progress("assist --stream: {} helpers loaded in {:.1f} ms; one request a line on stdin",
             h.systems.size(), load_s * 1e3);
    return run_stream(h, cmd, request);
  }
  timer.reset();
  const std::string state_file = cmd.state_json.empty() ? cmd.state_pddl : cmd.state_json;
  const reactive::ObservedAtoms atoms = cmd.state_json.empty()
                                            ? reactive::read_state_pddl_file(cmd.state_pddl)
                                            : reactive::read_state_json_file(cmd.state_json);
  Answered a = answer_request(h, request, options, cmd.replan, atoms, state_file, limits);
  const double query_s = timer.seconds();
  if (!cmd.write_problem.empty()) {
    const reactive::TransitionSystem& ts = *h.systems[0];
    if (!ts.pddl.present())
      throw UsageError("--write-problem needs the PDDL text, and this T' came from a .sas task");
    outputs.stage(cmd.write_problem,
                  reactive::problem_from_state(ts.pddl, a.helpers[0].observation.true_atoms));
  }
  outputs.commit();
  a.out["timings"] = {{"load_s", load_s}, {"query_s", query_s}};
  fmt::print("{}\n", a.out.dump(2));
  if (a.answer.status != reactive::AssistStatus::NeedsReplan) return ExitCode::Success;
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
  sub->add_flag("--stream", cmd->stream,
                "Read one request a line on stdin (the JSON of --state with \"request\": a "
                "needs-help answer, or \"from\" and \"fluents\"; optionally \"policy\"), "
                "answer each on one line of stdout");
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
  sub->add_option("--done", cmd->done,
                  "The plan steps done, by number (1,2,5), as given to mars repair: a helper's "
                  "way back rejoins at a kernel of the steps still to run")
      ->delimiter(',')
      ->check(at_least(1));
  sub->add_option("--write-problem", cmd->write_problem,
                  "Also write the observed state as a PDDL problem (for mars validate)");
  sub->footer(
      "Example: mars assist --helper team/rover-b.mars --state s.json --request need.json\n"
      "Exit codes: 0 helped or replanned; 12 nobody helps (needs-replan); 22 / 23 the memory /\n"
      "time limit stopped the searches; 31 bad input (a\n"
      "fluent the team does not share, T's of different tasks); 36 an agent outside the team.\n"
      "--stream exits 0 at the end of input; a bad line gets\n"
      "{\"status\": \"error\", \"line\": N, \"exit_code\": 31, ...}.");
  sub->callback([cmd, &result] { result = run_assist(*cmd); });
}

}  // namespace mars::cli

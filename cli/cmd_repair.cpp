// `mars repair ts.mars --state s.json`: the recovery from an observed state back onto the
// plan, looked up in T' (or searched online, or replanned), as JSON on stdout. With
// `--stream`, a monitor keeps one process: one observed state a line on stdin, one answer a
// line on stdout.
#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/done_steps.h"
#include "cli/json_lines.h"
#include "cli/kept_until_exit.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/json_file.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "reactive/execution/replanning.h"
#include "reactive/observation/observed_state.h"
#include "reactive/observation/reground.h"
#include "reactive/repair/answer_json.h"
#include "reactive/repair/repair.h"
#include "reactive/tprime/ts_file.h"
#include "sas/output_sas.h"

namespace mars::cli {
namespace {

struct RepairCommand {
  std::string ts_path;
  std::string state_json;
  std::string state_pddl;
  bool stream = false;
  std::string rejoin = "any";
  std::string time_limit;
  std::string memory_limit;
  std::optional<int> failed_step;
  std::optional<int> at_step;
  std::vector<int> done;  // plan steps done (1-based), when not the first ones
  long long online_budget = 20000;
  bool replan = false;
  std::string write_sas;
  std::string write_problem;
};

// The reactive planner's answer, and with --replan the planning agent's when it has none.
reactive::RepairAnswer answer_of(const reactive::RepairContext& context,
                                 const reactive::RepairQuery& query, bool replan) {
  return replan ? reactive::repair_then_replan(context, query) : reactive::repair(context, query);
}

reactive::RepairQuery query_defaults(const RepairCommand& cmd) {
  reactive::RepairQuery query;
  query.failed_step = cmd.failed_step;
  query.at_step = cmd.at_step;
  query.rejoin = cmd.rejoin == "next" ? reactive::Rejoin::Next : reactive::Rejoin::Any;
  query.online_budget = cmd.online_budget;
  if (!cmd.time_limit.empty()) query.time_limit_s = parse_duration_seconds(cmd.time_limit);
  return query;
}

// Unsolvable (--replan proved it, nobody to ask): 10 or 11 as `mars plan`, by translation
// (of the PDDL grounded again) or by search. No answer: 23 when the time limit stopped the
// online search or the replanning (as `mars plan` out of time), else 12. `seconds` is how long
// reactive::repair took; its ResourceLimits start with the call, so a search stopped at or after
// the limit was stopped by it.
ExitCode exit_code_of(const reactive::RepairAnswer& answer, const reactive::RepairQuery& query,
                      double seconds) {
  if (answer.status == reactive::RepairStatus::Unsolvable)
    return answer.replan_search ? ExitCode::UnsolvableBySearch : ExitCode::UnsolvableByTranslation;
  if (answer.status != reactive::RepairStatus::NeedsHelp &&
      answer.status != reactive::RepairStatus::NeedsReplan &&
      answer.status != reactive::RepairStatus::NoHelper)
    return ExitCode::Success;
  const bool replan_timed_out =
      answer.replan_search && answer.replan_search->status == planner::SearchStatus::OutOfTime;
  const bool search_timed_out =
      answer.budget_hit && query.time_limit_s && seconds >= *query.time_limit_s;
  return replan_timed_out || search_timed_out ? ExitCode::OutOfTime : ExitCode::Incomplete;
}

// One line of the stream: the JSON of --state, and optionally "failed_step", "step" and
// "rejoin" for this state only (the command line's are the defaults).
nlohmann::json answer_line(const reactive::RepairContext& context,
                           const reactive::RepairQuery& defaults, bool replan,
                           const std::string& line, const std::string& where) {
  nlohmann::json state = parse_json_text(line, where);
  reactive::RepairQuery query = defaults;
  if (state.is_object()) {
    auto take_int = [&](const char* key, std::optional<int>& into) {
      auto it = state.find(key);
      if (it == state.end()) return;
      if (!it->is_number_integer())
        throw InputError::in_file(where, fmt::format("key '{}': expected an integer", key));
      into = it->get<int>();
      state.erase(it);
    };
    take_int("failed_step", query.failed_step);
    take_int("step", query.at_step);
    if (auto it = state.find("done"); it != state.end()) {
      query.done = done_flags_of_key(*it, context.ts().plan_length(), where);
      state.erase(it);
    }
    if (auto it = state.find("rejoin"); it != state.end()) {
      if (*it != "next" && *it != "any")
        throw InputError::in_file(where, "key 'rejoin': expected \"next\" or \"any\"");
      query.rejoin = *it == "next" ? reactive::Rejoin::Next : reactive::Rejoin::Any;
      state.erase(it);
    }
  }
  Timer timer;
  query.observation =
      context.observations().read(reactive::atoms_from_state_json(state, where), where);
  const reactive::RepairAnswer answer = answer_of(context, query, replan);
  nlohmann::json out = reactive::answer_to_json(context.ts(), query, answer);
  out["timings"] = {{"query_s", timer.seconds()}};
  return out;
}

// Until end of input: each line answered on its own line, flushed; a bad line gets an
// error answer and the stream goes on. Exit 0 once the input ends.
ExitCode run_stream(const reactive::RepairContext& context, const RepairCommand& cmd) {
  reactive::RepairQuery defaults = query_defaults(cmd);
  if (!cmd.done.empty()) defaults.done = done_flags(cmd.done, context.ts().plan_length(), "--done");
  return serve_json_lines("repair", "states",
                          [&](const std::string& line, const std::string& where) {
                            return answer_line(context, defaults, cmd.replan, line, where);
                          });
}

ExitCode run_repair(const RepairCommand& cmd) {
  const int inputs =
      (cmd.state_json.empty() ? 0 : 1) + (cmd.state_pddl.empty() ? 0 : 1) + (cmd.stream ? 1 : 0);
  if (inputs != 1)
    throw UsageError(
        "give the observed state with exactly one of --state, --state-pddl or "
        "--stream");
  if (cmd.stream && (!cmd.write_sas.empty() || !cmd.write_problem.empty()))
    throw UsageError("--write-sas and --write-problem take one state, not a --stream");
  OutputSet outputs;  // decided before the work
  if (!cmd.write_sas.empty()) outputs.add(cmd.write_sas);
  if (!cmd.write_problem.empty()) outputs.add(cmd.write_problem);
  std::optional<std::size_t> memory_limit;
  if (!cmd.memory_limit.empty()) memory_limit = parse_memory_bytes(cmd.memory_limit);
  ResourceLimits limits(std::nullopt, memory_limit);
  if (memory_limit) limits.install_address_space_cap();
  const reactive::RepairQuery defaults = query_defaults(cmd);  // usage errors first

  Timer total;
  Timer timer;
  const auto& ts =
      make_kept_until_exit<reactive::TransitionSystem>(reactive::read_ts_file(cmd.ts_path));
  const double load_s = timer.seconds();
  timer.reset();
  const auto& context = make_kept_until_exit<reactive::RepairContext>(ts);
  const double prepare_s = timer.seconds();
  if (cmd.stream) {
    progress("repair --stream: T' of {} states loaded in {:.1f} ms; one state a line on stdin",
             ts.num_states(), (load_s + prepare_s) * 1e3);
    return run_stream(context, cmd);
  }

  timer.reset();
  const reactive::ObservedAtoms atoms = cmd.state_json.empty()
                                            ? reactive::read_state_pddl_file(cmd.state_pddl)
                                            : reactive::read_state_json_file(cmd.state_json);
  const std::string state_file = cmd.state_json.empty() ? cmd.state_pddl : cmd.state_json;
  reactive::RepairQuery query = defaults;
  query.observation = context.observations().read(atoms, state_file);
  if (!cmd.done.empty()) query.done = done_flags(cmd.done, ts.plan_length(), "--done");
  Timer repair_timer;
  const reactive::RepairAnswer answer = answer_of(context, query, cmd.replan);
  const double repair_s = repair_timer.seconds();
  nlohmann::json out = reactive::answer_to_json(ts, query, answer);
  const double query_s = timer.seconds();

  if (!cmd.write_sas.empty()) {
    // The task from the observed state, for a planning agent to replan (`mars plan FILE`).
    if (query.observation.outside())
      throw InputError::in_file(state_file,
                                "the observed state is outside the task: no .sas "
                                "can hold it (use --replan to ground it again)");
    sas::Task task = ts.task();
    task.initial_state = query.observation.state;
    outputs.stage(cmd.write_sas, sas::write_output_sas(task));
  }
  if (!cmd.write_problem.empty()) {
    // The observed state as a PDDL problem, so the answer can be checked in the world
    // (`mars validate DOMAIN FILE answer.plan`).
    if (!ts.pddl.present())
      throw UsageError("--write-problem needs the PDDL text, and this T' came from a .sas task");
    outputs.stage(cmd.write_problem,
                  reactive::problem_from_state(ts.pddl, query.observation.true_atoms));
  }
  outputs.commit();
  out["timings"] = {{"load_s", load_s},
                    {"prepare_s", prepare_s},
                    {"query_s", query_s},
                    {"total_s", total.seconds()}};
  fmt::print("{}\n", out.dump(2));
  return exit_code_of(answer, query, repair_s);
}

}  // namespace

void setup_repair(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<RepairCommand>();
  auto* sub = app.add_subcommand(
      "repair", "Find the recovery from an observed state back onto the plan (JSON on stdout)");
  sub->add_option("ts", cmd->ts_path, "T' written by `mars extend` (binary or ts.json)")
      ->required();
  sub->add_option("--state", cmd->state_json,
                  "Observed state: {\"facts\": [\"(at rover-a w3)\", ...], \"false\": [...]}");
  sub->add_option("--state-pddl", cmd->state_pddl,
                  "Observed state as a PDDL (:init ...) list (or a problem file)");
  sub->add_flag("--stream", cmd->stream,
                "Read one observed state a line on stdin (the JSON of --state, and optionally "
                "\"failed_step\", \"step\", \"done\", \"rejoin\"), answer each on one line of "
                "stdout");
  sub->add_option("--failed-step", cmd->failed_step,
                  "Step N of the plan had no effect: the recovery does not use its action and "
                  "rejoins the plan at step N or later")
      ->check(at_least(1));
  sub->add_option("--step", cmd->at_step,
                  "The plan had executed N steps when the state was observed (s_N expected)")
      ->check(at_least(0));
  sub->add_option("--done", cmd->done,
                  "The plan steps done, by number (1,2,5): a team ahead of the plan's order. "
                  "The recovery rejoins at a kernel of the steps still to run")
      ->delimiter(',')
      ->check(at_least(1));
  sub->add_option("--rejoin", cmd->rejoin,
                  "next: back exactly at the kernel of the step after the failure (needs "
                  "--failed-step or --step); any: at any plan step (default)")
      ->check(CLI::IsMember({"next", "any"}))
      ->default_str("any");
  sub->add_option("--online-budget", cmd->online_budget,
                  "Expansions of the online search when T' has no recovery (default 20000)")
      ->check(at_least(0));
  sub->add_flag("--replan", cmd->replan, "Fall back to the planner from the observed state");
  sub->add_option("--time-limit,--replan-time-limit", cmd->time_limit,
                  "Time limit for the online search and --replan together (30s, 2m): no answer "
                  "within it is needs-help, exit 23");
  sub->add_option("--memory-limit", cmd->memory_limit,
                  "Memory limit (2G, 512M): exit 22 beyond it");
  sub->add_option("--write-problem", cmd->write_problem,
                  "Also write the observed state as a PDDL problem (its :init the atoms held "
                  "true), for `mars validate` of the answer");
  sub->add_option("--write-sas", cmd->write_sas,
                  "Also write the task from the observed state as output.sas (for replanning)");
  sub->footer(
      "What an observation says: the atoms listed under \"facts\" are true and every other\n"
      "fluent atom is false; atoms under \"false\" are false. For a static predicate\n"
      "(one no action changes, e.g. a road map), listing some of its atoms lists all of\n"
      "them; listing none leaves them as in the problem (reported as assumed_static).\n"
      "Atoms of variables the translator dropped are ignored (reported). A state the task\n"
      "cannot express is needs-replan; --replan grounds the PDDL again from it.\n"
      "Status and exit code: on-plan, repaired (from T'), repaired-online, replanned: 0;\n"
      "needs-help, needs-replan: 12, or 23 when --time-limit stopped the search; unsolvable\n"
      "(--replan proved that no plan reaches the goal, and a T' of no single agent has nobody\n"
      "to ask): 10 (translation) or 11 (search); bad state or T' file: 31. --stream exits 0 at the "
      "end of input; a bad line gets\n"
      "{\"status\": \"error\", \"line\": N, \"exit_code\": 31, ...}.\n"
      "Example: mars repair ts.mars --state observed.json --failed-step 1");
  sub->callback([cmd, &result] { result = run_repair(*cmd); });
}

}  // namespace mars::cli

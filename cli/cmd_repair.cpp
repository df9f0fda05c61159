// `mars repair ts.json --state s.json`: the recovery from an observed state back onto the
// plan, looked up in T' (or searched online, or replanned), as JSON on stdout.
#include <fmt/format.h>

#include <algorithm>

#include "cli/commands.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "core/progress.h"
#include "reactive/answer_json.h"
#include "reactive/observed_state.h"
#include "reactive/repair.h"
#include "reactive/reground.h"
#include "reactive/ts_file.h"
#include "sas/output_sas.h"

namespace mars::cli {
namespace {

struct RepairCommand {
  std::string ts_path;
  std::string state_json;
  std::string state_pddl;
  std::string rejoin = "any";
  std::string time_limit;
  std::optional<int> failed_step;
  std::optional<int> at_step;
  long long online_budget = 20000;
  bool replan = false;
  int time_queries = 0;
  std::string write_sas;
  std::string write_problem;
};

ExitCode run_repair(const RepairCommand& cmd) {
  if (cmd.state_json.empty() == cmd.state_pddl.empty())
    throw UsageError("give the observed state with exactly one of --state or --state-pddl");
  if (cmd.online_budget < 0) throw UsageError("--online-budget must be 0 or more");
  Timer total;
  Timer timer;
  const reactive::TransitionSystem ts = reactive::read_ts_file(cmd.ts_path);
  const double load_s = timer.seconds();
  timer.reset();
  const reactive::ObservedAtoms atoms =
      cmd.state_json.empty() ? reactive::read_state_pddl_file(cmd.state_pddl)
                             : reactive::read_state_json_file(cmd.state_json);
  const std::string state_file = cmd.state_json.empty() ? cmd.state_pddl : cmd.state_json;
  const reactive::RepairContext context(ts);
  const double prepare_s = timer.seconds();

  reactive::RepairQuery query;
  query.failed_step = cmd.failed_step;
  query.at_step = cmd.at_step;
  query.rejoin = cmd.rejoin == "next" ? reactive::Rejoin::Next : reactive::Rejoin::Any;
  query.online_budget = cmd.online_budget;
  query.replan = cmd.replan;
  if (!cmd.time_limit.empty()) query.time_limit_s = parse_duration_seconds(cmd.time_limit);

  timer.reset();
  query.observation = context.observations().read(atoms, state_file);
  reactive::RepairAnswer answer = reactive::repair(context, query);
  nlohmann::json out = reactive::answer_to_json(ts, query, answer);
  const double query_s = timer.seconds();

  nlohmann::json timings = {{"load_s", load_s}, {"prepare_s", prepare_s}, {"query_s", query_s}};
  if (cmd.time_queries > 0) {
    // The in-process query alone (state mapping, lookup or search, answer), repeated.
    std::vector<double> times;
    for (int k = 0; k < cmd.time_queries; ++k) {
      Timer t;
      reactive::RepairQuery q = query;
      q.observation = context.observations().read(atoms, state_file);
      const reactive::RepairAnswer a = reactive::repair(context, q);
      const nlohmann::json j = reactive::answer_to_json(ts, q, a);
      times.push_back(t.seconds());
      if (j.is_null()) throw InternalError("empty answer");
    }
    std::sort(times.begin(), times.end());
    timings["queries"] = cmd.time_queries;
    timings["query_median_s"] = times[times.size() / 2];
    timings["query_min_s"] = times.front();
  }
  if (!cmd.write_sas.empty()) {
    // The task from the observed state, for a planning agent to replan (`mars plan FILE`).
    if (query.observation.outside())
      throw InputError::in_file(state_file, "the observed state is outside the task: no .sas "
                                            "can hold it (use --replan to ground it again)");
    sas::Task task = ts.task;
    task.initial_state = query.observation.state;
    write_file_atomically(cmd.write_sas, sas::write_output_sas(task));
  }
  if (!cmd.write_problem.empty()) {
    // The observed state as a PDDL problem, so the answer can be checked in the world
    // (`mars validate DOMAIN FILE answer.plan`).
    if (!ts.pddl.present())
      throw UsageError("--write-problem needs the PDDL text, and this T' came from a .sas task");
    write_file_atomically(cmd.write_problem,
                          reactive::problem_from_state(ts.pddl, query.observation.true_atoms));
  }
  timings["total_s"] = total.seconds();
  out["timings"] = timings;
  fmt::print("{}\n", out.dump(2));
  return answer.status == reactive::RepairStatus::NeedsHelp ||
                 answer.status == reactive::RepairStatus::NeedsReplan
             ? ExitCode::Incomplete
             : ExitCode::Success;
}

}  // namespace

void setup_repair(CLI::App& app, ExitCode& result) {
  auto cmd = std::make_shared<RepairCommand>();
  auto* sub = app.add_subcommand(
      "repair", "Find the recovery from an observed state back onto the plan (JSON on stdout)");
  sub->add_option("ts", cmd->ts_path, "ts.json written by `mars extend`")->required();
  sub->add_option("--state", cmd->state_json,
                  "Observed state: {\"facts\": [\"(at rover-a w3)\", ...]} (true fluent atoms)");
  sub->add_option("--state-pddl", cmd->state_pddl,
                  "Observed state as a PDDL (:init ...) list (or a problem file)");
  sub->add_option("--failed-step", cmd->failed_step,
                  "Step N of the plan had no effect: the recovery does not use its action and "
                  "rejoins the plan at step N or later");
  sub->add_option("--step", cmd->at_step,
                  "The plan had executed N steps when the state was observed (s_N expected)");
  sub->add_option("--rejoin", cmd->rejoin,
                  "next: back exactly at the kernel of the step after the failure (needs "
                  "--failed-step or --step); any: at any plan step (default)")
      ->check(CLI::IsMember({"next", "any"}))
      ->default_str("any");
  sub->add_option("--online-budget", cmd->online_budget,
                  "Expansions of the online search when T' has no recovery (default 20000)");
  sub->add_flag("--replan", cmd->replan, "Fall back to the planner from the observed state");
  sub->add_option("--time-limit,--replan-time-limit", cmd->time_limit,
                  "Time limit for the online search and --replan together (30s, 2m)");
  sub->add_option("--time-queries", cmd->time_queries,
                  "Repeat the in-process query K times and report its median time");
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
      "needs-help, needs-replan: 12; bad state or ts.json: 31.\n"
      "Example: mars repair ts.json --state observed.json --failed-step 1");
  sub->callback([cmd, &result] { result = run_repair(*cmd); });
}

}  // namespace mars::cli

// `mars plan DOMAIN PROBLEM` (or `mars plan TASK.sas`): translate, search, write plan.json
// (and an IPC plan on request). stdout gets one JSON summary line; progress goes to stderr.
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "planner/search.h"
#include "reactive/agents/team.h"
#include "reactive/team/schedule.h"
#include "reactive/team/team_json.h"
#include "sas/load.h"

namespace mars::cli {
namespace {

struct PlanOptions {
  std::vector<std::string> inputs;
  bool optimal = false;
  std::string search = "default";
  std::string heuristic = "default";
  std::optional<int> weight;
  std::string cost_type = "default";
  bool no_fallback = false;
  bool landmark_preferred = false;
  std::string time_limit;
  std::string memory_limit;
  std::string output = "plan.json";
  std::string ipc;
  std::vector<std::string> keep_static;
  reactive::AgentSpec agents;
  std::string team_dir;  // one plan.json per agent, for each agent's own T'
  bool team() const { return !agents.empty() || !team_dir.empty(); }
};

ExitCode exit_code_of(planner::SearchStatus status) {
  switch (status) {
    case planner::SearchStatus::Solved:
      return ExitCode::Success;
    case planner::SearchStatus::Unsolvable:
      return ExitCode::UnsolvableBySearch;
    case planner::SearchStatus::Incomplete:
      return ExitCode::Incomplete;
    case planner::SearchStatus::OutOfTime:
      return ExitCode::OutOfTime;
    case planner::SearchStatus::OutOfMemory:
      return ExitCode::OutOfMemory;
  }
  return ExitCode::InternalError;
}

void print_summary(const nlohmann::json& summary) { fmt::print("{}\n", summary.dump()); }

std::string team_file(const std::string& dir, const std::string& agent) {
  return dir + "/" + agent + ".json";
}

// The plan as the team's: the schedule and monitor parameters into plan.json, and with
// --team-dir one file per agent (the same task and plan, "team.agent" naming its owner).
void stage_team_files(const PlanOptions& options, const reactive::Team& team,
                      planner::PlanFile& file, OutputSet& outputs, nlohmann::json& summary) {
  const reactive::Schedule schedule =
      reactive::schedule_plan(file.task, file.plan.operators, team.owner);
  file.team = reactive::team_plan_json(file.task, team, file.plan.operators, schedule);
  summary["agents"] = team.agents;
  summary["makespan"] = schedule.makespan;
  if (options.team_dir.empty()) return;
  planner::PlanFile own = file;
  for (const std::string& agent : team.agents) {
    own.team = reactive::team_plan_json(file.task, team, file.plan.operators, schedule, agent);
    outputs.stage(team_file(options.team_dir, agent), planner::plan_to_json(own).dump(1) + "\n");
  }
  summary["team_dir"] = options.team_dir;
}

ExitCode run_plan(const PlanOptions& options) {
  if (!options.team_dir.empty()) {
    std::error_code ignored;  // a folder that cannot be made is named by the checks below
    std::filesystem::create_directories(options.team_dir, ignored);
  }
  OutputSet outputs;  // checked before the search, written together after it
  outputs.add(options.output);
  if (!options.ipc.empty()) outputs.add(options.ipc);
  ResourceLimits limits = limits_from_options(options.time_limit, options.memory_limit);

  planner::SearchConfig config;
  config.optimal = options.optimal;
  config.search = options.search;
  config.heuristic = options.heuristic;
  config.cost_type = options.cost_type;
  config.fallback = !options.no_fallback;
  config.landmark_preferred = options.landmark_preferred;
  config.weight = options.weight.value_or(options.search == "wastar" ? 5 : 1);
  const planner::ResolvedConfig resolved = planner::resolve_config(config);  // usage errors first

  Timer total;
  sas::TranslateOptions translate_options;
  translate_options.keep_static_predicates = options.keep_static;
  nlohmann::json summary = {{"command", "plan"}};
  sas::LoadedTask loaded;
  try {
    loaded = sas::load_task_inputs(options.inputs, translate_options, limits);
  } catch (const Error& e) {
    if (e.code() != ExitCode::OutOfTime && e.code() != ExitCode::OutOfMemory) throw;
    fmt::print(stderr, "{}\n", e.what());
    summary["status"] = e.code() == ExitCode::OutOfTime ? "out-of-time" : "out-of-memory";
    summary["stage"] = "translate";
    print_summary(summary);
    return e.code();
  }
  const double translate_time = total.seconds();
  const sas::Task& task = loaded.task;
  progress("task: {} variables, {} operators, translated in {:.2f}s", task.num_variables(),
           task.num_operators(), translate_time);
  summary["translate_time_s"] = translate_time;
  summary["sas_variables"] = task.num_variables();
  summary["sas_operators"] = task.num_operators();
  std::optional<reactive::Team> team;
  if (options.team()) {  // the agents are known now: their files are checked before the search
    team = reactive::make_team(
        task,
        reactive::resolve_agents(options.agents, sas::pddl_text_from_source(loaded.source), task));
    if (!options.team_dir.empty())
      for (const std::string& agent : team->agents) outputs.add(team_file(options.team_dir, agent));
  }
  if (loaded.proven_unsolvable) {
    progress("translation proved the task unsolvable");
    summary["status"] = "unsolvable";
    summary["stage"] = "translate";
    print_summary(summary);
    return ExitCode::UnsolvableByTranslation;
  }

  progress("search: {}", resolved.to_json().dump());
  const planner::SearchResult result = planner::solve(task, config, limits);
  nlohmann::json search = result.to_json();
  search["config"] = resolved.to_json();
  search["translate_time_s"] = translate_time;
  search["total_time_s"] = total.seconds();
  summary["status"] = search["status"];
  summary["search_time_s"] = result.statistics.search_time_s;
  summary["expanded"] = result.statistics.expanded;
  summary["evaluated"] = result.statistics.evaluated;
  summary["peak_memory_kb"] = result.statistics.peak_memory_bytes / 1024;
  if (result.status == planner::SearchStatus::Solved) {
    planner::PlanFile file;
    file.task = task;
    file.plan = *result.plan;
    file.search = search;
    file.source = loaded.source;
    if (team) stage_team_files(options, *team, file, outputs, summary);
    outputs.stage(options.output, planner::plan_to_json(file).dump(1) + "\n");
    summary["cost"] = result.plan->cost;
    summary["length"] = result.plan->operators.size();
    summary["file"] = options.output;
    if (!options.ipc.empty()) {
      outputs.stage(options.ipc, planner::plan_to_ipc(task, *result.plan));
      summary["ipc_file"] = options.ipc;
    }
    outputs.commit();
    progress("plan: {} steps, cost {}, written to {}", result.plan->operators.size(),
             result.plan->cost, options.output);
  } else {
    progress("no plan: {}", search["status"].get<std::string>());
  }
  summary["total_time_s"] = total.seconds();
  print_summary(summary);
  return exit_code_of(result.status);
}

}  // namespace

void setup_plan(CLI::App& app, ExitCode& result) {
  auto options = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand("plan", "Find a plan for a PDDL task (or an output.sas file)");
  sub->add_option("inputs", options->inputs, "DOMAIN PROBLEM, or TASK.sas")
      ->required()
      ->expected(1, 2);
  sub->add_flag("--optimal", options->optimal, "Optimal plan: A* with LM-cut");
  sub->add_option("--search", options->search,
                  "default (= lama: FF and landmark sum, as lama-first), lama, lazy-gbfs "
                  "(FF alone), gbfs, astar, wastar");
  sub->add_option("--heuristic", options->heuristic,
                  "default (ff; lmcut for astar), blind, goalcount, hmax, hadd, ff, lmcut");
  sub->add_option("--weight", options->weight, "Weight W of weighted A* (default 5)")
      ->check(at_least(1));
  sub->add_option("--cost-type", options->cost_type,
                  "Action costs for guidance: normal, one, plusone (default: one for greedy "
                  "searches, as lama-first; normal for A*)");
  sub->add_flag("--no-fallback", options->no_fallback,
                "lama, lazy-gbfs: no second search with the other successor order when the "
                "first stalls");
  sub->add_flag("--landmark-preferred", options->landmark_preferred,
                "lama: operators reaching a future landmark are preferred too");
  sub->add_option("--time-limit", options->time_limit, "e.g. 300, 300s, 5m (default: none)");
  sub->add_option("--memory-limit", options->memory_limit, "e.g. 8G, 512M (default: none)");
  sub->add_option("-o,--output", options->output, "plan.json to write (default plan.json)");
  sub->add_option("--ipc", options->ipc, "Also write the plan in the IPC format to FILE");
  sub->add_option("--keep-static", options->keep_static,
                  "Keep predicate PRED as a state variable although no action changes it "
                  "(repeat, or PRED1,PRED2)")
      ->allow_extra_args(false)
      ->delimiter(',');
  add_agent_options(*sub, options->agents);
  sub->add_option("--team-dir", options->team_dir,
                  "With agents: also write DIR/AGENT.json (DIR made if missing), each agent's "
                  "plan file for its own T' (`mars extend DIR/AGENT.json`)");
  sub->footer(
      "Example:\n"
      "  mars plan domains/mars/domain.pddl problems/mars/p01.pddl --time-limit 5m \\\n"
      "      -o plan.json --ipc plan.ipc\n"
      "stdout: one JSON line {\"status\", \"cost\", \"length\", \"file\", ...}.\n"
      "Exit codes: 0 solved; 10 unsolvable (translation); 11 unsolvable (search);\n"
      "12 search incomplete; 22 out of memory; 23 out of time.");
  sub->callback([options, &result] { result = run_plan(*options); });
}

}  // namespace mars::cli

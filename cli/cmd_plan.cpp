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
#include "parser/parser.h"
#include "planner/plan_file.h"
#include "planner/search.h"
#include "planner/temporal/ipc_text.h"
#include "planner/temporal/plan_check.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_solve.h"
#include "reactive/agents/team.h"
#include "reactive/team/schedule.h"
#include "reactive/team/team_json.h"
#include "sas/load.h"
#include "validate/validator.h"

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
  bool anytime = false;
  bool improve = false;
  bool no_improve = false;
  std::optional<double> improve_time;
  std::optional<int> improve_patience;
  bool improve_exact = false;
  bool no_improve_restarts = false;
  std::string time_limit;
  std::string memory_limit;
  std::string output = "plan.json";
  std::string ipc;
  std::vector<std::string> keep_static;
  reactive::AgentSpec agents;
  std::string team_dir;  // one plan.json per agent, for each agent's own T'
  // Temporal tasks (durative actions) only.
  double epsilon = planner::temporal::kDefaultEpsilon;
  std::string temporal_strategy = "auto";
  std::string snap_heuristic = "ff";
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

// The --team-dir folder: made before its files are checked, and removed again when the
// command ends without having written into it (bad input, no plan): an output is whole or
// absent, the folder included.
class TeamFolder {
 public:
  explicit TeamFolder(const std::string& path) : path_(path) {
    std::error_code ignored;  // a folder that cannot be made is named by the checks below
    if (!path.empty()) made_ = std::filesystem::create_directories(path, ignored);
  }
  ~TeamFolder() {
    std::error_code ignored;  // remove() takes only an empty folder
    if (made_) std::filesystem::remove(path_, ignored);
  }
  TeamFolder(const TeamFolder&) = delete;
  TeamFolder& operator=(const TeamFolder&) = delete;

 private:
  std::string path_;
  bool made_ = false;
};

// What `mars plan` computed before the search, for the temporal path to finish the job.
struct Prepared {
  const sas::LoadedTask& loaded;
  const std::optional<reactive::Team>& team;
  const planner::SearchConfig& classical;
  double translate_time;
  const Timer& total;
};

// A temporal task (durative actions): the temporal planner, the plan scheduled and checked
// against the task before anything is written, plan.json with start times and durations,
// --ipc in the IPC temporal format.
ExitCode run_temporal_plan(const PlanOptions& options, const sas::TemporalTask& temporal,
                           const Prepared& prepared, ResourceLimits& limits, OutputSet& outputs,
                           nlohmann::json& summary) {
  if (options.optimal)
    throw UsageError("--optimal: mars has no optimal temporal planner (durative actions)");
  planner::temporal::TemporalConfig config;
  config.epsilon = options.epsilon;
  config.strategy = options.temporal_strategy;
  config.snap_heuristic = options.snap_heuristic;
  config.classical = prepared.classical;
  config.improve = !options.no_improve;
  config.improve_time = options.improve_time;
  config.anytime = options.anytime;
  if (prepared.team) config.owner = prepared.team->owner;
  progress("temporal task: {} durative actions, epsilon {}", temporal.actions.size(),
           options.epsilon);
  const planner::temporal::TemporalResult result =
      planner::temporal::solve_temporal(temporal, config, limits);
  nlohmann::json search = result.to_json();
  summary["temporal"] = true;
  summary["status"] = search["status"];
  summary["search_time_s"] = result.statistics.search_time_s;
  summary["expanded"] = result.statistics.expanded;
  summary["evaluated"] = result.statistics.evaluated;
  summary["peak_memory_kb"] = peak_rss_bytes() / 1024;
  if (result.status != planner::SearchStatus::Solved) {
    progress("no plan: {}", search["status"].get<std::string>());
    summary["total_time_s"] = prepared.total.seconds();
    print_summary(summary);
    return exit_code_of(result.status);
  }
  const planner::temporal::SnapActions snaps(temporal);
  const planner::temporal::TemporalPlan& plan = *result.plan;
  // Every plan mars prints is valid: a plan that fails its own check is a bug, not output.
  const planner::temporal::PlanCheck check = planner::temporal::check_plan(snaps, plan);
  if (!check.valid)
    throw InternalError(fmt::format("the temporal plan found is not valid at time {}: {}",
                                    check.time, check.reason));
  planner::PlanFile file;
  file.task = temporal.task;
  file.durative_actions = temporal.actions;
  file.minimize_makespan = temporal.minimize_makespan;
  file.temporal_plan = plan;
  file.plan.operators = planner::temporal::happenings_in_time_order(snaps, plan);
  for (const int op : file.plan.operators) file.plan.cost += temporal.task.operators[op].cost;
  search["config"] = {{"strategy", config.strategy},
                      {"epsilon", config.epsilon},
                      {"classical", planner::resolve_config(config.classical).to_json()}};
  search["translate_time_s"] = prepared.translate_time;
  search["total_time_s"] = prepared.total.seconds();
  file.search = std::move(search);
  file.source = prepared.loaded.source;
  if (prepared.team) {
    for (const planner::temporal::TemporalStep& s : plan.steps) {
      const int owner = prepared.team->owner[s.op];
      file.step_agents.push_back(owner < 0 ? "" : prepared.team->agents[owner]);
    }
    // The team section over the happenings in time order: the reactive side's view.
    stage_team_files(options, *prepared.team, file, outputs, summary);
  }
  // And on the PDDL itself, as VAL would (validate/temporal.h), when the task came from PDDL.
  const std::string ipc_text = planner::temporal::temporal_plan_to_ipc(snaps, plan);
  const sas::PddlText pddl = sas::pddl_text_from_source(prepared.loaded.source);
  if (pddl.present()) {
    const pddl::ParsedTask parsed =
        pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
    const validate::ValidationReport report = validate::validate_plan_text(
        parsed.domain, parsed.problem, ipc_text, "the plan found", plan.epsilon);
    if (!report.valid)
      throw InternalError("the temporal plan found is not valid on the PDDL task: " +
                          report.to_text());
    summary["validated"] = true;
  }
  summary["makespan"] = planner::temporal::written_time(plan.makespan, plan.epsilon);
  summary["length"] = plan.num_actions();
  summary["found_by"] = result.found_by;
  summary["file"] = options.output;
  if (!options.ipc.empty()) summary["ipc_file"] = options.ipc;
  outputs.stage(options.output, planner::plan_to_json(file).dump(1) + "\n");
  if (!options.ipc.empty()) outputs.stage(options.ipc, ipc_text);
  outputs.commit();
  progress("plan: {} actions, makespan {:.3f}, written to {}", plan.num_actions(), plan.makespan,
           options.output);
  summary["total_time_s"] = prepared.total.seconds();
  print_summary(summary);
  return ExitCode::Success;
}

ExitCode run_plan(const PlanOptions& options) {
  const TeamFolder team_folder(options.team_dir);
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
  config.anytime = options.anytime;
  if (options.anytime && options.time_limit.empty())
    throw UsageError("--anytime searches until --time-limit: give one (e.g. --time-limit 5m)");
  if (options.improve && options.no_improve)
    throw UsageError("--improve and --no-improve contradict each other");
  // On by default after a satisficing search; after A* the plan is optimal already.
  const bool satisficing = !options.optimal && options.search != "astar";
  config.improve = options.improve || (satisficing && !options.no_improve);
  config.improve_options.time_s = options.improve_time;
  // Six larger neighbourhoods in vain end it (up to 64 times the first; most gains come
  // from the first few, and the rest of the budget goes to the restarts); the anytime
  // search keeps going until its share of the time is used.
  config.improve_options.patience = options.improve_patience
                                        ? options.improve_patience
                                        : (options.anytime ? std::nullopt : std::optional<int>(6));
  config.improve_options.rejoin_kernels = !options.improve_exact;
  config.improve_options.restarts = !options.no_improve_restarts;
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

  if (loaded.temporal) {
    const Prepared prepared{loaded, team, config, translate_time, total};
    return run_temporal_plan(options, *loaded.temporal, prepared, limits, outputs, summary);
  }

  progress("search: {}", resolved.to_json().dump());
  // Everything mars writes for a plan, staged and renamed onto the targets together: the
  // anytime search does this for every better plan, so the files always hold the best one
  // whole.
  auto write_outputs = [&](const planner::Plan& plan, nlohmann::json search) {
    search["config"] = resolved.to_json();
    search["translate_time_s"] = translate_time;
    search["total_time_s"] = total.seconds();
    planner::PlanFile file;
    file.task = task;
    file.plan = plan;
    file.search = std::move(search);
    file.source = loaded.source;
    if (team) stage_team_files(options, *team, file, outputs, summary);
    outputs.stage(options.output, planner::plan_to_json(file).dump(1) + "\n");
    if (!options.ipc.empty()) outputs.stage(options.ipc, planner::plan_to_ipc(task, plan));
    outputs.commit();
  };
  planner::PlanHistory::Listener on_better;
  // Standard output takes the plan once, at the end.
  if (options.anytime && options.output != "-" && options.ipc != "-")
    on_better = [&](const planner::Plan& plan, const planner::PlanHistory& history) {
      nlohmann::json search = {{"status", "in-progress"},
                               {"plan_cost", plan.cost},
                               {"plan_length", plan.operators.size()},
                               {"found_by", history.found_by},
                               {"phases", planner::phases_to_json(history.phases)}};
      write_outputs(plan, std::move(search));
      progress("plan: {} steps, cost {} ({}), written to {}", plan.operators.size(), plan.cost,
               history.found_by, options.output);
    };
  const planner::SearchResult result = planner::solve(task, config, limits, on_better);
  nlohmann::json search = result.to_json();
  summary["status"] = search["status"];
  summary["search_time_s"] = result.statistics.search_time_s;
  summary["expanded"] = result.statistics.expanded;
  summary["evaluated"] = result.statistics.evaluated;
  summary["peak_memory_kb"] = result.statistics.peak_memory_bytes / 1024;
  if (result.status == planner::SearchStatus::Solved) {
    summary["cost"] = result.plan->cost;
    summary["length"] = result.plan->operators.size();
    if (!result.found_by.empty()) {
      summary["found_by"] = result.found_by;
      const std::optional<long long>& first = result.phases.front().cost;  // the search's own
      summary["first_cost"] = first ? nlohmann::json(*first) : nlohmann::json(nullptr);
    }
    summary["file"] = options.output;
    if (!options.ipc.empty()) summary["ipc_file"] = options.ipc;
    write_outputs(*result.plan, search);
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
  sub->add_flag("--anytime", options->anytime,
                "After the first plan, LAMA's restarts (weighted A* with weights 5, 3, 2, 1, "
                "each bounded by the best cost) until --time-limit; -o and --ipc hold the "
                "best plan so far at every moment");
  sub->add_flag("--improve", options->improve,
                "Improve each plan found: action elimination, then plan-neighbourhood graph "
                "search (default for satisficing searches)");
  sub->add_flag("--no-improve", options->no_improve, "Return the search's plan as found");
  sub->add_option("--improve-time", options->improve_time,
                  "CPU seconds for each improvement at most (default: 0.25 or a tenth of the CPU "
                  "time so far, whichever is more; with --anytime a quarter of the time left)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--improve-patience", options->improve_patience,
                  "Stop improving after N larger neighbourhoods in a row held nothing cheaper "
                  "(default 6; with --anytime, none)")
      ->check(at_least(1));
  sub->add_flag("--no-improve-restarts", options->no_improve_restarts,
                "Without --anytime: improve by action elimination and neighbourhoods only, no "
                "LAMA restarts bounded by the best cost in the improvement's budget");
  sub->add_flag("--improve-exact", options->improve_exact,
                "Neighbourhood paths end in goal states only (Nakhost & Mueller's), not in any "
                "state that fits the rest of the plan");
  sub->add_option("--time-limit", options->time_limit, "e.g. 300, 300s, 5m (default: none)");
  sub->add_option("--memory-limit", options->memory_limit, "e.g. 8G, 512M (default: none)");
  sub->add_option("-o,--output", options->output, "plan.json to write (default plan.json)");
  sub->add_option("--ipc", options->ipc, "Also write the plan in the IPC format to FILE");
  sub->add_option("--keep-static", options->keep_static,
                  "Keep predicate PRED as a state variable although no action changes it "
                  "(repeat, or PRED1,PRED2)")
      ->allow_extra_args(false)
      ->delimiter(',');
  sub->add_option("--epsilon", options->epsilon,
                  "Temporal tasks: the separation of dependent happenings (default 0.001)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--temporal-strategy", options->temporal_strategy,
                  "Temporal tasks: auto (the classical search on the compressed task, then on "
                  "the snap actions, then the snap search), compressed, compiled (the classical "
                  "search on the snap actions), snap (the snap search only)")
      ->check(CLI::IsMember({"auto", "compressed", "compiled", "snap"}));
  sub->add_option("--snap-heuristic", options->snap_heuristic,
                  "Temporal tasks: the snap search's heuristic, ff (FF over snap actions, ties "
                  "by makespan) or temporal (the relaxed plan of earliest achievers in time)")
      ->check(CLI::IsMember({"ff", "temporal"}));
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

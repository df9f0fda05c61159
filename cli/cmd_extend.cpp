// `mars extend plan.json [-o ts.json | -o ts.mars]`: builds the extended state-transition
// system T' of the plan (the paper's section 3.1, with kernels) and writes it as ts.json or
// as the binary T' that `mars repair` maps in place.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <thread>

#include "cli/commands.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "planner/plan_file.h"
#include "reactive/failures/ground_model.h"
#include "reactive/team/team_json.h"
#include "reactive/tprime/transition_system.h"
#include "reactive/tprime/ts_binary.h"
#include "reactive/tprime/ts_file.h"
#include "sas/load.h"

namespace mars::cli {
namespace {

struct ExtendCommand {
  std::string plan_path;
  std::string output = "ts.json";
  std::string format = "auto";
  std::string rejoin = "any";
  std::string match = "kernel";
  std::string events = "preconditions";
  std::string time_limit;
  std::string memory_limit;
  reactive::ExtendOptions options;
  bool no_first = false;
  bool no_exogenous = false;
  bool keep_unrecoverable = false;
  std::string static_events = "relations";
  std::vector<std::string> exogenous_predicates;
  std::optional<int> threads;
  std::string failures;  // a failure model
};

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

void run_extend(const ExtendCommand& cmd) {
  OutputSet outputs;  // decided before the work
  outputs.add(cmd.output);
  const bool json = cmd.format == "json" ||
                    (cmd.format == "auto" && (cmd.output == "-" || ends_with(cmd.output, ".json")));
  reactive::ExtendOptions options = cmd.options;
  options.rejoin = cmd.rejoin == "next" ? reactive::Rejoin::Next : reactive::Rejoin::Any;
  options.match = cmd.match == "exact" ? reactive::Match::Exact : reactive::Match::Kernel;
  options.events =
      cmd.events == "kernel" ? reactive::Events::Kernel : reactive::Events::Preconditions;
  options.first_situation = !cmd.no_first;
  options.exogenous = !cmd.no_exogenous;
  options.prune_unrecoverable = !cmd.keep_unrecoverable;
  options.static_events = reactive::parse_static_events(cmd.static_events);
  for (const std::string& p : cmd.exogenous_predicates) {
    std::string lower = p;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    options.exogenous_predicates.push_back(lower);
  }
  options.threads =
      cmd.threads.value_or(std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 8));
  if (!cmd.time_limit.empty()) options.time_limit_s = parse_duration_seconds(cmd.time_limit);
  if (!cmd.memory_limit.empty()) options.memory_limit_bytes = parse_memory_bytes(cmd.memory_limit);
  const planner::PlanFile plan = planner::read_plan_file(cmd.plan_path);
  if (!plan.team.is_null()) {  // written by `mars plan --agents`: an agent's T' in its team
    const reactive::TeamOfPlan team = reactive::team_of_plan(plan.team, cmd.plan_path);
    options.team = team.agents;
    if (options.agent.empty()) options.agent = team.agent;
  }
  const sas::PddlText pddl = sas::pddl_text_from_source(plan.source);
  if (!cmd.failures.empty()) {
    ResourceLimits grounding(options.time_limit_s, options.memory_limit_bytes);
    options.failures = std::make_shared<const reactive::FailureModel>(
        reactive::load_failure_model(cmd.failures, pddl, grounding));
  }
  const reactive::TransitionSystem ts = reactive::extend(plan.task, plan.plan, options, pddl);
  Timer write_timer;
  outputs.stage(cmd.output,
                json ? reactive::ts_to_json(ts).dump() + "\n" : reactive::ts_to_binary(ts));
  outputs.commit();
  const auto& f = ts.figures;
  progress(
      "T': {} states ({} bytes each), {} transitions; seeds: {} no-effect, {} exogenous "
      "({} static atoms as variables), {} connected, {} without recovery, {} cut by a "
      "budget, {} untried; {} states without recovery dropped; {:.3f}s (write {:.3f}s) "
      "-> {} ({})",
      ts.num_states(), ts.bytes_per_state(), ts.num_transitions(), f.seeds_no_effect,
      f.seeds_exogenous, f.static_variables, f.seeds_connected, f.seeds_unconnected,
      f.seeds_budget_hit, f.seeds_untried, f.states_pruned, f.seconds, write_timer.seconds(),
      cmd.output, json ? "json" : "binary");
  if (f.failures.model) {
    const auto& m = f.failures;
    progress(
        "T' from the failure model {}: {} event instances; per tick over the plan's steps, "
        "failures {:.4g} (no-effect {:.4g}), harmless events {:.4g}; T' answers {:.1f}% of the "
        "failures by lookup ({} seeds of one event, {} of two: {:.4g} of {:.4g} second-order "
        "mass seeded)",
        cmd.failures, m.event_instances, m.mass, m.no_effect_mass, m.harmless, 100 * m.coverage(),
        m.single_seeds, m.pair_seeds, m.pair_seeded, m.pair_mass);
  }
  for (std::size_t i = 0; i < f.steps.size(); ++i) {
    const auto& s = f.steps[i];
    verbose(
        "extend: step {}: no-effect {}/{} tried, {} connected, {} unconnected, {} cut; "
        "exogenous {}/{} tried, {} connected, {} unconnected, {} cut",
        i, s.no_effect.tried, s.no_effect.seeds, s.no_effect.connected, s.no_effect.unconnected,
        s.no_effect.cut, s.exogenous.tried, s.exogenous.seeds, s.exogenous.connected,
        s.exogenous.unconnected, s.exogenous.cut);
  }
}

}  // namespace

void setup_extend(CLI::App& app, ExitCode& /*result*/) {
  auto cmd = std::make_shared<ExtendCommand>();
  auto* sub = app.add_subcommand(
      "extend", "Build the extended state-transition system T' of a plan (ts.json)");
  sub->add_option("plan", cmd->plan_path, "plan.json written by `mars plan`")->required();
  sub->add_option("-o,--output", cmd->output,
                  "Where to write T' (default ts.json; - for stdout). A name ending in .json "
                  "(or -) gets ts.json, any other the binary T' that repair maps in place");
  sub->add_option("--format", cmd->format, "auto (by the output's name, default), json, or binary")
      ->check(CLI::IsMember({"auto", "json", "binary"}))
      ->default_str("auto");
  sub->add_option("--events", cmd->events,
                  "Variables the second situation changes at step i: preconditions (of "
                  "a_{i+1}, the paper; default) or kernel (every variable of K_i)")
      ->check(CLI::IsMember({"preconditions", "kernel"}))
      ->default_str("preconditions");
  sub->add_option("--agent", cmd->options.agent,
                  "Use only the operators with this object among their arguments "
                  "(default: all operators)");
  sub->add_option("--rejoin", cmd->rejoin, "Recover to the next plan state or any later one")
      ->check(CLI::IsMember({"next", "any"}))
      ->default_str("any");
  sub->add_option("--match", cmd->match,
                  "Back on the plan when a state has the step's kernel, or equals its state "
                  "(exact: the paper's mode)")
      ->check(CLI::IsMember({"kernel", "exact"}))
      ->default_str("kernel");
  sub->add_option("--seed-budget", cmd->options.seed_budget,
                  "Expansions per recovery search (default 2000)")
      ->check(at_least(0));
  sub->add_option("--max-states", cmd->options.max_states,
                  "States in T' at most (default 500000); stops cleanly, keeps what it had")
      ->check(at_least(1));
  sub->add_option("--threads", cmd->threads,
                  "Threads searching seeds (default: the machine's cores, at most 8); T' is the "
                  "same for any number")
      ->check(at_least(1));
  sub->add_option("--time-limit", cmd->time_limit,
                  "Stop extending after this long (300s, 5m): T' keeps what it had, is written "
                  "whole, a warning says so, exit 0");
  sub->add_option("--memory-limit", cmd->memory_limit,
                  "Stop extending at this much memory (2G, 512M); T' keeps what it had");
  sub->add_flag("--no-first-situation", cmd->no_first,
                "Skip the searches for actions without effect");
  sub->add_flag("--no-exogenous", cmd->no_exogenous, "Skip the exogenous-event states");
  sub->add_option("--static-events", cmd->static_events,
                  "Seed the static preconditions of the plan's actions false too (a road "
                  "closed, a traverse lost): relations (default: static predicates of two or "
                  "more arguments), all (unary ones too: in untyped domains these are mostly "
                  "types), off")
      ->check(CLI::IsMember({"off", "relations", "all"}))
      ->default_str("relations");
  sub->add_option("--exogenous", cmd->exogenous_predicates,
                  "Seed only changes of atoms of these predicates (fluent and static, unary "
                  "static ones included), e.g. --exogenous can_traverse,at")
      ->delimiter(',');
  sub->add_option("--failures", cmd->failures,
                  "A failure model (docs/failure-models.md): seed the second situation with "
                  "the states its events make from the plan's states and the first where an "
                  "action can have no effect; T' records each seed's probability and the share "
                  "of the model's failures it answers (figures.failures). Without it: the "
                  "seeding above");
  sub->add_option("--failure-pairs", cmd->options.failure_pairs,
                  "With --failures: seeds of two events at most, most likely first (default "
                  "500; 0: one event only)")
      ->check(at_least(0));
  sub->add_flag("--keep-unrecoverable", cmd->keep_unrecoverable,
                "Keep every state the searches met, with or without recovery (by default T' "
                "keeps the plan's states, the seeds and the recoveries found)");
  sub->footer(
      "Example: mars extend plan.json --agent rover-a -o ts.json\n"
      "         mars extend plan.json --agent rover-a --failures domains/mars/failures.json "
      "-o ts.mars");
  sub->callback([cmd] { run_extend(*cmd); });
}

}  // namespace mars::cli

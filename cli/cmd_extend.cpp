// `mars extend plan.json [-o ts.json]`: builds the extended state-transition system T' of
// the plan (the paper's section 3.1, with kernels) and writes it as ts.json.
#include <fmt/format.h>

#include <cctype>

#include "cli/commands.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/transition_system.h"
#include "reactive/ts_file.h"
#include "sas/load.h"

namespace mars::cli {
namespace {

struct ExtendCommand {
  std::string plan_path;
  std::string output = "ts.json";
  std::string rejoin = "any";
  std::string match = "kernel";
  std::string time_limit;
  reactive::ExtendOptions options;
  bool no_first = false;
  bool no_exogenous = false;
  bool keep_unrecoverable = false;
  std::string static_events = "relations";
  std::vector<std::string> exogenous_predicates;
};

void run_extend(const ExtendCommand& cmd) {
  const planner::PlanFile plan = planner::read_plan_file(cmd.plan_path);
  reactive::ExtendOptions options = cmd.options;
  options.rejoin = cmd.rejoin == "next" ? reactive::Rejoin::Next : reactive::Rejoin::Any;
  options.match = cmd.match == "exact" ? reactive::Match::Exact : reactive::Match::Kernel;
  options.first_situation = !cmd.no_first;
  options.exogenous = !cmd.no_exogenous;
  options.prune_unrecoverable = !cmd.keep_unrecoverable;
  options.static_events = reactive::parse_static_events(cmd.static_events);
  for (const std::string& p : cmd.exogenous_predicates) {
    std::string lower = p;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    options.exogenous_predicates.push_back(lower);
  }
  if (!cmd.time_limit.empty()) options.time_limit_s = parse_duration_seconds(cmd.time_limit);
  if (options.seed_budget < 0 || options.max_states < 1)
    throw UsageError("--seed-budget must be >= 0 and --max-states >= 1");
  const reactive::TransitionSystem ts =
      reactive::extend(plan.task, plan.plan, options, sas::pddl_text_from_source(plan.source));
  Timer write_timer;
  reactive::write_ts_file(cmd.output, ts);
  const auto& f = ts.figures;
  progress("T': {} states, {} transitions; seeds: {} no-effect, {} exogenous ({} static "
           "atoms as variables), {} connected, {} without recovery, {} cut by a budget, {} "
           "untried; {} states without recovery dropped; {:.3f}s (write {:.3f}s) -> {}",
           ts.num_states(), ts.transitions.size(), f.seeds_no_effect, f.seeds_exogenous,
           f.static_variables, f.seeds_connected, f.seeds_unconnected, f.seeds_budget_hit,
           f.seeds_untried, f.states_pruned, f.seconds, write_timer.seconds(), cmd.output);
  for (std::size_t i = 0; i < f.steps.size(); ++i) {
    const auto& s = f.steps[i];
    verbose("extend: step {}: no-effect {}/{} tried, {} connected, {} unconnected, {} cut; "
            "exogenous {}/{} tried, {} connected, {} unconnected, {} cut",
            i, s.no_effect.tried, s.no_effect.seeds, s.no_effect.connected,
            s.no_effect.unconnected, s.no_effect.cut, s.exogenous.tried, s.exogenous.seeds,
            s.exogenous.connected, s.exogenous.unconnected, s.exogenous.cut);
  }
}

}  // namespace

void setup_extend(CLI::App& app, ExitCode& /*result*/) {
  auto cmd = std::make_shared<ExtendCommand>();
  auto* sub = app.add_subcommand(
      "extend", "Build the extended state-transition system T' of a plan (ts.json)");
  sub->add_option("plan", cmd->plan_path, "plan.json written by `mars plan`")->required();
  sub->add_option("-o,--output", cmd->output, "Where to write T' (default ts.json; - for stdout)");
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
                  "Expansions per recovery search (default 2000)");
  sub->add_option("--max-states", cmd->options.max_states,
                  "States in T' at most (default 500000); stops cleanly, keeps what it had");
  sub->add_option("--time-limit", cmd->time_limit, "Stop extending after this long (300s, 5m)");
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
  sub->add_flag("--keep-unrecoverable", cmd->keep_unrecoverable,
                "Keep the searched states that have no recovery (dropped by default; plan and "
                "exogenous states are always kept)");
  sub->footer("Example: mars extend plan.json --agent rover-a -o ts.json");
  sub->callback([cmd] { run_extend(*cmd); });
}

}  // namespace mars::cli

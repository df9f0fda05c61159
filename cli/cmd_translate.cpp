// `mars translate DOMAIN PROBLEM [-o FILE]`: PDDL -> Fast Downward's output.sas (version 3).
// The task goes to stdout (or atomically to FILE); progress and figures go to stderr.
#include <fmt/format.h>

#include <memory>

#include "cli/commands.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "sas/output_sas.h"
#include "sas/translate.h"

namespace mars::cli {
namespace {

struct TranslateArgs {
  std::string domain;
  std::string problem;
  std::string output = "-";
  std::vector<std::string> keep_static;
  std::string time_limit;
  std::string memory_limit;
};

void run_translate(const TranslateArgs& args, ExitCode& result) {
  OutputSet outputs;  // checked before the work
  outputs.add(args.output);
  Timer total;
  ResourceLimits limits = limits_from_options(args.time_limit, args.memory_limit);

  Timer parse_timer;
  pddl::ParsedTask parsed = pddl::load_task(args.domain, args.problem);
  pddl::report_warnings(parsed);
  const double parse_seconds = parse_timer.seconds();

  sas::TranslateOptions options;
  options.keep_static_predicates = args.keep_static;
  sas::TranslationResult translated =
      sas::translate(parsed.domain, parsed.problem, options, limits);

  Timer write_timer;
  outputs.stage(args.output, sas::write_output_sas(translated.task));
  outputs.commit();
  const double write_seconds = write_timer.seconds();

  const sas::TranslationFigures& f = translated.figures;
  std::string phases = fmt::format("parse {:.3f}s", parse_seconds);
  for (const sas::PhaseTime& p : f.phases)
    phases += fmt::format(", {} {:.3f}s", p.phase, p.seconds);
  phases += fmt::format(", write {:.3f}s", write_seconds);
  progress("translate: {}", phases);
  progress("translate: {} reachable atoms, {} reachable actions, {} invariants ({} candidates)",
           f.reachable_atoms, f.reachable_actions, f.invariants, f.invariant_candidates);
  verbose(
      "translate: dropped {} actions with contradictory preconditions, {} operators without "
      "effect",
      f.contradictory_actions, f.noop_operators);
  progress("translate: {} variables, {} operators, {} mutex groups; total {:.3f}s", f.variables,
           f.operators, f.mutex_groups, total.seconds());
  if (translated.proven_unsolvable) {
    progress("translate: the task is unsolvable ({}); wrote the trivially unsolvable task",
             translated.unsolvable_reason);
  }
  result = ExitCode::Success;
}

}  // namespace

void setup_translate(CLI::App& app, ExitCode& result) {
  auto args = std::make_shared<TranslateArgs>();
  auto* sub = app.add_subcommand(
      "translate", "Translate a PDDL domain and problem into Fast Downward's output.sas (SAS+)");
  sub->add_option("domain", args->domain, "PDDL domain file")->required();
  sub->add_option("problem", args->problem, "PDDL problem file")->required();
  sub->add_option("-o,--output", args->output,
                  "Write output.sas here (atomically); default stdout");
  sub->add_option("--keep-static", args->keep_static,
                  "Keep these predicates as state variables although no action changes them "
                  "(for exogenous changes in the reactive planner)")
      ->expected(1, -1);
  sub->add_option("--time-limit", args->time_limit, "e.g. 300s, 5m");
  sub->add_option("--memory-limit", args->memory_limit, "e.g. 8G, 512M");
  sub->footer(
      "Example:\n"
      "  mars translate domains/mars/domain.pddl problems/mars/paper.pddl -o task.sas\n"
      "  mars translate domain.pddl p01.pddl --keep-static can_traverse > output.sas\n"
      "Figures (time per phase, atoms, operators, variables, mutex groups) go to stderr.");
  sub->callback([args, &result] { run_translate(*args, result); });
}

}  // namespace mars::cli

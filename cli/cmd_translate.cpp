// `mars translate DOMAIN PROBLEM [-o FILE]`: PDDL -> Fast Downward's output.sas (version 3),
// or the task as JSON (-o TASK.json, --format json), the only form a temporal task (PDDL 2.1
// durative actions) has. The task goes to stdout (or atomically to FILE); progress and
// figures go to stderr.
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "sas/output_sas.h"
#include "sas/task_json.h"
#include "sas/temporal_task_json.h"
#include "sas/temporal_translate.h"
#include "sas/translate.h"

namespace mars::cli {
namespace {

struct TranslateArgs {
  std::string domain;
  std::string problem;
  std::string output = "-";
  std::string format = "auto";
  std::vector<std::string> keep_static;
  std::string time_limit;
  std::string memory_limit;
};

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// {"format": "mars-task", "version": 1, "task": ..., "temporal_task": ...} (docs/temporal.md)
std::string task_json_text(const sas::Task& task, const sas::TemporalTask* temporal) {
  nlohmann::json out = {{"format", "mars-task"}, {"version", 1}, {"task", sas::task_to_json(task)}};
  if (temporal) out["temporal_task"] = sas::temporal_to_json(*temporal);
  return out.dump() + "\n";
}

void run_translate(const TranslateArgs& args, ExitCode& result) {
  OutputSet outputs;  // checked before the work
  outputs.add(args.output);
  const bool json =
      args.format == "json" || (args.format == "auto" && ends_with(args.output, ".json"));
  Timer total;
  ResourceLimits limits = limits_from_options(args.time_limit, args.memory_limit);

  Timer parse_timer;
  pddl::ParsedTask parsed = pddl::load_task(args.domain, args.problem);
  pddl::report_warnings(parsed);
  const double parse_seconds = parse_timer.seconds();

  sas::TranslateOptions options;
  options.keep_static_predicates = args.keep_static;
  const bool temporal = sas::is_temporal(parsed.domain);
  if (temporal && !json)
    throw UnsupportedError(fmt::format(
        "{} has durative actions: output.sas is classical and has no place for a temporal task "
        "(durations, over-all conditions); write it as JSON with -o TASK.json or --format json",
        args.domain));
  sas::TranslationResult translated;
  sas::TemporalTask temporal_task;
  if (temporal) {
    sas::TemporalTranslation t =
        sas::translate_temporal_task(parsed.domain, parsed.problem, options, limits);
    temporal_task = std::move(t.temporal);
    translated.figures = std::move(t.figures);
    translated.proven_unsolvable = t.proven_unsolvable;
    translated.unsolvable_reason = std::move(t.unsolvable_reason);
  } else {
    translated = sas::translate(parsed.domain, parsed.problem, options, limits);
  }
  const sas::Task& task = temporal ? temporal_task.task : translated.task;

  Timer write_timer;
  outputs.stage(args.output, json ? task_json_text(task, temporal ? &temporal_task : nullptr)
                                  : sas::write_output_sas(task));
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
  if (temporal)
    progress("translate: {} durative actions (their start and end are operators of the task)",
             temporal_task.actions.size());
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
                  "Write output.sas here (atomically); default stdout. A name ending in .json "
                  "gets the task as JSON");
  sub->add_option("--format", args->format,
                  "auto (by the output's name, default), sas (output.sas, classical tasks "
                  "only) or json (the task, with its durative actions when it has them)")
      ->check(CLI::IsMember({"auto", "sas", "json"}));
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
      "  mars translate domains/mars-temporal/domain.pddl problems/mars-temporal/paper.pddl "
      "-o task.json\n"
      "A domain with durative actions (PDDL 2.1) translates to JSON only: output.sas is\n"
      "classical (exit 34 when asked for it).\n"
      "Figures (time per phase, atoms, operators, variables, mutex groups) go to stderr.");
  sub->callback([args, &result] { run_translate(*args, result); });
}

}  // namespace mars::cli

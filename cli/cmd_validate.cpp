// `mars validate DOMAIN PROBLEM PLAN`: checks an IPC plan file or a plan.json against the
// PDDL itself (not the SAS+ translation) and says which step fails and why.
#include <fmt/format.h>

#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/run_log_check.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "validate/report_json.h"
#include "validate/validator.h"

namespace mars::cli {
namespace {

struct ValidateOptions {
  std::string domain, problem, plan;
  std::string events;  // a run's events log instead of a plan
  bool json = false;
  double epsilon = 0.001;
};

ExitCode run_validate(const ValidateOptions& options) {
  pddl::ParsedTask task = pddl::load_task(options.domain, options.problem);
  pddl::report_warnings(task);
  if (!options.events.empty()) {
    if (!options.plan.empty()) throw UsageError("give a PLAN or --events, not both");
    const nlohmann::json report = check_run_log(task.domain, task.problem, options.events);
    fmt::print("{}\n", report.dump(2));
    return report["goal_holds"].get<bool>() ? ExitCode::Success : ExitCode::PlanInvalid;
  }
  if (options.plan.empty()) throw UsageError("give the PLAN to check (or --events RUN.jsonl)");
  std::string text;
  if (options.plan == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    text = read_file(options.plan);
  }
  const std::string name = options.plan == "-" ? "<stdin>" : options.plan;
  validate::ValidationReport report =
      validate::validate_plan_text(task.domain, task.problem, text, name, options.epsilon);
  if (options.json) {
    fmt::print("{}\n", validate::report_to_json(report).dump(2));
  } else {
    fmt::print("{}\n", report.to_text());
  }
  return report.valid ? ExitCode::Success : ExitCode::PlanInvalid;
}

}  // namespace

void setup_validate(CLI::App& app, ExitCode& result) {
  auto options = std::make_shared<ValidateOptions>();
  auto* sub = app.add_subcommand(
      "validate",
      "Check a plan against the PDDL task: each step exists, fits and is applicable, the goal\n"
      "holds at the end, the cost is right. Independent of the SAS+ translation and the search.");
  sub->add_option("DOMAIN", options->domain, "PDDL domain file")->required();
  sub->add_option("PROBLEM", options->problem, "PDDL problem file")->required();
  sub->add_option("PLAN", options->plan,
                  "IPC plan file ('(action arg ...)' per line, '; cost = N' trailer) or a\n"
                  "plan.json written by `mars plan`; '-' reads standard input");
  sub->add_option("--events", options->events,
                  "Instead of a plan, the events log of `mars simulate --events`: its world\n"
                  "events and the actions that had their effect, replayed from the problem's\n"
                  "init apart from mars's simulator; exit 0 when the goal holds at the end");
  sub->add_flag("--json", options->json,
                "Print the report as JSON (\"format\": \"mars-validation\", \"version\": 1)");
  sub->add_option("--epsilon", options->epsilon,
                  "Temporal plans: the tolerance of VAL's -t (default 0.001): happenings closer "
                  "than a tenth of it are one, durations must be right to within it")
      ->check(CLI::PositiveNumber);
  sub->footer(
      "Prints \"valid, N steps, cost C\" when the plan is valid, else the failing step, its\n"
      "action and the conditions that are false (or the goal atoms that do not hold).\n"
      "A domain with durative actions (PDDL 2.1) takes a temporal plan ('0.000: (a x) [5.000]'\n"
      "per line, or plan.json with \"start\" and \"duration\" per step), checked as VAL's\n"
      "`Validate -t EPSILON` checks it: at-start, over-all and at-end conditions, effects at\n"
      "their times, no two interfering actions in one happening, durations; \"valid, N steps,\n"
      "makespan M\", or the first failure with its time.\n"
      "Exit codes:\n"
      "  0: the plan is valid\n"
      "  1: the plan is not valid (the report says which step fails and why)\n"
      "  31: the PDDL or the plan file is malformed (file:line:col) or cannot be read\n"
      "  34: PDDL that mars does not support\n"
      "Example:\n"
      "  mars plan domain.pddl p01.pddl --ipc p01.plan\n"
      "  mars validate domain.pddl p01.pddl p01.plan      # valid, 11 steps, cost 11\n"
      "  mars validate domain.pddl p01.pddl plan.json --json\n"
      "  mars validate domains/mars-temporal/domain.pddl problems/mars-temporal/paper.pddl "
      "paper.plan --epsilon 0.001");
  sub->callback([options, &result] { result = run_validate(*options); });
}

}  // namespace mars::cli

// `mars check DOMAIN PROBLEM`: parses both files, runs every semantic check and prints a
// short summary (or the same as JSON). The first thing a user runs on new PDDL.
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "parser/parser.h"
#include "parser/types.h"

namespace mars::cli {
namespace {

struct CheckOptions {
  std::string domain, problem;
  bool json = false;
};

size_t count_goal_atoms(const pddl::Condition& c) {
  if (c.kind == pddl::Condition::Kind::Atom || c.kind == pddl::Condition::Kind::Equals) return 1;
  size_t n = 0;
  for (const auto& child : c.children) n += count_goal_atoms(child);
  return n;
}

template <typename T, typename F>
std::vector<std::string> names_of(const std::vector<T>& items, F name) {
  std::vector<std::string> out;
  out.reserve(items.size());
  for (const auto& item : items) out.push_back(name(item));
  return out;
}

// "3: a b c", long lists cut after `limit` names (the JSON form has them all).
std::string name_list(const std::vector<std::string>& names, size_t limit = 20) {
  std::string out = fmt::format("{}", names.size());
  if (names.empty()) return out;
  out += ":";
  for (size_t i = 0; i < names.size() && i < limit; ++i) out += " " + names[i];
  if (names.size() > limit) out += fmt::format(" ... ({} more)", names.size() - limit);
  return out;
}

ExitCode run_check(const CheckOptions& options) {
  const pddl::ParsedTask task = pddl::load_task(options.domain, options.problem);
  pddl::report_warnings(task);
  const pddl::Domain& d = task.domain;
  const pddl::Problem& p = task.problem;
  const pddl::TypeTable types(d, &p);

  std::vector<std::string> requirements;
  for (const auto* list : {&d.requirements, &p.requirements})
    for (const auto& r : *list)
      if (std::find(requirements.begin(), requirements.end(), r.name) == requirements.end())
        requirements.push_back(r.name);
  const auto type_names = types.types();
  const auto objects = types.all_objects();
  const auto predicates = names_of(d.predicates, [](const auto& x) { return x.name; });
  const auto functions = names_of(d.functions, [](const auto& x) { return x.name; });
  const auto actions = names_of(d.actions, [](const auto& x) { return x.name; });
  const auto durative = names_of(d.durative_actions, [](const auto& x) { return x.name; });
  const size_t goal_atoms = p.goal ? count_goal_atoms(*p.goal) : 0;

  if (options.json) {
    nlohmann::ordered_json j;
    j["format"] = "mars-check";
    j["version"] = 1;
    j["domain"] = {{"name", d.name}, {"file", options.domain}};
    j["problem"] = {{"name", p.name}, {"file", options.problem}, {"domain", p.domain_name}};
    j["requirements"] = requirements;
    j["types"] = type_names;
    j["objects"] = objects;
    j["predicates"] = predicates;
    j["functions"] = functions;
    j["actions"] = actions;
    if (!durative.empty()) j["durative_actions"] = durative;  // classical output as before
    j["init_facts"] = p.init.size();
    j["init_function_values"] = p.init_values.size();
    j["goal_atoms"] = goal_atoms;
    j["metric"] = p.metric ? nlohmann::ordered_json(p.metric->minimize ? "minimize" : "maximize")
                           : nlohmann::ordered_json(nullptr);
    j["warnings"] = task.warnings;
    j["leniencies"] = task.leniencies;
    fmt::print("{}\n", j.dump(2));
    return ExitCode::Success;
  }
  std::string out;
  out += fmt::format("domain: {} ({})\n", d.name, options.domain);
  out += fmt::format("problem: {} ({})\n", p.name, options.problem);
  out += fmt::format("requirements: {}\n", requirements.empty()
                                               ? std::string("(none)")
                                               : fmt::format("{}", fmt::join(requirements, " ")));
  out += fmt::format("types: {}\n", name_list(type_names));
  out += fmt::format("objects: {}\n", name_list(objects));
  out += fmt::format("predicates: {}\n", name_list(predicates));
  if (!functions.empty()) out += fmt::format("functions: {}\n", name_list(functions));
  out += fmt::format("actions: {}\n", name_list(actions));
  if (!durative.empty()) out += fmt::format("durative actions: {}\n", name_list(durative));
  out += fmt::format("init facts: {}", p.init.size());
  if (!p.init_values.empty()) out += fmt::format(" (and {} function values)", p.init_values.size());
  out += fmt::format("\ngoal atoms: {}\n", goal_atoms);
  if (p.metric)
    out += fmt::format("metric: {}{}\n", p.metric->minimize ? "minimize" : "maximize",
                       pddl::is_total_time(p.metric->expression) ? " (total-time)" : "");
  if (!task.leniencies.empty())
    out += fmt::format("read as Fast Downward reads it: {} construct{} outside PDDL ({})\n",
                       task.leniencies.size(), task.leniencies.size() == 1 ? "" : "s",
                       verbosity() == Verbosity::Verbose ? "on stderr" : "-v lists them");
  out += task.warnings.empty() ? "ok\n"
                               : fmt::format("ok, {} warning{} (on stderr)\n", task.warnings.size(),
                                             task.warnings.size() == 1 ? "" : "s");
  fmt::print("{}", out);
  return ExitCode::Success;
}

}  // namespace

void setup_check(CLI::App& app, ExitCode& result) {
  auto options = std::make_shared<CheckOptions>();
  auto* sub = app.add_subcommand(
      "check",
      "Parse a PDDL domain and problem, run the semantic checks (undefined or duplicate\n"
      "names, arities, types, unbound variables) and print a short summary.");
  sub->add_option("DOMAIN", options->domain, "PDDL domain file")->required();
  sub->add_option("PROBLEM", options->problem, "PDDL problem file")->required();
  sub->add_flag("--json", options->json,
                "Print the summary as JSON (\"format\": \"mars-check\", \"version\": 1)");
  sub->footer(
      "Errors are printed as file:line:col: error: message, with the line and a caret.\n"
      "Warnings (e.g. a requirement used but not declared) go to stderr and do not fail.\n"
      "Exit codes: 0 the task is fine; 31 malformed PDDL; 34 PDDL mars does not support\n"
      "(e.g. :derived-predicates, numeric fluents that actions change, duration inequalities).\n"
      "Durative actions (PDDL 2.1) are read and counted on their own line.\n"
      "Example:\n"
      "  mars check domains/mars/domain.pddl problems/mars/paper.pddl\n"
      "  mars check domain.pddl p01.pddl --json");
  sub->callback([options, &result] { result = run_check(*options); });
}

}  // namespace mars::cli

#include "tests/reactive/world_replay.h"

#include <fmt/format.h>

#include <unordered_set>

#include "core/limits.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "sas/translate.h"
#include "validate/execution.h"

namespace mars::test {

namespace {

// The task's mutex groups as PDDL atoms.
std::vector<std::vector<std::string>> mutex_atoms(const pddl::ParsedTask& parsed) {
  ResourceLimits limits(std::nullopt, std::nullopt);
  const sas::Task task = sas::translate(parsed.domain, parsed.problem, {}, limits).task;
  std::vector<std::vector<std::string>> out;
  for (const sas::MutexGroup& group : task.mutex_groups) {
    std::vector<std::string> atoms;
    for (const sas::Fact& f : group.facts) {
      const std::string& name = task.variables[f.var].values[f.value];
      if (name.rfind("Atom ", 0) == 0) atoms.push_back(sas::value_name_to_pddl(name));
    }
    if (atoms.size() > 1) out.push_back(std::move(atoms));
  }
  return out;
}

}  // namespace

ReplayReport replay_log(const sas::PddlText& pddl, const std::vector<nlohmann::json>& log) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  const auto groups = mutex_atoms(parsed);
  validate::Execution world(parsed.domain, parsed.problem);
  ReplayReport report;
  auto check = [&](int tick) {
    ++report.worlds;
    const std::vector<std::string> atoms = world.true_atoms();
    const std::unordered_set<std::string> holds(atoms.begin(), atoms.end());
    for (const auto& group : groups) {
      std::vector<std::string> held;
      for (const std::string& a : group)
        if (holds.count(a)) held.push_back(a);
      if (held.size() > 1)
        report.violations.push_back(
            fmt::format("tick {}: {} hold together", tick, fmt::join(held, " and ")));
    }
  };
  check(0);
  for (std::size_t k = 0; k < log.size(); ++k) {
    const nlohmann::json& m = log[k];
    const std::string kind = m.value("kind", "");
    const int tick = m.value("tick", 0);
    const nlohmann::json& body = m["body"];
    if (kind == "event" && body.contains("atom")) {
      world.set_atom(body["atom"], body["value"]);
      ++report.events;
      if (body.value("cause", "").rfind("event (", 0) == 0) ++report.model_events;
    } else if (kind == "tick") {
      check(tick);
    } else if (kind == "act") {
      // What became of it: the first "observation" of the same action after it (with
      // parallel ticks it comes at the next tick's monitor turn) says whether it had effect.
      bool no_effect = false;
      for (std::size_t j = k + 1; j < log.size(); ++j)
        if (log[j].value("kind", "") == "observation" && log[j]["body"].contains("effect") &&
            log[j]["body"].value("action", "") == body.value("action", "")) {
          no_effect = log[j]["body"].value("effect", "") == "none";
          break;
        }
      if (no_effect) continue;
      const std::string text = body["action"];
      std::size_t pos = 0;
      const pddl::AtomText atom = pddl::read_atom(text, pos, "action");
      if (world.apply({atom.name, atom.args, 0, 0}, tick + 1)) {
        report.refused.push_back(fmt::format("tick {}: {}", tick, text));
        continue;
      }
      ++report.actions;
      check(tick);
    }
  }
  report.goal = world.goal_holds();
  return report;
}

}  // namespace mars::test

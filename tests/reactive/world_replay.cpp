#include "tests/reactive/world_replay.h"

#include <fmt/format.h>

#include <unordered_set>

#include "core/limits.h"
#include "parser/parser.h"
#include "reactive/control/run_replay.h"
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

ReplayReport replay_log(const sas::PddlText& pddl, const std::vector<reactive::Message>& log) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  const auto groups = mutex_atoms(parsed);
  ReplayReport report;
  const std::vector<reactive::WorldChange> changes = reactive::world_changes(log);
  for (const reactive::WorldChange& c : changes)
    if (c.kind == reactive::WorldChange::Kind::Event && c.cause.rfind("event (", 0) == 0)
      ++report.model_events;
  const reactive::ReplayResult replay = reactive::replay_changes(
      parsed.domain, parsed.problem, changes, false,
      [&](int tick, const validate::Execution& world) {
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
      });
  report.events = replay.events;
  report.actions = replay.actions;
  for (const auto& r : replay.refused)
    report.refused.push_back(fmt::format("tick {}: {}", r.tick, r.action));
  report.goal = replay.goal_holds;
  return report;
}

}  // namespace mars::test

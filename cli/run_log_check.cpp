#include "cli/run_log_check.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "reactive/control/run_replay.h"

namespace mars::cli {

nlohmann::json check_run_log(const pddl::Domain& domain, const pddl::Problem& problem,
                             const std::string& log_path) {
  const reactive::RunLog log = reactive::read_run_log(log_path);
  const reactive::ReplayResult replay =
      reactive::replay_changes(domain, problem, reactive::world_changes(log.messages), true);
  nlohmann::json out = {
      {"format", "mars-run-check"}, {"version", 1}, {"valid", replay.refused.empty()}};
  if (!replay.refused.empty())
    out["issue"] = fmt::format("{} cannot run in the replayed world: {}",
                               replay.refused.front().action, replay.refused.front().why);
  out["actions"] = replay.actions;
  out["events"] = replay.events;
  out["goal_holds"] = replay.goal_holds;
  return out;
}

}  // namespace mars::cli

// `mars validate DOMAIN PROBLEM --events run.jsonl`: a run's events log replayed on the PDDL
// apart from Control (reactive/control/run_replay.h: every event of the world and every act
// that had its effect, in the order logged). Says whether every action could run and
// whether the goal holds at the end.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "parser/ast.h"

namespace mars::cli {

// {"format": "mars-run-check", "version": 1, "valid", "goal_holds", "actions", "events",
// "issue"}. Throws InputError naming the line of a log entry it cannot read.
nlohmann::json check_run_log(const pddl::Domain& domain, const pddl::Problem& problem,
                             const std::string& log_path);

}  // namespace mars::cli

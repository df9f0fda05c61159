// `mars validate DOMAIN PROBLEM --events run.jsonl`: a run's events log replayed on the PDDL
// apart from Control: from the problem's :init, every event of the world (an atom set) and
// every action that ran and had its effect (the party that acted said so: its tick-done
// after what it sensed is not "pending"), in the order logged. Says whether every action
// could run and whether the goal holds at the end.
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

// replay_check DOMAIN PROBLEM EVENTS.jsonl: a run of `mars simulate --events` replayed apart
// from the simulator (tests/reactive/world_replay.h), for bench/failures.py. Prints one
// JSON object: worlds checked, events, actions, the mutex violations and refused actions,
// whether the goal holds. Exit 0 when no world broke a mutex group, 1 otherwise, 31 for
// unreadable input.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "reactive/control/run_replay.h"
#include "tests/reactive/world_replay.h"

int main(int argc, char** argv) {
  using namespace mars;
  if (argc != 4) {
    std::cerr << "usage: replay_check DOMAIN PROBLEM EVENTS.jsonl\n";
    return 36;
  }
  try {
    const sas::PddlText pddl{argv[1], argv[2], read_file(argv[1]), read_file(argv[2])};
    const test::ReplayReport r = test::replay_log(pddl, reactive::read_run_log(argv[3]).messages);
    const nlohmann::json out = {
        {"worlds", r.worlds},   {"events", r.events},         {"model_events", r.model_events},
        {"actions", r.actions}, {"violations", r.violations}, {"refused", r.refused},
        {"goal", r.goal}};
    std::cout << out.dump() << "\n";
    return r.violations.empty() ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return static_cast<int>(e.code());
  }
}
